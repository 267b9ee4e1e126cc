// `--engine auto` as a portfolio (verifier/symbolic/Portfolio.h): explicit search beside the
// symbolic engines, the first definite answer wins, the other side is stopped (its thread joined,
// ABC killed), and every limit still ends the run with exit 3 and the limit that ended it.
//
// No test asserts how long a run took; the designs are chosen so that one side answers in about
// a second and the other would take ten times as long (BMC unrolling ten frames of 254 cells;
// explicit search enumerating the 20 × 20 square), and each check is on which side answered,
// which the slower side could only change by being faster.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "geometry/ShapeParser.h"
#include "tests/CliDocument.h"
#include "tests/CliRunner.h"
#include "tests/TempDir.h"
#include "verifier/Interrupt.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Portfolio.h"

using namespace cairn;
using namespace cairn::verifier;
using namespace cairn::verifier::symbolic;
using cairn::test::q;
namespace fs = std::filesystem;

namespace {

// The 16 × 16 square with two one-cell holes touching at a corner, (7, 8) and (8, 7) from its
// south-west corner, marker at (7, 7) between them: under `row` a site beside the holes is
// trapped after ten attachments, which explicit search finds in its first ten layers and BMC only
// after unrolling ten frames of the 254-cell circuit.
std::string twoHoleSquare() {
  std::string text = "name = square-16-two-holes-at-a-corner\n";
  for (int y = 15; y >= 0; --y) {
    for (int x = 0; x < 16; ++x)
      text += (x == 7 && y == 7) ? 'M' : ((x == 7 && y == 8) || (x == 8 && y == 7)) ? '.' : '#';
    text += '\n';
  }
  return text;
}

// The side × side square, marker in its north-west corner.
std::string squareText(int side) {
  std::string text;
  for (int y = 0; y < side; ++y) {
    std::string row(static_cast<std::size_t>(side), '#');
    if (y == 0) row[0] = 'M';
    text += row + "\n";
  }
  return text;
}

// Threads of this process, from /proc/self/status.
int threadCount() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  return -1;
}

struct Run {
  int exitCode = -1;
  std::string out, err;
};

// `script` run by sh, its stdout and stderr captured.
Run shell(const std::string& script) {
  static int n = 0;
  const test::TempDir dir("cairn_portfolio_run");
  const std::string out = dir / ("run" + std::to_string(n) + ".out"),
                    err = dir / ("run" + std::to_string(n) + ".err");
  ++n;
  const std::string command = "exec >" + q(out) + " 2>" + q(err) + " </dev/null; " + script;
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::slurp(out), test::slurp(err)};
}

// `cairn ARGS` under `timeout 60` (exit 124 or 137, which no check accepts, when it does not end).
Run runCli(const std::string& args, const std::string& env = "") {
  return shell((env.empty() ? "exec " : "exec env " + env + " ") + "timeout -k 5 60 " +
               q(CAIRN_BINARY) + " " + args);
}

nlohmann::json parsed(const Run& r) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE_NOTHROW(nlohmann::json::parse(r.out));
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST_CASE(
    "auto answers with explicit search's counterexample where explicit search finds it first") {
  test::TempDir dir("cairn_portfolio");
  const std::string file = dir.write("two-holes.shape", twoHoleSquare());
  const Run viaExplicit = runCli("verify " + q(file) + " --rules row --engine explicit --json");
  const Run viaAuto = runCli("verify " + q(file) + " --rules row --json --max-memory 2G");
  REQUIRE(viaExplicit.exitCode == 1);
  REQUIRE(viaAuto.exitCode == 1);
  const auto e = parsed(viaExplicit), a = parsed(viaAuto);
  // Explicit search's answer, with its counts: the same document as --engine explicit gives.
  CHECK(a["engine"] == "explicit");
  CHECK(a["verdict"] == "counterexample");
  CHECK(a["counterexample"] == e["counterexample"]);
  CHECK(a["counterexample"]["kind"] == "trapped");
  CHECK(a["states"] == e["states"]);
  CHECK(a["transitions"] == e["transitions"]);
  CHECK(a["layer_states"] == e["layer_states"]);
  CHECK(a["limit"].is_null());
  // Said on stderr: who ran, who answered, who was stopped.
  CHECK_THAT(viaAuto.err, Catch::Contains("auto: explicit search (1 thread"));
  CHECK_THAT(viaAuto.err, Catch::Contains("and induction, then pdr/bmc, in parallel"));
  CHECK_THAT(viaAuto.err, Catch::Contains("auto: explicit search answered first: counterexample "
                                          "(trapped, " +
                                          std::to_string(e["counterexample"]["trace"].size()) +
                                          " steps) after " + e["states"].dump() + " states"));
  // Within its head start explicit search answers alone; after it, the symbolic side is stopped.
  const bool alone = viaAuto.err.find("auto: the symbolic side did not start") != std::string::npos;
  const bool stopped = viaAuto.err.find("auto: stopped ") != std::string::npos;
  CHECK(alone != stopped);
  // The counterexample replays under the rule set.
  std::string trace;
  for (const auto& c : a["counterexample"]["trace"])
    trace += (trace.empty() ? "" : " ") + c[0].dump() + "," + c[1].dump();
  const Run replayed =
      runCli("replay " + q(file) + " --rules row --trace \"" + trace + "\" --json");
  CHECK(replayed.exitCode == 1);
}

TEST_CASE("a counterexample explicit search finds within its head start never starts the symbolic side") {
  // Four attachments on an 8 × 8 square: explicit search answers in milliseconds. The head start
  // is made long here, so that a loaded machine (start-up, other processes) cannot let it run out
  // before explicit search answers; the wording on the command line is checked after.
  const std::string file = test::sourcePath("shapes/paper/square-08.shape");
  const geometry::ShapeMap square = geometry::readShapeFile(file);
  const auto rules = ruleSetNamed("adjacent").make(square, "");
  std::string said;
  PortfolioOptions options;
  options.symbolic.timeLimitSeconds = 600;
  options.symbolic.progress = [&](const std::string& line) { said += line + "\n"; };
  options.explicitHeadStartSeconds = 300;
  const int threadsBefore = threadCount();
  const PortfolioOutcome o = verifyPortfolio(square, *rules, "adjacent", options);
  REQUIRE(o.explicitAnswered);
  REQUIRE(o.explicitSearch);
  CHECK(o.engine() == "explicit");
  CHECK(o.explicitSearch->counterexample->kind == Property::Blocked);
  CHECK(o.symbolic.limit == Limit::Interrupted);
  CHECK_THAT(said, Catch::Contains("auto: explicit search answered first"));
  CHECK_THAT(said, Catch::Contains("auto: the symbolic side did not start"));
  CHECK(said.find("stopping the symbolic engines") == std::string::npos);
  // "induction" only in the line that says what runs: no progress line of a symbolic engine.
  std::size_t mentions = 0;
  for (auto at = said.find("induction"); at != std::string::npos;
       at = said.find("induction", at + 1))
    ++mentions;
  CHECK(mentions == 1);
  CHECK(threadCount() == threadsBefore);

  // The command line with its default head start: the same answer, and stderr says what ran.
  // Whether the symbolic side started depends on how fast this machine is now, so either line
  // may follow, but exactly one of them.
  const Run viaAuto = runCli("verify " + q(file) + " --rules adjacent --json --max-memory 2G");
  REQUIRE(viaAuto.exitCode == 1);
  const auto a = parsed(viaAuto);
  CHECK(a["engine"] == "explicit");
  CHECK(a["counterexample"]["kind"] == "blocked");
  CHECK_THAT(viaAuto.err, Catch::Contains("head start; the first answer wins"));
  CHECK_THAT(viaAuto.err, Catch::Contains("auto: explicit search answered first"));
  const bool alone = viaAuto.err.find("auto: the symbolic side did not start") != std::string::npos;
  const bool stopped = viaAuto.err.find("auto: stopped ") != std::string::npos;
  CHECK(alone != stopped);
}

TEST_CASE("auto answers with induction's proof where induction finds it first") {
  const std::string file = test::sourcePath("shapes/squares-centre/square-20.shape");
  const Run r = runCli("verify " + q(file) + " --rules row --json --max-memory 2G");
  REQUIRE(r.exitCode == 0);
  const auto doc = parsed(r);
  CHECK(doc["engine"] == "induction");
  CHECK(doc["verdict"] == "correct");
  CHECK(doc["states"].is_null());
  CHECK_THAT(r.err, Catch::Contains("auto: induction answered first: correct"));
  CHECK_THAT(r.err, Catch::Contains("auto: stopped explicit search after "));
  // --engine explicit|induction|pdr stay what they were: one engine each.
  const Run induction = runCli("verify " + q(file) + " --rules row --engine induction --json");
  CHECK(induction.exitCode == 0);
  CHECK(induction.err.find("auto:") == std::string::npos);
  // A certificate needs induction: no explicit side then.
  test::TempDir dir("cairn_portfolio");
  const Run certified =
      runCli("verify " + q(file) + " --rules row --json --certificate " + q(dir / "c.cert"));
  CHECK(certified.exitCode == 0);
  CHECK(certified.err.find("auto: explicit search") == std::string::npos);
  CHECK(fs::exists(dir / "c.cert"));
}

TEST_CASE("limits end the portfolio with exit 3 and the limit that ended it") {
  test::TempDir dir("cairn_portfolio");
  // alg2-fixed on the 20 × 20 square: explicit search meets billions of states, induction and
  // PDR take minutes; neither side answers within these limits.
  const std::string file = dir.write("square-20.shape", squareText(20));
  const auto stopped = [](const Run& r, const std::string& limit) {
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.exitCode == 3);
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc["verdict"] == "incomplete");
    CHECK(doc["limit"] == limit);
    CHECK(doc["counterexample"].is_null());
    return doc;
  };
  {
    const Run r = runCli("verify " + q(file) + " --rules alg2-fixed --time-limit 1 --json");
    const auto doc = stopped(r, "time");
    CHECK(doc["limit_detail"]["option"] == "--time-limit");
    // The reason says where explicit search stopped too.
    CHECK_THAT(std::string(doc["reason"]),
               Catch::Contains("explicit search stopped by --time-limit after"));
  }
  {
    // Too little memory for the circuit's frame: the symbolic side is refused, and explicit
    // search stops at its half of the limit; neither is an answer.
    const Run r = runCli("verify " + q(file) +
                         " --rules alg2-fixed --max-memory 30M --time-limit 50 "
                         "--json");
    const auto doc = stopped(r, "memory");
    CHECK(doc["limit_detail"]["option"] == "--max-memory");
    CHECK_THAT(std::string(doc["reason"]),
               Catch::Contains("explicit search stopped by its share of the memory limit (15 "
                               "MiB)"));
    CHECK_THAT(r.err, Catch::Contains("auto: explicit search stopped at its share of the memory "
                                      "limit (15 MiB)"));
  }
  {
    // An ABC that gives no answer ends the symbolic side (limit engine) at half the time, when
    // induction has had its half; explicit search goes on, and the time limit ends the run.
    const fs::path bin = dir.path / "bin";
    fs::create_directories(bin);
    std::ofstream(bin / "berkeley-abc") << "#!/bin/sh\nexit 0\n";
    fs::permissions(bin / "berkeley-abc", fs::perms::owner_all);
    const Run r = runCli("verify " + q(file) + " --rules alg2-fixed --time-limit 4 --json",
                         "PATH=" + bin.string() + ":" + std::getenv("PATH"));
    const auto doc = stopped(r, "time");
    CHECK(doc["engine"] == "pdr");
    CHECK_THAT(std::string(doc["reason"]), Catch::Contains("ABC's PDR gave no answer"));
    CHECK_THAT(r.err, Catch::Contains("auto: pdr stopped without an answer (engine); explicit "
                                      "search goes on"));
  }
  for (const char* signal : {"INT", "TERM"}) {
    INFO("SIG" << signal);
    // The signal goes to cairn itself; the paths hold no quotes or spaces.
    const Run r = shell("exec timeout -k 5 60 sh -c " +
                        q(std::string(CAIRN_BINARY) + " verify " + file +
                          " --rules alg2-fixed --time-limit 50 --json & p=$!; sleep 1; kill -" +
                          signal + " $p; wait $p"));
    const auto doc = stopped(r, "interrupted");
    CHECK_FALSE(doc["limit_detail"].contains("option"));
  }
}

TEST_CASE("the side that loses is stopped: its threads joined, ABC killed") {
  test::TempDir dir("cairn_portfolio");
  const geometry::ShapeMap twoHoles = geometry::parseShape(twoHoleSquare(), "two-holes");
  const auto rules = ruleSetNamed("row").make(twoHoles, "");
  // An ABC that records its pid and never answers: PDR runs from the start beside BMC, and
  // explicit search answers long before BMC reaches ten frames.
  const fs::path abc = dir.path / "never-answering-abc";
  const std::string pidFile = dir / "abc-pid";
  std::ofstream(abc) << "#!/bin/sh\necho $$ > " << q(pidFile) << "\nexec sleep 1000\n";
  fs::permissions(abc, fs::perms::owner_all);
  const int threadsBefore = threadCount();
  PortfolioOptions options;
  options.engine = "pdr";
  options.symbolic.abc = abc.string();
  options.symbolic.timeLimitSeconds = 50;
  options.explicitHeadStartSeconds = 0;  // ABC must have started before explicit search answers
  const PortfolioOutcome o = verifyPortfolio(twoHoles, *rules, "row", options);
  REQUIRE(o.explicitAnswered);
  REQUIRE(o.explicitSearch);
  CHECK(o.engine() == "explicit");
  CHECK(o.explicitSearch->verdict == Verdict::Counterexample);
  CHECK(o.explicitSearch->counterexample->kind == Property::Trapped);
  // The symbolic side was stopped by the portfolio, not by a limit of its own.
  CHECK(o.symbolic.verdict == Verdict::Incomplete);
  CHECK(o.symbolic.limit == Limit::Interrupted);
  CHECK_FALSE(interruptRequested());
  const std::string pid = test::slurp(pidFile);
  REQUIRE_FALSE(pid.empty());
  CHECK_FALSE(fs::exists("/proc/" + std::to_string(std::stol(pid))));
  CHECK(threadCount() == threadsBefore);

  // And the other way: induction proves the 20 × 20 square under row, explicit search is
  // stopped where it got to.
  const geometry::ShapeMap square =
      geometry::readShapeFile(test::sourcePath("shapes/squares-centre/square-20.shape"));
  const auto rowRules = ruleSetNamed("row").make(square, "");
  PortfolioOptions proof;
  proof.symbolic.timeLimitSeconds = 50;
  const PortfolioOutcome p = verifyPortfolio(square, *rowRules, "row", proof);
  CHECK_FALSE(p.explicitAnswered);
  CHECK(p.engine() == "induction");
  CHECK(p.symbolic.verdict == Verdict::Correct);
  REQUIRE(p.explicitSearch);
  CHECK(p.explicitSearch->verdict == Verdict::Incomplete);
  CHECK(p.explicitSearch->stats.limit == Limit::Interrupted);
  CHECK(threadCount() == threadsBefore);
}
