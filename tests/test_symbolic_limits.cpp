// The symbolic engines inside every limit: --time-limit, an interruption (SIGINT, SIGTERM) and
// --max-memory (or the default cap) end induction, the PDR/BMC portfolio and `auto` with exit 3
// and one JSON document naming the limit, on designs far too large for any machine to finish;
// a design whose encoding cannot fit is refused before it is built; ABC runs under its share of
// the memory limit and is killed at the deadline.
//
// No test asserts how long a run took. Every command runs under `timeout 60` (then exit 124 or
// 137, which no assertion accepts), the generous bound of "it ended"; memory is asserted as the
// operating system counts it (the peak resident set of the process and its children).

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/CliDocument.h"
#include "tests/CliRunner.h"
#include "tests/TempDir.h"
#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Cnf.h"
#include "verifier/symbolic/Engine.h"
#include "verifier/symbolic/Induction.h"

using namespace cairn;
using namespace cairn::verifier;
using namespace cairn::verifier::symbolic;
using cairn::test::q;
namespace fs = std::filesystem;

namespace {

struct TempDir : cairn::test::TempDir {
  TempDir() : cairn::test::TempDir("cairn_symlimits") {}
};

// The full side × side square, marker in its north-west corner, as a shape file.
std::string squareFile(const TempDir& dir, int side) {
  const std::string path = dir / ("square-" + std::to_string(side) + ".shape");
  std::ofstream out(path);
  out << "name = square-" << side << "\n";
  for (int y = 0; y < side; ++y) {
    std::string row(static_cast<std::size_t>(side), '#');
    if (y == 0) row[0] = 'M';
    out << row << "\n";
  }
  return path;
}

geometry::ShapeMap square(int side) {
  std::vector<geometry::Cell> cells;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) cells.push_back({x, -y});
  return geometry::ShapeMap(cells);
}

struct Measured {
  int exitCode = -1;
  std::string out, err;
  long peakKiB = 0;  // the peak resident set of the command and its children
};

// `script` run by sh with stdout and stderr to files, waited for with wait4 for its peak memory.
Measured runShell(const TempDir& dir, const std::string& script) {
  static int n = 0;
  const std::string out = dir / ("run" + std::to_string(n) + ".out"),
                    err = dir / ("run" + std::to_string(n) + ".err");
  ++n;
  const std::string command = "exec >" + q(out) + " 2>" + q(err) + " </dev/null; " + script;
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  REQUIRE(::wait4(pid, &status, 0, &usage) == pid);
  Measured m;
  m.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  m.out = test::slurp(out);
  m.err = test::slurp(err);
  m.peakKiB = usage.ru_maxrss;
  fs::remove(out);
  fs::remove(err);
  return m;
}

// `cairn ARGS` (with `env` settings) under `timeout 60`.
std::string cairnCommand(const std::string& args, const std::string& env = "") {
  return (env.empty() ? "" : "env " + env + " ") + "timeout -k 5 60 " + q(CAIRN_BINARY) + " " +
         args;
}

Measured runMeasured(const TempDir& dir, const std::string& args, const std::string& env = "") {
  return runShell(dir, "exec " + cairnCommand(args, env));
}

// The document of a run stopped by `limit`, with exit 3.
nlohmann::json stoppedBy(const Measured& m, const std::string& limit) {
  INFO("stdout: " << m.out << "\nstderr: " << m.err);
  REQUIRE(m.exitCode == 3);
  REQUIRE_NOTHROW(nlohmann::json::parse(m.out));
  const auto doc = nlohmann::json::parse(m.out);
  CHECK(doc["verdict"] == "incomplete");
  CHECK(doc["limit"] == limit);
  CHECK(doc["states"].is_null());
  CHECK(doc["counterexample"].is_null());
  return doc;
}

// An executable `berkeley-abc` in `dir` running `body` (sh), for PATH=dir:$PATH.
std::string fakeAbc(const TempDir& dir, const std::string& body) {
  const fs::path bin = dir.path / "bin";
  fs::create_directories(bin);
  const fs::path exe = bin / "berkeley-abc";
  std::ofstream(exe) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(exe, fs::perms::owner_all);
  return "PATH=" + bin.string() + ":" + std::getenv("PATH");
}

}  // namespace

TEST_CASE("every symbolic engine ends at --time-limit on a design no machine finishes") {
  TempDir dir;
  // Induction took 376 s on the 40 × 40 square for row; these are 9 and, for the block
  // protocols' face latches, about 3 times its size in gates.
  const std::string big = squareFile(dir, 120), protocol = squareFile(dir, 40);
  struct Case {
    std::string file, rules, engine, answering;
  };
  for (const Case& c :
       {Case{big, "row", "induction", "induction"}, Case{big, "row", "pdr", "pdr"},
        Case{big, "row", "auto", "induction"}, Case{protocol, "alg2", "induction", "induction"},
        Case{protocol, "alg2-fixed", "pdr", "pdr"}, Case{protocol, "alg2", "auto", "pdr"}}) {
    INFO(c.rules << " --engine " << c.engine << " on " << c.file);
    // The default memory cap here: the engines are held to it too.
    const auto doc =
        stoppedBy(runMeasured(dir, "verify " + q(c.file) + " --rules " + c.rules + " --engine " +
                                       c.engine + " --time-limit 1 --json"),
                  "time");
    CHECK(doc["engine"] == c.answering);
    CHECK(doc["limit_detail"]["option"] == "--time-limit");
    CHECK(doc["limit_detail"]["engine"] == c.answering);
  }
  // The 1000 × 1000 square under the default memory cap: stopped while its circuit is built
  // (minutes and gigabytes), or refused up front where the cap is below what it needs.
  const bool fits = encodingBytesAtLeast(1'000'000, "row") < defaultMemoryLimit();
  stoppedBy(
      runMeasured(dir, "verify " + q(squareFile(dir, 1000)) + " --rules row --time-limit 1 --json"),
      fits ? "time" : "memory");
  // Nothing of ABC's was left in $TMPDIR.
  TempDir scratch;
  stoppedBy(runMeasured(dir, "verify " + q(big) + " --rules row --engine pdr --time-limit 1 --json",
                        "TMPDIR=" + scratch.path.string()),
            "time");
  CHECK(scratch.entries().empty());
}

TEST_CASE("SIGINT and SIGTERM end every symbolic engine with exit 3 and limit interrupted") {
  TempDir dir;
  const std::string big = squareFile(dir, 120), protocol = squareFile(dir, 40);
  for (const auto& [file, rules, engine, signal] :
       {std::tuple{big, "row", "induction", "INT"}, std::tuple{big, "row", "pdr", "TERM"},
        std::tuple{protocol, "alg2", "induction", "TERM"},
        std::tuple{protocol, "alg2", "pdr", "INT"}}) {
    INFO(rules << " --engine " << engine << ", SIG" << signal);
    // The signal goes to cairn itself; timeout bounds the whole script (whose paths hold no
    // quotes or spaces).
    const Measured m = runShell(
        dir, "exec timeout -k 5 60 sh -c " +
                 q(std::string(CAIRN_BINARY) + " verify " + file + " --rules " + rules +
                   " --engine " + engine + " --time-limit 50 --json & p=$!; sleep 1; kill -" +
                   signal + " $p; wait $p"));
    const auto doc = stoppedBy(m, "interrupted");
    CHECK(doc["limit_detail"].contains("engine"));
    CHECK_FALSE(doc["limit_detail"].contains("option"));
  }
}

TEST_CASE("a memory limit the encoding cannot fit is refused before anything is built") {
  TempDir dir;
  // By the cell count: at least 15 gates a cell under row, 450 bytes a gate.
  const std::string huge = squareFile(dir, 300);
  Measured m = runMeasured(dir, "verify " + q(huge) + " --rules row --max-memory 256M --json");
  auto doc = stoppedBy(m, "memory");
  CHECK(doc["limit_detail"]["option"] == "--max-memory");
  const std::string reason = doc["reason"];
  CHECK(reason.find("the circuit of these 90000 cells under row") != std::string::npos);
  CHECK(reason.find("more than the memory limit of 256 MiB: refused before building them") !=
        std::string::npos);
  CHECK(m.err.find(reason) != std::string::npos);
  // Nothing was built: the circuit alone would take 200 MB.
  CHECK(m.peakKiB < 100 * 1024);
  CHECK(m.err.find("induction round") == std::string::npos);

  // By the circuit's gates, once it is built: 832,000 gates at 400 bytes in the solver.
  m = runMeasured(dir, "verify " + q(squareFile(dir, 150)) +
                           " --rules row --engine induction --max-memory 300M --json");
  doc = stoppedBy(m, "memory");
  CHECK(std::string(doc["reason"]).find("gates of the circuit as one frame in the SAT solver") !=
        std::string::npos);
  CHECK(m.peakKiB < 300 * 1024);

  // The 1000 × 1000 square in 4 GiB, through the library: refused at once.
  const geometry::ShapeMap million = square(1000);
  CHECK(encodingBytesAtLeast(million.size(), "row") > (std::uint64_t{4} << 30));
  SymbolicOptions options;
  options.maxMemoryBytes = std::uint64_t{4} << 30;
  options.timeLimitSeconds = 30;
  const SymbolicOutcome o = verifySymbolically(million, "row", "symbolic", options);
  CHECK(o.verdict == Verdict::Incomplete);
  CHECK(o.limit == Limit::Memory);
  CHECK(o.reason.find("1000000 cells") != std::string::npos);
}

TEST_CASE("the memory limit holds while the encoding is built and solved") {
  TempDir dir;
  // The 150 × 150 square's step passes the estimate from its gates (55 MB of circuit and 333 MB
  // for the frame under 460 MB) but needs about 550 MB: the resident memory stops it.
  const std::string file = squareFile(dir, 150);
  for (const char* engine : {"induction", "pdr"}) {
    INFO(engine);
    const Measured m = runMeasured(dir, "verify " + q(file) + " --rules row --engine " + engine +
                                            " --max-memory 460M --time-limit 50 --json");
    const auto doc = stoppedBy(m, "memory");
    CHECK(doc["limit_detail"]["option"] == "--max-memory");
    // Within 5 %, cairn and ABC (which gets half of what is left when it starts) alike.
    CHECK(m.peakKiB <= 460 * 1024 * 105 / 100);
  }
}

TEST_CASE("ABC runs under its share of the memory limit and ends at the deadline") {
  TempDir dir;
  const std::string file = test::sourcePath("shapes/paper/square-10.shape");
  const std::string limitFile = dir / "abc-limit", pidFile = dir / "abc-pid";
  {
    // An ABC that records its address-space limit and crashes as ABC does when an allocation
    // fails (SIGSEGV).
    const std::string path =
        fakeAbc(dir, "ulimit -v > " + q(limitFile) + "\nkill -SEGV $$\nsleep 5");
    const Measured m = runMeasured(
        dir,
        "verify " + q(file) + " --rules row --engine pdr --max-memory 1G --time-limit 50 --json",
        path);
    const auto doc = stoppedBy(m, "memory");
    CHECK(doc["engine"] == "pdr");
    CHECK(std::string(doc["reason"])
              .find("ABC's PDR ended (signal 11) within its share of the "
                    "memory limit") != std::string::npos);
    // Half of what cairn left of 1 GiB, in KiB.
    const std::string limit = test::slurp(limitFile);
    INFO("ulimit -v in ABC: " << limit);
    REQUIRE(limit.find_first_not_of("0123456789\n") == std::string::npos);
    const long kib = std::stol(limit);
    CHECK(kib > 256 * 1024);
    CHECK(kib <= 512 * 1024);
  }
  {
    // Without --max-memory, the default cap: still a limit.
    fs::remove(limitFile);
    const std::string path = fakeAbc(dir, "ulimit -v > " + q(limitFile) + "\nexit 0");
    const Measured m = runMeasured(
        dir, "verify " + q(file) + " --rules row --engine pdr --time-limit 50 --json", path);
    stoppedBy(m, "engine");
    CHECK(test::slurp(limitFile).find_first_not_of("0123456789\n") == std::string::npos);
  }
  {
    // An ABC that never answers is killed at the deadline.
    const std::string path = fakeAbc(dir, "echo $$ > " + q(pidFile) + "\nexec sleep 1000");
    const Measured m = runMeasured(
        dir, "verify " + q(file) + " --rules row --engine pdr --time-limit 1 --json", path);
    stoppedBy(m, "time");
    const std::string pid = test::slurp(pidFile);
    REQUIRE_FALSE(pid.empty());
    CHECK_FALSE(fs::exists("/proc/" + std::to_string(std::stol(pid))));
  }
}

TEST_CASE("the engines' library calls honour the memory limit, the deadline and an interruption") {
  const geometry::ShapeMap design = square(30);
  const Circuit circuit = buildCircuit(design, "row");
  {
    // A limit below what the process already holds stops each engine at its first poll.
    Deadline d(0, 1);
    const InductionResult r = proveByInduction(circuit, design, d);
    CHECK(r.status == InductionResult::Status::Limit);
    CHECK(r.limit == Limit::Memory);
    Deadline b(0, 1);
    const SymbolicOutcome o = bmc(circuit, design, b, 0, {});
    CHECK(o.verdict == Verdict::Incomplete);
    CHECK(o.limit == Limit::Memory);
  }
  {
    // A deadline already past stops the circuit's construction itself.
    Deadline d(1e-9);
    CHECK_THROWS_AS(buildCircuit(square(60), "row", &d), LimitReached);
    CHECK(d.limit() == Limit::Time);
  }
  {
    SymbolicOptions options;
    options.timeLimitSeconds = 0.5;
    for (const char* engine : {"induction", "symbolic"}) {
      const SymbolicOutcome o = verifySymbolically(square(120), "row", engine, options);
      CHECK(o.verdict == Verdict::Incomplete);
      CHECK(o.limit == Limit::Time);
    }
  }
  {
    // The interruption is process-wide: set for this block only.
    requestInterrupt();
    const SymbolicOutcome o = verifySymbolically(design, "row", "symbolic", {});
    Deadline d(0);
    const InductionResult r = proveByInduction(circuit, design, d);
    interruptFlag().store(false);
    CHECK(o.verdict == Verdict::Incomplete);
    CHECK(o.limit == Limit::Interrupted);
    CHECK(r.limit == Limit::Interrupted);
  }
}
