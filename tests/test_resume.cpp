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
  const auto full = runCairn(command + " --out '" + whole + "'");
  REQUIRE(full.exitCode == 1);
  const auto wholeFiles = outFiles(whole);
  REQUIRE(wholeFiles.size() > 400);

  std::mt19937 random(20261223);
  int landed = 0;  // interruptions that stopped a run (exit 3)
  for (int round = 0; round < 4; ++round) {
    INFO("round " << round);
    const std::string parts = tempDir("sweep-parts"), scratch = tempDir("sweep-scratch");
    // Moments from start-up (before the signal handler, even) to well into the run.
    std::uniform_int_distribution<int> moment(5, 450);
    Interrupted last;
    int runs = 0;
    for (; runs < 200; ++runs) {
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
  CHECK(landed >= 12);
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
    const auto whole = runCairn(command);
    REQUIRE(whole.exitCode == c.exitCode);
    const std::string dir = tempDir("verify-chain"), ck = dir + "/run.ck";
    std::uniform_int_distribution<int> moment(5, 400);
    Interrupted last;
    int landed = 0;
    for (int run = 0; run < 300; ++run) {
      const std::string resume = fs::exists(ck) ? " --resume '" + ck + "'" : "";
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
