// `verify --mpi` on two ranks (mpirun) and as one process, and `--checkpoint`/`--resume`: every
// run must give the document the ordinary single-process search gives (verdict, counts, layer
// sizes, counterexample), apart from the seconds and the `mpi` and `checkpoint` objects.

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/CliRunner.h"
#include "tests/JsonMasks.h"

using cairn::test::runCairn;
using cairn::test::sourcePath;

namespace {

std::string mpirun() {
  // Two ranks on this machine however many cores it has; the tests run as root in CI.
  return std::string("'") + CAIRN_MPIEXEC +
         "' -q -np 2 --oversubscribe --allow-run-as-root '" + CAIRN_BINARY + "' ";
}

bool haveMpi() { return CAIRN_HAVE_MPI != 0; }

// The cases that need mpirun carry the tag MPI_CASE. Built without MPI they are hidden ([.]) from
// a plain run of this binary, and tests/CMakeLists.txt registers them with ctest as disabled, so
// they are reported as not run instead of passing with nothing checked. Run by name anyway, they
// fail and say why.
#if CAIRN_HAVE_MPI
#define MPI_CASE "[mpi]"
#else
#define MPI_CASE "[.][mpi]"
#endif

void requireMpi() {
  if (!haveMpi())
    FAIL("cairn was built without MPI (CAIRN_MPI=OFF or no MPI found): this case needs mpirun");
}

// Runs `mpirun -np 2 cairn ARGS` as runCairn() runs cairn.
cairn::test::CliResult runOnTwoRanks(const std::string& args) {
  const std::string base = "/tmp/cairn_mpi_test_" + std::to_string(::getpid());
  const std::string cmd = mpirun() + args + " >" + base + ".out 2>" + base + ".err </dev/null";
  const int status = std::system(cmd.c_str());
  cairn::test::CliResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = cairn::test::slurp(base + ".out");
  r.err = cairn::test::slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

nlohmann::json comparable(const std::string& out) {
  nlohmann::json j = cairn::test::withoutSeconds(nlohmann::json::parse(out));
  j.erase("mpi");
  j.erase("checkpoint");
  return j;
}

std::string design(const std::string& name) { return "'" + sourcePath("shapes/" + name) + "'"; }

std::string scratch(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("cairn_ck_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

struct Case {
  const char* shape;
  const char* args;
  int exitCode;
};
// A correct design, two counterexamples (one with protocol state), and --explore-all.
const Case kCases[] = {
    {"squares-centre/square-04.shape", "--rules row", 0},
    {"paper/fig5.shape", "--rules physical", 1},
    {"paper/fig5.shape", "--rules alg2", 1},
    {"squares-centre/square-04.shape", "--rules alg2 --explore-all", 0},
    {"paper/fig5.shape", "--rules alg2 --explore-all", 1},
};

using Runner = cairn::test::CliResult (*)(const std::string&);

// `verify SHAPE ARGS --json` as one ordinary process and by `run` with --mpi (on `ranks` ranks):
// both end with `exitCode`, rank 0 alone prints (one document), and the two documents come back
// comparable, the single-process one first.
std::pair<nlohmann::json, nlohmann::json> bothWays(Runner run, int ranks, const char* shape,
                                                   const char* args, int exitCode) {
  const std::string command = "verify " + design(shape) + " " + args + " --json";
  const auto one = runCairn(command);
  REQUIRE(one.exitCode == exitCode);
  const auto spread = run(command + " --mpi");
  REQUIRE(spread.exitCode == exitCode);
  const auto doc = nlohmann::json::parse(spread.out);
  CHECK(doc["mpi"]["ranks"] == ranks);
  if (ranks > 1) CHECK(doc["mpi"]["bytes_sent"].get<std::uint64_t>() > 0);
  return {comparable(one.out), comparable(spread.out)};
}

// Every case run by `run` with --mpi (on `ranks` ranks) against the ordinary single-process run.
void agreesWithSingleProcess(Runner run, int ranks) {
  requireMpi();
  for (const Case& c : kCases) {
    INFO(c.shape << " " << c.args << " on " << ranks << " ranks");
    const auto [single, spread] = bothWays(run, ranks, c.shape, c.args, c.exitCode);
    CHECK(spread == single);
  }
}

}  // namespace

TEST_CASE("verify --mpi on two ranks gives the single-process verdict, counts and counterexample",
          MPI_CASE) {
  agreesWithSingleProcess(runOnTwoRanks, 2);
}

TEST_CASE("verify --mpi without mpirun runs as one process with the same answer", MPI_CASE) {
  agreesWithSingleProcess(runCairn, 1);
}

TEST_CASE("verify --mpi stops every rank at a limit with exit 3", MPI_CASE) {
  requireMpi();
  const std::string base = "verify " + design("squares-centre/square-05.shape") + " --rules row --json --mpi";
  const auto states = runOnTwoRanks(base + " --max-states 5000");
  REQUIRE(states.exitCode == 3);
  const auto doc = nlohmann::json::parse(states.out);
  CHECK(doc["verdict"] == "incomplete");
  CHECK(doc["limit"] == "states");
  CHECK(doc["states"].get<std::uint64_t>() <= 5000);
  // The single-process search stops at the same layer.
  const auto one = runCairn("verify " + design("squares-centre/square-05.shape") +
                            " --rules row --json --max-states 5000");
  REQUIRE(one.exitCode == 3);
  CHECK(comparable(states.out) == comparable(one.out));
}

TEST_CASE("verify resumed after --max-states gives the uninterrupted run's document") {
  for (const Case& c : kCases) {
    // Across rank counts for a correct design and for a counterexample (mpirun takes a second).
    const bool acrossRanks = haveMpi() && (&c == &kCases[0] || &c == &kCases[4]);
    INFO(c.shape << " " << c.args);
    const std::string args = "verify " + design(c.shape) + " " + c.args + " --json";
    const auto whole = runCairn(args);
    const std::string ck = scratch("resume.ck");
    std::filesystem::remove(ck);
    // Stopped after a few layers, then resumed; once more from the later checkpoint.
    for (const char* limit : {"40", "150"}) {
      const auto stopped = runCairn(args + " --checkpoint '" + ck +
                                    "' --checkpoint-every 0 --max-states " + limit);
      if (stopped.exitCode != 3) {
        // The search ended (a counterexample) before the limit: nothing to resume.
        CHECK(comparable(stopped.out) == comparable(whole.out));
        continue;
      }
      REQUIRE(std::filesystem::exists(ck));
      CHECK(nlohmann::json::parse(stopped.out)["checkpoint"]["written"].get<int>() >= 1);
      const auto resumed = runCairn(args + " --resume '" + ck + "'");
      REQUIRE(resumed.exitCode == c.exitCode);
      CHECK(nlohmann::json::parse(resumed.out)["checkpoint"]["resumed_layer"].get<int>() > 0);
      CHECK(comparable(resumed.out) == comparable(whole.out));
      if (acrossRanks && std::string(limit) == "150") {
        // A checkpoint holds every rank's states: it resumes on another number of ranks.
        const auto onTwo = runOnTwoRanks(args + " --mpi --resume '" + ck + "'");
        REQUIRE(onTwo.exitCode == c.exitCode);
        CHECK(comparable(onTwo.out) == comparable(whole.out));
        const std::string ck2 = scratch("resume2.ck");
        const auto stoppedOnTwo = runOnTwoRanks(args + " --mpi --checkpoint '" + ck2 +
                                                "' --checkpoint-every 0 --max-states " + limit);
        REQUIRE(stoppedOnTwo.exitCode == 3);
        const auto fromTwo = runCairn(args + " --resume '" + ck2 + "'");
        CHECK(comparable(fromTwo.out) == comparable(whole.out));
        std::filesystem::remove(ck2);
      }
    }
    std::filesystem::remove(ck);
  }
}

TEST_CASE("verify resumed after SIGTERM gives the uninterrupted run's document") {
  const std::string args =
      "verify " + design("squares-centre/square-06.shape") + " --rules row --json";
  const std::string ck = scratch("term.ck"), out = scratch("term.json");
  std::filesystem::remove(ck);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const std::string cmd = std::string("exec '") + CAIRN_BINARY + "' " + args +
                            " --checkpoint '" + ck + "' --checkpoint-every 0 >'" + out +
                            "' 2>/dev/null";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // SIGTERM once the first checkpoint is there.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!std::filesystem::exists(ck) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  const auto whole = runCairn(args);
  REQUIRE(whole.exitCode == 0);
  if (code == 0) {
    WARN("the search ended before the signal arrived; comparing the finished run only");
    CHECK(comparable(cairn::test::slurp(out)) == comparable(whole.out));
  } else {
    REQUIRE(code == 3);
    const auto stopped = nlohmann::json::parse(cairn::test::slurp(out));
    CHECK(stopped["limit"] == "interrupted");
    const auto resumed = runCairn(args + " --resume '" + ck + "'");
    REQUIRE(resumed.exitCode == 0);
    CHECK(comparable(resumed.out) == comparable(whole.out));
  }
  std::filesystem::remove(ck);
  std::filesystem::remove(out);
}

TEST_CASE("verify --resume refuses a checkpoint of another run with exit 2 and says why") {
  const std::string ck = scratch("refuse.ck");
  const auto made = runCairn("verify " + design("squares-centre/square-05.shape") +
                             " --rules alg2 --checkpoint '" + ck +
                             "' --checkpoint-every 0 --max-states 100");
  REQUIRE(made.exitCode == 3);
  struct Refusal {
    std::string args, says;
  };
  const Refusal refusals[] = {
      {design("squares-centre/square-04.shape") + " --rules alg2", "design"},
      {design("squares-centre/square-05.shape") + " --rules row", "rules alg2, this run has rules row"},
      {design("squares-centre/square-05.shape") + " --rules alg2 --explore-all", "explore-all"},
      {design("squares-centre/square-05.shape") + " --rules alg2 --marker 1,0", "design"},
  };
  for (const Refusal& r : refusals) {
    INFO(r.args);
    const auto res = runCairn("verify " + r.args + " --resume '" + ck + "'");
    CHECK(res.exitCode == 2);
    CHECK(res.err.find("cannot resume from this checkpoint") != std::string::npos);
    CHECK(res.err.find(r.says) != std::string::npos);
  }
  // Damaged and foreign files.
  const std::string cut = scratch("cut.ck");
  {
    const std::string bytes = cairn::test::slurp(ck);
    std::FILE* f = std::fopen(cut.c_str(), "wb");
    REQUIRE(f);
    std::fwrite(bytes.data(), 1, bytes.size() / 2, f);
    std::fclose(f);
  }
  const std::string same = design("squares-centre/square-05.shape") + " --rules alg2";
  auto res = runCairn("verify " + same + " --resume '" + cut + "'");
  CHECK(res.exitCode == 2);
  CHECK(res.err.find("truncated or damaged") != std::string::npos);
  res = runCairn("verify " + same + " --resume " + design("squares-centre/square-05.shape"));
  CHECK(res.exitCode == 2);
  CHECK(res.err.find("not a cairn checkpoint") != std::string::npos);
  res = runCairn("verify " + same + " --resume /nonexistent/cairn.ck");
  CHECK(res.exitCode == 2);
  // Options the distributed driver does not take are refused before any work.
  res = runCairn("verify " + same + " --checkpoint-every 5");
  CHECK(res.exitCode == 2);
  res = runCairn("verify " + same + " --all-markers --checkpoint '" + ck + "'");
  CHECK(res.exitCode == 2);
  res = runCairn("verify " + same + " --symmetry --resume '" + ck + "'");
  CHECK(res.exitCode == 2);
  std::filesystem::remove(ck);
  std::filesystem::remove(cut);
}

TEST_CASE("verify without --mpi never starts MPI", MPI_CASE) {
  requireMpi();
  // A transport that does not exist makes MPI_Init fail: a run that started MPI would end there.
  const std::string args = "verify " + design("paper/fig5.shape") + " --rules row --json";
  const auto normal = runCairn(args);
  REQUIRE(normal.exitCode == 0);
  ::setenv("OMPI_MCA_pml", "cairn-no-such-transport", 1);
  const auto plain = runCairn(args);
  const auto withMpi = runCairn(args + " --mpi");
  ::unsetenv("OMPI_MCA_pml");
  CHECK(plain.exitCode == 0);
  CHECK(comparable(plain.out) == comparable(normal.out));
  CHECK(withMpi.exitCode != 0);
}

// ---- robot level (--robots) ------------------------------------------------------------------

namespace {

struct RobotCase {
  const char* shape;
  const char* args;
  int exitCode;
  const char* kind;  // the counterexample's, or "" for none
};
// A correct design (with robot symmetry), a safety counterexample, a dead end after 20 steps,
// and a --max-states cut inside a BFS depth.
const RobotCase kRobotCases[] = {
    {"paper/square-02.shape", "--robots 3 --algorithm 1A --symmetry", 0, ""},
    {"paper/square-02.shape", "--robots 2 --algorithm 1B", 0, ""},
    {"adversarial/hole-one-cell.shape", "--robots 2 --algorithm 2", 1, "blocked"},
    {"adversarial/marker-edge-into-notch-1a.shape", "--robots 2 --algorithm 2 --collisions wait", 1,
     "dead_end"},
    {"paper/square-02.shape", "--robots 2 --algorithm 1B --max-states 777", 3, ""},
};

// Every robot-level case run by `run` with --mpi against the single-process run, the documents
// compared as text once the seconds and the `mpi` object are taken out.
void robotAgreesWithSingleProcess(Runner run, int ranks) {
  std::size_t compared = 0;
  for (const RobotCase& c : kRobotCases) {
    INFO(c.shape << " " << c.args << " on " << ranks << " ranks");
    const auto [single, spread] = bothWays(run, ranks, c.shape, c.args, c.exitCode);
    REQUIRE(single["states"].get<std::uint64_t>() > 0);
    if (*c.kind == 0)
      CHECK(single["counterexample"].is_null());
    else
      CHECK(single["counterexample"]["kind"] == c.kind);
    CHECK(spread.dump() == single.dump());
    ++compared;
  }
  CHECK(compared == std::size(kRobotCases));
}

}  // namespace

TEST_CASE("verify --robots --mpi on two ranks gives the single-process document", MPI_CASE) {
  requireMpi();
  robotAgreesWithSingleProcess(runOnTwoRanks, 2);
}

TEST_CASE("verify --robots --mpi without mpirun runs as one process with the same document",
          MPI_CASE) {
  requireMpi();
  robotAgreesWithSingleProcess(runCairn, 1);
}

TEST_CASE("verify --robots refuses checkpoints") {
  const std::string args = "verify " + design("paper/square-03.shape") + " --robots 3 --algorithm 1B";
  for (const char* option : {" --checkpoint /tmp/cairn-robot.ck", " --resume /tmp/cairn-robot.ck"}) {
    const auto r = runCairn(args + option);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("writes no checkpoints") != std::string::npos);
  }
}

TEST_CASE("verify --robots --mpi: a time limit gives exit 3 on every rank", MPI_CASE) {
  requireMpi();
  const std::string args = "verify " + design("paper/square-03.shape") + " --robots 3 --algorithm 1B";
  const auto limited = runOnTwoRanks(args + " --json --mpi --time-limit 1");
  REQUIRE(limited.exitCode == 3);
  const auto doc = nlohmann::json::parse(limited.out);
  CHECK(doc["verdict"] == "incomplete");
  CHECK(doc["limit"] == "time");
  CHECK(doc["liveness_checked"] == false);
}

// ---- sweep --mpi -----------------------------------------------------------------------------

namespace {

// The table without its last column (CPU seconds); at least `rows` lines or the test fails.
std::string tableWithoutTimes(const std::string& table, std::size_t rows) {
  std::istringstream in(table);
  std::string out;
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line); ++lines)
    out += line.substr(0, line.find_last_not_of(' ', line.find_last_of(' '))) + "\n";
  REQUIRE(lines >= rows);
  return out;
}

// sweep.csv without its time columns (cpu_seconds, wall_seconds), line by line.
std::string csvWithoutTimes(const std::string& csv) {
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  std::vector<bool> keep;
  {
    std::istringstream h(header);
    for (std::string field; std::getline(h, field, ',');)
      keep.push_back(field != "cpu_seconds" && field != "wall_seconds");
  }
  REQUIRE(std::count(keep.begin(), keep.end(), false) == 2);
  std::string out;
  std::istringstream whole(csv);
  for (std::string line; std::getline(whole, line);) {
    std::istringstream l(line);
    std::size_t i = 0;
    for (std::string field; std::getline(l, field, ','); ++i)
      if (i >= keep.size() || keep[i]) out += field + ",";
    out += "\n";
  }
  return out;
}

// Every .shape file under `root`, by relative path, with `root` in their replay lines made "DIR".
std::map<std::string, std::string> shapeFiles(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.path().extension() == ".shape") {
      std::string text = cairn::test::slurp(e.path().string());
      for (std::size_t at; (at = text.find(root)) != std::string::npos;)
        text.replace(at, root.size(), "DIR");
      files[std::filesystem::relative(e.path(), root).string()] = text;
    }
  return files;
}

std::string freshDir(const std::string& name) {
  const std::string d = scratch(name);
  std::filesystem::remove_all(d);
  return d;
}

struct SweepCase {
  const char* args;
  int exitCode;
  std::size_t tableRows;  // lines of the table, its header included
  bool failing;           // some design fails: --out holds .shape files
};
// A correct class, two rule sets with failures, and alg1 1A (every free face of the marker).
const SweepCase kSweeps[] = {
    {"--max-cells 6 --rules row", 0, 7, false},
    {"--max-cells 7 --rules physical,alg1", 1, 15, true},
    {"--max-cells 7 --min-cells 4 --rules alg1:1A,alg2", 1, 9, true},
};

}  // namespace

TEST_CASE("sweep --mpi on two ranks prints and writes what one process does", MPI_CASE) {
  requireMpi();
  std::uint64_t elsewhere = 0;  // designs rank 1 verified
  for (const SweepCase& c : kSweeps) {
    INFO("sweep " << c.args);
    const std::string args = std::string("sweep ") + c.args;
    // The table.
    const auto one = runCairn(args);
    REQUIRE(one.exitCode == c.exitCode);
    const auto two = runOnTwoRanks(args + " --mpi");
    REQUIRE(two.exitCode == c.exitCode);
    CHECK(tableWithoutTimes(two.out, c.tableRows) == tableWithoutTimes(one.out, c.tableRows));
    CHECK(two.err.find("on 2 ranks") != std::string::npos);
    // The document and the --out directory.
    const std::string dirOne = freshDir("sweep-one"), dirTwo = freshDir("sweep-two");
    const auto oneJson = runCairn(args + " --json --out '" + dirOne + "'");
    REQUIRE(oneJson.exitCode == c.exitCode);
    const auto twoJson = runOnTwoRanks(args + " --json --mpi --out '" + dirTwo + "'");
    REQUIRE(twoJson.exitCode == c.exitCode);
    const auto doc = nlohmann::json::parse(twoJson.out);
    REQUIRE(doc.contains("mpi"));
    CHECK(doc["mpi"]["ranks"] == 2);
    CHECK(doc["mpi"]["bytes_sent"].get<std::uint64_t>() > 0);
    // Every design was verified once, by one rank or the other.
    std::uint64_t designs = 0, byRank = 0;
    const auto sweeps = doc.contains("sweeps") ? doc["sweeps"] : nlohmann::json::array({doc});
    for (const auto& sweep : sweeps) {
      designs = 0;
      for (const auto& size : sweep["sizes"]) designs += size["designs"].get<std::uint64_t>();
    }
    REQUIRE(doc["mpi"]["designs_by_rank"].size() == 2);
    for (const auto& d : doc["mpi"]["designs_by_rank"]) byRank += d.get<std::uint64_t>();
    CHECK(designs > 0);
    CHECK(byRank == designs);
    elsewhere += doc["mpi"]["designs_by_rank"][1].get<std::uint64_t>();
    CHECK(!nlohmann::json::parse(oneJson.out).contains("mpi"));
    CHECK(comparable(twoJson.out) == comparable(oneJson.out));
    CHECK(csvWithoutTimes(cairn::test::slurp(dirTwo + "/sweep.csv")) ==
          csvWithoutTimes(cairn::test::slurp(dirOne + "/sweep.csv")));
    const auto filesOne = shapeFiles(dirOne), filesTwo = shapeFiles(dirTwo);
    CHECK(filesOne.empty() != c.failing);
    CHECK(filesTwo == filesOne);
    // Without mpirun, --mpi runs as one process, to the same document.
    const auto alone = runCairn(args + " --json --mpi");
    REQUIRE(alone.exitCode == c.exitCode);
    CHECK(nlohmann::json::parse(alone.out)["mpi"]["ranks"] == 1);
    CHECK(comparable(alone.out) == comparable(runCairn(args + " --json").out));
    std::filesystem::remove_all(dirOne);
    std::filesystem::remove_all(dirTwo);
  }
  // The work was shared, not all done by rank 0.
  CHECK(elsewhere > 0);
}

TEST_CASE("sweep --mpi stopped by --time-limit on two ranks resumes from --out to the same table",
          MPI_CASE) {
  requireMpi();
  const std::string whole = freshDir("sweep-whole"), parts = freshDir("sweep-parts");
  const std::string command = "sweep --max-cells 9 --rules physical,alg2";
  const auto full = runCairn(command + " --json --out '" + whole + "'");
  REQUIRE(full.exitCode == 1);
  // Each stopped run says how far it got, and the state it left says the same; the limit grows
  // with every restart so that a loaded machine still gets through.
  int stops = 0;
  cairn::test::CliResult last;
  for (int i = 0; i < 100; ++i) {
    const double limit = 0.1 * (1.0 + i);
    last = runOnTwoRanks(command + " --json --mpi --out '" + parts + "' --time-limit " +
                         std::to_string(limit));
    if (last.exitCode != 3) break;
    ++stops;
    CHECK(last.err.find("stopped by --time-limit at ") != std::string::npos);
    const auto doc = nlohmann::json::parse(last.out);
    CHECK(doc["complete"] == false);
    REQUIRE(doc["limit"] == "time");
    const int cells = doc["limit_detail"]["cells"];
    const auto done = doc["limit_detail"]["designs_done"].get<std::uint64_t>();
    const auto state = nlohmann::json::parse(cairn::test::slurp(parts + "/sweep-state.json"));
    std::size_t checked = 0;
    for (const auto& sweep : state["sweeps"])
      for (const auto& size : sweep["sizes"]) {
        if (size["cells"].get<int>() < cells) CHECK(size["complete"] == true);
        if (size["cells"].get<int>() != cells) continue;
        CHECK(size["designs"].get<std::uint64_t>() == done);
        ++checked;
      }
    CHECK(checked == 2);
  }
  CHECK(stops >= 2);
  REQUIRE(last.exitCode == 1);
  CHECK(comparable(last.out) == comparable(full.out));
  const auto fullTable = runCairn(command + " --out '" + whole + "'");
  const auto partsTable = runOnTwoRanks(command + " --mpi --out '" + parts + "'");
  REQUIRE(partsTable.exitCode == 1);
  CHECK(tableWithoutTimes(partsTable.out, 19) == tableWithoutTimes(fullTable.out, 19));
  const auto filesWhole = shapeFiles(whole);
  CHECK(filesWhole.size() > 10);
  CHECK(shapeFiles(parts) == filesWhole);
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(parts);
}

TEST_CASE("sweep --mpi: a rank 0 that cannot use --out ends every rank with exit 2", MPI_CASE) {
  requireMpi();
  const std::string dir = freshDir("sweep-bad");
  std::filesystem::create_directories(dir);
  {
    std::FILE* f = std::fopen((dir + "/sweep-state.json").c_str(), "w");
    REQUIRE(f);
    std::fputs("{\"format\": \"something else\"}\n", f);
    std::fclose(f);
  }
  const auto r = runOnTwoRanks("sweep --max-cells 6 --rules row --mpi --out '" + dir + "'");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("not a cairn sweep state") != std::string::npos);
  CHECK(r.out.empty());
  std::filesystem::remove_all(dir);
}
