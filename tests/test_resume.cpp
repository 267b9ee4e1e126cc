// Resuming loses nothing, and only a real checkpoint is resumed.
//
// A sweep (`--out DIR`) and a `verify --checkpoint/--resume` chain are interrupted by SIGINT at
// random moments (a fixed seed, other moments in every round), many times, then run to the end;
// the last run's JSON document and every file of --out must be the uninterrupted run's. The
// fields masked are those that measure time, which no two runs share: every `*_seconds` field
// (`run_seconds`, `cpu_seconds`, `wall_seconds`), the time columns of sweep.csv, the checksum of
// sweep-state.json (it covers those seconds) and verify's `checkpoint` object (which file was
// resumed and how many checkpoints this run wrote).
//
// Then everything that is not a checkpoint or a sweep state is refused with exit 2 and a message
// that says what is wrong: an empty file, a directory, a device, a FIFO, a truncated file, another
// format or version, another design's, and files crafted with a recomputed checksum.

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/CliRunner.h"
#include "tests/JsonMasks.h"
#include "verifier/DistributedSearch.h"

namespace fs = std::filesystem;
using cairn::test::runCairn;
using cairn::test::slurp;
using cairn::test::sourcePath;
using cairn::test::withoutSeconds;

namespace {

std::string tempDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("cairn_resume_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

struct Interrupted {
  bool signalled = false;  // ended by the signal itself (it came before cairn's handler)
  int exitCode = -1;
  std::string out, err;
};

// Runs `cairn ARGS` (through /bin/sh, so quote paths) and sends it SIGINT after `delay`, unless
// it ended before.
Interrupted runInterrupted(const std::string& args, std::chrono::milliseconds delay,
                           const std::string& scratch) {
  const std::string out = scratch + "/stdout", err = scratch + "/stderr";
  // SIGINT stays blocked from the fork to the exec, so that one sent early reaches cairn (or the
  // default action) and never this test's own handlers in the child.
  sigset_t block, before;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  ::sigprocmask(SIG_BLOCK, &block, &before);
  const pid_t child = ::fork();
  if (child == 0) {
    std::signal(SIGINT, SIG_DFL);
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    const std::string cmd = std::string("exec '") + CAIRN_BINARY + "' " + args + " >'" + out +
                            "' 2>'" + err + "' </dev/null";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::sigprocmask(SIG_SETMASK, &before, nullptr);
  REQUIRE(child > 0);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + delay;
  bool ended = false;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(child, &status, WNOHANG) == child) {
      ended = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!ended) {
    ::kill(child, SIGINT);
    ::waitpid(child, &status, 0);
  }
  Interrupted r;
  r.signalled = WIFSIGNALED(status);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// The JSON document without what measures time.
nlohmann::json comparable(const std::string& text) {
  nlohmann::json j = withoutSeconds(nlohmann::json::parse(text));
  if (j.is_object()) {
    j.erase("checksum");
    j.erase("checkpoint");
  }
  return j;
}

// sweep.csv with its *_seconds columns emptied.
std::string csvWithoutSeconds(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::istringstream in(csv);
  std::vector<std::size_t> timed;
  std::string out;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> fields;
    std::size_t at = 0;
    for (;;) {
      const std::size_t comma = line.find(',', at);
      fields.push_back(line.substr(at, comma == std::string::npos ? comma : comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    if (header)
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (fields[i].size() > 8 && fields[i].compare(fields[i].size() - 8, 8, "_seconds") == 0)
          timed.push_back(i);
    for (std::size_t i : timed)
      if (!header && i < fields.size()) fields[i] = "";
    for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
    out += "\n";
  }
  return out;
}

// Every file under `root`, by relative path, its content with the seconds masked and `root`
// itself written as DIR (the replay lines of the .shape files name their own path).
std::map<std::string, std::string> outFiles(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string name = fs::relative(e.path(), root).string();
    std::string text = slurp(e.path().string());
    if (name == "sweep.csv") text = csvWithoutSeconds(text);
    if (e.path().extension() == ".json") text = comparable(text).dump(1);
    files[name] = std::regex_replace(text, std::regex(root), "DIR");
  }
  return files;
}

}  // namespace

TEST_CASE("a sweep interrupted at random moments, many times, ends with the uninterrupted document "
          "and files") {
  // About 1 to 2 s of work on two threads: 10 cells, and physical fails on hundreds of designs, so
  // that --out holds files. SIGINT reaches it while designs are being verified, which is what
  // used to leave their markers `incomplete` in the resumed table.
  const std::string command = "sweep --max-cells 10 --rules row,physical --json";
  const std::string whole = tempDir("sweep-whole");
  const auto began = std::chrono::steady_clock::now();
  const auto full = runCairn(command + " --out '" + whole + "'");
  // The moments are drawn up to half the uninterrupted run's time, whatever the machine's speed,
  // so that every run is stopped somewhere in its work; how many stops it takes is not asserted
  // on time but reached: rounds go on until enough interruptions have landed.
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - began);
  REQUIRE(full.exitCode == 1);
  const auto wholeFiles = outFiles(whole);
  REQUIRE(wholeFiles.size() > 400);

  std::mt19937 random(20261223);
  constexpr int kInterruptions = 20;
  int landed = 0;  // interruptions that stopped a run (exit 3)
  int round = 0;
  for (; round < 3 || (landed < kInterruptions && round < 100); ++round) {
    INFO("round " << round);
    const std::string parts = tempDir("sweep-parts"), scratch = tempDir("sweep-scratch");
    // Moments from start-up (before the signal handler, even) to well into the run; the range
    // widens a little with every run, so that a run always gets further on a loaded machine.
    const int upTo = std::max(50, static_cast<int>(took.count() / 2));
    Interrupted last;
    int runs = 0;
    for (; runs < 200; ++runs) {
      std::uniform_int_distribution<int> moment(5, upTo + upTo * runs / 16);
      last = runInterrupted(command + " --out '" + parts + "'",
                            std::chrono::milliseconds(moment(random)), scratch);
      if (last.signalled) continue;  // stopped before it could say anything: the state stands
      if (last.exitCode != 3) break;
      ++landed;
      const auto doc = nlohmann::json::parse(last.out);
      CHECK(doc["limit"] == "interrupted");
      CHECK(doc["complete"] == false);
    }
    INFO(last.err);
    REQUIRE(last.exitCode == 1);
    CHECK(comparable(last.out) == comparable(full.out));
    const auto partsFiles = outFiles(parts);
    for (const auto& [name, text] : partsFiles) {
      INFO(name);
      CHECK(wholeFiles.count(name) == 1);
    }
    for (const auto& [name, text] : wholeFiles) {
      INFO(name);
      const auto it = partsFiles.find(name);
      REQUIRE(it != partsFiles.end());
      CHECK(it->second == text);
    }
    fs::remove_all(parts);
    fs::remove_all(scratch);
  }
  // Enough interruptions that some came in the middle of a design.
  INFO(round << " rounds");
  CHECK(landed >= kInterruptions);
  fs::remove_all(whole);
}

TEST_CASE("verify --checkpoint/--resume interrupted at random moments ends with the uninterrupted "
          "document") {
  struct Chain {
    const char* shape;
    const char* args;
    int exitCode;
  };
  // A correct design, and a counterexample kept while --explore-all goes on (its path is then
  // in every later checkpoint).
  const Chain chains[] = {
      {"squares-centre/square-06.shape", "--rules row", 0},
      {"squares-centre/square-05.shape", "--rules physical --explore-all", 1},
  };
  std::mt19937 random(7);
  for (const Chain& c : chains) {
    INFO(c.shape << " " << c.args);
    const std::string command =
        "verify '" + sourcePath("shapes/" + std::string(c.shape)) + "' " + c.args + " --json";
    const auto began = std::chrono::steady_clock::now();
    const auto whole = runCairn(command);
    REQUIRE(whole.exitCode == c.exitCode);
    // Up to half the uninterrupted run's time, so that the first run is stopped on any machine.
    const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::steady_clock::now() - began);
    const std::string dir = tempDir("verify-chain"), ck = dir + "/run.ck";
    // The range widens with every run: a resume re-reads and checks the checkpoint, and a run
    // stopped before it finishes a layer makes no progress, so a fixed range could stop every run
    // before that.
    const int upTo = std::max(20, static_cast<int>(took.count() / 2));
    Interrupted last;
    int landed = 0;
    for (int run = 0; run < 300; ++run) {
      const std::string resume = fs::exists(ck) ? " --resume '" + ck + "'" : "";
      std::uniform_int_distribution<int> moment(5, upTo + upTo * run / 8);
      last = runInterrupted(command + resume + " --checkpoint '" + ck + "' --checkpoint-every 0",
                            std::chrono::milliseconds(moment(random)), dir);
      if (last.signalled) continue;
      // Stopped: exit 3, or exit 1 once --explore-all has found its counterexample (the
      // verdict stands; the document names the limit all the same).
      const auto doc = nlohmann::json::parse(last.out);
      if (last.exitCode == 2 || doc["limit"].is_null()) break;
      ++landed;
      CHECK(doc["limit"] == "interrupted");
      CHECK(last.exitCode == (doc["verdict"] == "counterexample" ? 1 : 3));
    }
    INFO(last.err);
    REQUIRE(last.exitCode == c.exitCode);
    CHECK(comparable(last.out) == comparable(whole.out));
    CHECK(landed >= 1);
    fs::remove_all(dir);
  }
}

// ---- what is not a checkpoint -----------------------------------------------------------------

namespace {

std::uint64_t getU64(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<std::uint8_t>(b[at + i])} << (8 * i);
  return v;
}

void setU64(std::string& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<char>(v >> (8 * i));
}

// The checksum recomputed, as a crafted file would have it.
std::string resealed(std::string b) {
  setU64(b, b.size() - 8, cairn::verifier::checkpointChecksum(std::string_view(b).substr(0, b.size() - 8)));
  return b;
}

// Where the fields of a checkpoint are (verifier/DistributedSearch.cpp writes them in this
// order): the magic line, the format, the fingerprint, then from `width` on the key width, the
// layers done, the counts, the layer sizes, the counterexample, and the parts.
struct Layout {
  std::size_t fingerprint = 0, width = 0, layers = 0, states = 0, layerSizes = 0, mask = 0,
              pathLength = 0, path = 0, parts = 0;
};

Layout layoutOf(const std::string& b) {
  Layout l;
  const std::size_t magic = std::string("cairn-checkpoint\n").size();
  l.fingerprint = magic + 16;
  l.width = l.fingerprint + getU64(b, magic + 8);
  l.layers = l.width + 8;
  l.states = l.width + 16;
  l.layerSizes = l.width + 64;
  l.mask = l.layerSizes + 8 * getU64(b, l.layers);
  l.pathLength = l.mask + 16;
  l.path = l.pathLength + 8;
  l.parts = l.path + 8 * getU64(b, l.width) * getU64(b, l.pathLength);
  return l;
}

// `cairn verify ARGS --resume FILE`: exit 2, the message names the file and says `says`, and no
// internal error or C++ exception text reaches the user.
void refused(const std::string& args, const std::string& file, const std::string& says) {
  INFO("--resume " << file << ": expecting '" << says << "'");
  const auto r = runCairn(args + " --resume '" + file + "'");
  INFO(r.err);
  CHECK(r.exitCode == 2);
  CHECK(r.err.find(says) != std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
  CHECK(r.err.find("std::") == std::string::npos);
  CHECK(r.err.find("vector") == std::string::npos);
}

}  // namespace

TEST_CASE("verify --resume accepts only a whole checkpoint of this run, anything else is exit 2") {
  const std::string dir = tempDir("refuse"), ck = dir + "/alg2.ck";
  const std::string same =
      "verify '" + sourcePath("shapes/squares-centre/square-05.shape") + "' --rules alg2";
  REQUIRE(runCairn(same + " --checkpoint '" + ck + "' --checkpoint-every 0 --max-states 2000")
              .exitCode == 3);
  const std::string bytes = slurp(ck);
  const Layout at = layoutOf(bytes);
  REQUIRE(getU64(bytes, at.layers) >= 3);

  // Not a regular file, or an empty one: never a fresh start from the marker.
  writeFile(dir + "/empty.ck", "");
  refused(same, dir + "/empty.ck", "is empty, not a checkpoint");
  fs::create_directories(dir + "/folder.ck");
  refused(same, dir + "/folder.ck", "is a directory, not a checkpoint");
  refused(same, "/dev/null", "is a character device, not a checkpoint");
  REQUIRE(::mkfifo((dir + "/fifo.ck").c_str(), 0600) == 0);
  refused(same, dir + "/fifo.ck", "is a FIFO, not a checkpoint");  // and it does not wait
  refused(same, dir + "/missing.ck", "cannot read a checkpoint: No such file");
  {
    const auto r = runCairn(same + " --resume ''");
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("expected a checkpoint file") != std::string::npos);
  }
  // Damaged, foreign or of another version.
  writeFile(dir + "/cut.ck", bytes.substr(0, bytes.size() - 100));
  refused(same, dir + "/cut.ck", "truncated or damaged (its checksum differs)");
  writeFile(dir + "/text.ck", "cairn-checkpoint\nnot really\n");
  refused(same, dir + "/text.ck", "not a cairn checkpoint");
  refused(same, sourcePath("shapes/squares-centre/square-05.shape"), "not a cairn checkpoint");
  std::string crafted = bytes;
  setU64(crafted, 17, 2);
  writeFile(dir + "/format.ck", resealed(crafted));
  refused(same, dir + "/format.ck", "the checkpoint has format 2, this cairn reads format 1");
  crafted = bytes;
  const std::size_t version = crafted.find("cairn=", at.fingerprint) + 6;
  crafted[version] = crafted[version] == '9' ? '8' : '9';
  writeFile(dir + "/version.ck", resealed(crafted));
  refused(same, dir + "/version.ck", "the checkpoint was written for cairn ");
  refused("verify '" + sourcePath("shapes/squares-centre/square-04.shape") + "' --rules alg2", ck,
          "the checkpoint was written for design");

  // Crafted with the checksum recomputed: impossible contents are named, never used.
  struct Craft {
    const char* name;
    std::size_t field;
    std::uint64_t value;
    const char* says;
  };
  const std::uint64_t layers = getU64(bytes, at.layers), states = getU64(bytes, at.states);
  const Craft crafts[] = {
      {"layers", at.layers, std::uint64_t{1} << 40, "layers done, more than a design of 25 cells"},
      {"layers-25", at.layers, 25, "layers done, more than a design of 25 cells"},
      {"width", at.width, 3, "its keys are 3 words wide"},
      {"states", at.states, states + 1, "the layer sizes do not add up to the states"},
      {"layer-0", at.layerSizes, 0, "a layer's size is 0"},
      {"layer-1", at.layerSizes + 8, getU64(bytes, at.layerSizes + 8) + 1,
       "the layer sizes do not add up"},
      {"violations", at.width + 40, states * 100, "more violations than states"},
      {"mask", at.mask, 3, "a counterexample's violations without its path"},
      {"path", at.pathLength, layers, "a counterexample path in a search that stops at one"},
      {"parts", at.parts, std::uint64_t{1} << 60, "its number of parts"},
      {"part-size", at.parts + 8, std::uint64_t{1} << 50, "truncated or damaged"},
      {"stored", at.parts + 16, layers + 1, "part 0 does not hold"},
      {"layer-count", at.parts + 24, std::uint64_t{1} << 61, "a layer's size exceeds its bytes"},
  };
  for (const Craft& c : crafts) {
    crafted = bytes;
    setU64(crafted, c.field, c.value);
    writeFile(dir + "/" + c.name + ".ck", resealed(crafted));
    refused(same, dir + "/" + c.name + ".ck", c.says);
  }
  // Bytes past the last part.
  crafted = bytes;
  crafted.insert(crafted.size() - 8, std::string(8, '\0'));
  writeFile(dir + "/tail.ck", resealed(crafted));
  refused(same, dir + "/tail.ck", "bytes beyond its parts");

  // Every byte of the keys changed in turn (a sample, seeded), the checksum recomputed: whatever
  // the result, an answer (a verdict or a limit) or exit 2 with a message, never a crash or an
  // internal error. The resumed runs stop at a few thousand states.
  std::mt19937 random(11);
  std::uniform_int_distribution<std::size_t> where(at.parts + 8, bytes.size() - 9);
  int refusedCount = 0;
  for (int i = 0; i < 40; ++i) {
    crafted = bytes;
    const std::size_t p = where(random);
    crafted[p] = static_cast<char>(crafted[p] ^ (1 << (i % 8)));
    writeFile(dir + "/flip.ck", resealed(crafted));
    const auto r = runCairn(same + " --max-states 4000 --resume '" + dir + "/flip.ck'");
    INFO("byte " << p << " bit " << i % 8 << ": " << r.err);
    CHECK((r.exitCode == 1 || r.exitCode == 2 || r.exitCode == 3));
    if (r.exitCode == 2) {
      ++refusedCount;
      CHECK(r.err.find("cannot resume from this checkpoint: the checkpoint is damaged") !=
            std::string::npos);
    }
    CHECK(r.err.find("internal error") == std::string::npos);
  }
  CHECK(refusedCount > 20);
  fs::remove_all(dir);
}

TEST_CASE("verify --resume checks a counterexample path a checkpoint carries, step by step") {
  const std::string dir = tempDir("path"), ck = dir + "/path.ck";
  const std::string same = "verify '" + sourcePath("shapes/squares-centre/square-05.shape") +
                           "' --rules physical --explore-all";
  // Stopped after the counterexample (found at 4 attachments) is known.
  REQUIRE(runCairn(same + " --checkpoint '" + ck + "' --checkpoint-every 0 --max-states 3000")
              .exitCode == 1);
  const std::string bytes = slurp(ck);
  const Layout at = layoutOf(bytes);
  const std::uint64_t width = getU64(bytes, at.width), length = getU64(bytes, at.pathLength);
  REQUIRE(length == 5);
  // The untouched checkpoint resumes to the uninterrupted document.
  const auto whole = runCairn(same + " --json");
  const auto resumed = runCairn(same + " --json --resume '" + ck + "'");
  REQUIRE(resumed.exitCode == 1);
  CHECK(comparable(resumed.out) == comparable(whole.out));
  std::string crafted = bytes;
  // Step 2 replaced by step 1: no attachment leads there.
  for (std::uint64_t w = 0; w < width; ++w)
    setU64(crafted, at.path + 8 * (2 * width + w), getU64(bytes, at.path + 8 * (width + w)));
  writeFile(dir + "/step.ck", resealed(crafted));
  refused(same, dir + "/step.ck", "step 2 of its counterexample path is no attachment");
  crafted = bytes;
  setU64(crafted, at.mask, 7);  // the state does not show all three violations
  writeFile(dir + "/mask.ck", resealed(crafted));
  refused(same, dir + "/mask.ck", "its counterexample's last state does not show");
  crafted = bytes;
  setU64(crafted, at.mask + 8, 9);  // the counterexample's layer against its path
  writeFile(dir + "/cxlayer.ck", resealed(crafted));
  refused(same, dir + "/cxlayer.ck", "its counterexample path does not fit its layers");
  fs::remove_all(dir);
}

// ---- what is not a sweep state ----------------------------------------------------------------

namespace {

// The checksum of sweep-state.json, as cairn sweep computes it (FNV-1a of the document without
// its checksum, as nlohmann::json::dump() prints it).
std::string stateChecksum(nlohmann::json j) {
  j.erase("checksum");
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : j.dump()) h = (h ^ static_cast<std::uint8_t>(c)) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace

TEST_CASE("sweep --out continues only from its own sweep-state.json, anything else is exit 2") {
  const std::string dir = tempDir("state"), state = dir + "/sweep-state.json";
  const std::string command = "sweep --max-cells 7 --rules row,physical --out '" + dir + "'";
  const auto first = runCairn(command + " --json");
  REQUIRE(first.exitCode == 1);
  // Run again on a finished state: the same document.
  const auto again = runCairn(command + " --json");
  REQUIRE(again.exitCode == 1);
  CHECK(comparable(again.out) == comparable(first.out));
  const std::string good = slurp(state);
  const nlohmann::json doc = nlohmann::json::parse(good);
  CHECK(doc["format"] == "cairn-sweep-state 2");
  CHECK(doc["checksum"] == stateChecksum(doc));

  const auto refusedState = [&](const std::string& says) {
    INFO("expecting '" << says << "'");
    const auto r = runCairn(command);
    INFO(r.err);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(state) != std::string::npos);
    CHECK(r.err.find(says) != std::string::npos);
    CHECK(r.err.find("internal error") == std::string::npos);
  };
  writeFile(state, "");
  refusedState("is empty, not a sweep state");
  writeFile(state, "hello");
  refusedState("malformed sweep state");
  fs::remove(state);
  fs::create_directories(state);
  refusedState("is a directory, not a sweep state");
  fs::remove(state);
  REQUIRE(::mkfifo(state.c_str(), 0600) == 0);
  refusedState("is a FIFO, not a sweep state");
  fs::remove(state);

  const auto craft = [&](auto change, bool reseal) {
    nlohmann::json j = doc;
    change(j);
    if (reseal) j["checksum"] = stateChecksum(j);
    writeFile(state, j.dump(1));
  };
  auto& row7 = doc["sweeps"][1]["sizes"][6];  // physical, 7 cells
  REQUIRE(row7["cells"] == 7);
  REQUIRE(row7["failing_designs"].get<int>() > 0);
  craft([](nlohmann::json& j) { j["format"] = "cairn-sweep-state 1"; j.erase("checksum"); }, false);
  refusedState("a sweep state of format 1, written by an older cairn");
  craft([](nlohmann::json& j) { j["sweeps"][1]["sizes"][6]["correct"] = 1; }, false);
  refusedState("the sweep state is damaged (its checksum differs)");
  craft([](nlohmann::json& j) { j["cairn"] = "0.0.0"; }, true);
  refusedState("a sweep state of cairn 0.0.0");
  // The markers an interruption used to leave in the table.
  craft([&](nlohmann::json& j) {
    auto& r = j["sweeps"][1]["sizes"][6];
    r["correct"] = r["correct"].get<int>() - 5;
    r["incomplete"] = 5;
  }, true);
  refusedState("row of 7 cells is impossible: it holds incomplete markers");
  craft([](nlohmann::json& j) {
    auto& r = j["sweeps"][0]["sizes"][3];
    r["correct"] = r["correct"].get<int>() + 1;
  }, true);
  refusedState("row of 4 cells is impossible: its verdicts do not add up to its markers");
  craft([](nlohmann::json& j) {
    auto& r = j["sweeps"][1]["sizes"][6];
    r["designs"] = r["designs"].get<int>() + 1;
    r["designs_total"] = r["designs_total"].get<int>() + 1;
    r["orientations"] = r["orientations"].get<int>() + 1;
  }, true);
  refusedState("the resumed state has 108 designs of 7 cells, the enumeration 107");
  craft([](nlohmann::json& j) {
    j["sweeps"][1]["sizes"][6]["first_failure"]["trace"] = {{40, 40}};
  }, true);
  refusedState("its first failure's trace leaves the design");
  craft([](nlohmann::json& j) { j["sweeps"][1]["sizes"][6]["first_failure"]["marker_index"] = 70; },
        true);
  refusedState("its first failure's marker");
  craft([](nlohmann::json& j) { j["sweeps"][1]["sizes"][6]["cells"] = 3; }, true);
  refusedState("its sizes are not in ascending order");
  craft([](nlohmann::json& j) { j["sweeps"][1]["sizes"][6]["states"] = "many"; }, true);
  refusedState("malformed sweep state");
  // The state it wrote is accepted again.
  writeFile(state, good);
  CHECK(runCairn(command).exitCode == 1);
  fs::remove_all(dir);
}
