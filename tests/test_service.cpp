// The service layer (service/) as both front ends use it: the engine choice, and the answers of
// `verify` and `check-certificate` that it and reports/ assemble.

#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "reports/RobotVerifyReport.h"
#include "reports/SwarmSvg.h"
#include "service/RobotVerify.h"
#include "service/SymbolicVerify.h"
#include "tests/CliRunner.h"
#include "tests/TempDir.h"
#include "verifier/symbolic/Circuit.h"

using namespace cairn;

namespace {

std::string q(const std::string& s) { return "'" + s + "'"; }

// 119 cells (more than --engine auto's 40 for explicit search) with marker-edge west, and the
// cell west of the marker, where Alg 1A's robot starts, empty and enclosed: a hole. Explicit
// search finds a blocked site; the alg1 circuit refuses 1A on it.
const std::string kHoleAtStart = [] {
  std::string text = "; expect: counterexample for alg1 1A (blocked)\nmarker-edge = west\n";
  for (int y = 0; y < 10; ++y) text += y == 4 ? "#.M#########\n" : "############\n";
  return text;
}();

}  // namespace

TEST_CASE("the auto engine searches explicitly where the circuit of the variant refuses the design") {
  const geometry::ShapeMap design = geometry::parseShape(kHoleAtStart, "hole-at-start");
  REQUIRE(design.size() == 119);
  // The refusal is known without building the circuit, and is the one buildCircuit throws.
  const std::string why = verifier::symbolic::circuitObstacle(design, "alg1:1A");
  CHECK(why.find("lies in a hole of the design") != std::string::npos);
  CHECK_THROWS_WITH(verifier::symbolic::buildCircuit(design, "alg1:1A"), why);
  CHECK(verifier::symbolic::circuitObstacle(design, "alg1:1B").empty());
  CHECK(verifier::symbolic::circuitObstacle(design, "row").empty());
  // auto: explicit for 1A, symbolic for 1B (whose circuit takes the design) and row.
  CHECK_FALSE(service::wantsSymbolic("auto", "", design, "alg1", "1A", false, false));
  CHECK(service::wantsSymbolic("auto", "", design, "alg1", "1B", false, false));
  CHECK(service::wantsSymbolic("auto", "", design, "alg1", "", false, false));
  CHECK(service::wantsSymbolic("auto", "", design, "row", "", false, false));
  // An engine asked for by name is not second-guessed: the run reports the refusal (exit 2).
  CHECK(service::wantsSymbolic("induction", "", design, "alg1", "1A", false, false));

  test::TempDir dir;
  const std::string file = dir.write("hole-at-start.shape", kHoleAtStart);
  const auto r = test::runCairn("verify " + q(file) + " --rules alg1 --variant 1A --json");
  INFO(r.err);
  REQUIRE(r.exitCode == 1);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["engine"] == "explicit");
  CHECK(doc["verdict"] == "counterexample");
  CHECK(doc["counterexample"]["kind"] == "blocked");
  const auto named = test::runCairn("verify " + q(file) +
                                    " --rules alg1 --variant 1A "
                                    "--engine induction --json");
  CHECK(named.exitCode == 2);
  CHECK(named.err.find("lies in a hole of the design") != std::string::npos);
}

TEST_CASE("the auto engine decides on the design about the marker that --marker chose") {
  // The same design with its marker one cell east in the file: --marker -1,0 moves it onto the
  // cell whose west neighbour is the hole, so only the relocated design is refused by the circuit.
  std::string shifted = "marker-edge = west\n";
  for (int y = 0; y < 10; ++y) shifted += y == 4 ? "#.#M########\n" : "############\n";
  test::TempDir dir;
  const std::string file = dir.write("shifted.shape", shifted);
  const auto r =
      test::runCairn("verify " + q(file) + " --rules alg1 --variant 1A --marker -1,0 --json");
  INFO(r.err);
  REQUIRE(r.exitCode == 1);
  CHECK(nlohmann::json::parse(r.out)["engine"] == "explicit");
}

TEST_CASE("check-certificate takes the variant from the certificate and refuses a contradiction") {
  test::TempDir dir;
  const std::string shape = dir.write(
      "r15.shape", "; expect: correct for alg1 1A\nmarker-edge = west\n#####\n#####\nM####\n");
  const std::string cert = dir / "c.cert";
  const auto v = test::runCairn("verify " + q(shape) +
                                " --rules alg1 --variant 1A --engine induction --certificate " +
                                q(cert) + " --json");
  INFO(v.err);
  REQUIRE(v.exitCode == 0);
  // Without --variant: the certificate's own (alg1:1A), not alg1's default 1B.
  const auto plain =
      test::runCairn("check-certificate " + q(shape) + " --rules alg1 " + q(cert) + " --json");
  INFO(plain.err);
  CHECK(plain.exitCode == 0);
  const auto doc = nlohmann::json::parse(plain.out);
  CHECK(doc["holds"] == true);
  CHECK(doc["rules"] == "alg1:1A");
  // The variant it names: the same.
  CHECK(test::runCairn("check-certificate " + q(shape) + " --rules alg1 --variant 1A " + q(cert))
            .exitCode == 0);
  // Another variant contradicts it: an input error of --variant naming both.
  const auto other = test::runCairn("check-certificate " + q(shape) +
                                    " --rules alg1 --variant 1C " + q(cert) + " --json");
  CHECK(other.exitCode == 2);
  const auto error = nlohmann::json::parse(other.out)["error"];
  CHECK(error["file"] == "--variant");
  CHECK(error["message"].get<std::string>().find("1C contradicts the certificate") !=
        std::string::npos);
  CHECK(error["message"].get<std::string>().find("which is for alg1:1A") != std::string::npos);
  // Another rule set is still refused as before, naming the certificate's line.
  const auto row = test::runCairn("check-certificate " + q(shape) + " --rules row " + q(cert));
  CHECK(row.exitCode == 2);
  CHECK(row.err.find("the certificate is for the rule set 'alg1:1A', not 'row'") !=
        std::string::npos);
}

TEST_CASE("verify --robots: a run the system refuses memory describes itself as any other run") {
  const std::string shape = q(test::sourcePath("shapes/paper/square-10.shape"));
  // The same run under a state limit (a normal early stop) and with an address-space limit far
  // below --max-memory, so that an allocation fails before the search's own memory check.
  const auto normal =
      test::runCairn("verify " + shape + " --robots 2 --algorithm 1C --max-states 1000 --json");
  REQUIRE(normal.exitCode == 3);
  const auto refused =
      test::runCairn("--version >/dev/null; ulimit -v 300000; exec '" + std::string(CAIRN_BINARY) +
                     "' verify " + shape + " --robots 2 --algorithm 1C --max-memory 4G --json");
  INFO(refused.err);
  REQUIRE(refused.exitCode == 3);
  const auto a = nlohmann::json::parse(normal.out), b = nlohmann::json::parse(refused.out);
  CHECK(b["limit"] == "memory");
  CHECK(b["verdict"] == "incomplete");
  for (const char* field :
       {"rules", "robots", "algorithm", "collisions", "protocol", "reduced", "robot_symmetry"}) {
    INFO(field);
    CHECK(a[field] == b[field]);
  }
  CHECK(b["rules"] == "robots:1C");
}

TEST_CASE("robot-level verify as a service: the command's document, and a result that may move") {
  // The literal Alg 2 dead-ends on the L-tromino (a counterexample whose last state is drawn).
  const geometry::ShapeMap tromino = geometry::parseShape("##\nM.\n", "tromino.shape");
  service::RobotVerifyRequest request;
  request.file = "tromino.shape";
  request.algorithm = "2";
  request.alg2Literal = true;
  request.robots = 2;
  // Kept as the Python module keeps it, moved out of the call and again when the vector grows:
  // the swarm's protocol must still refer to a live swarm (the last state is drawn through it).
  std::vector<service::RobotVerifyRun> kept;
  for (int i = 0; i < 4; ++i) kept.push_back(service::robotVerify(request, tromino));
  std::vector<std::string> filler(64, std::string(256, 'x'));  // reuses what was freed
  const service::RobotVerifyRun& run = kept.front();
  REQUIRE(run.verification.verdict == verifier::Verdict::Counterexample);
  const auto untimed = [](nlohmann::json d) {
    d.erase("elapsed_seconds");
    return d;
  };
  const nlohmann::json doc =
      untimed(reports::robotVerificationJson(run.verification, *run.swarm, run.instead));
  const std::string last =
      reports::swarmSvg(run.swarm->view(run.verification.counterexample->state));
  for (const service::RobotVerifyRun& other : kept) {
    CHECK(untimed(reports::robotVerificationJson(other.verification, *other.swarm,
                                                 other.instead)) == doc);
    CHECK(reports::swarmSvg(other.swarm->view(other.verification.counterexample->state)) == last);
  }
  CHECK(reports::robotVerificationText("tromino.shape", tromino, run.verification, run.instead)
            .find("counterexample") != std::string::npos);

  // The command on the same design and options prints the same document.
  test::TempDir dir;
  const std::string path = dir.write("tromino.shape", "##\nM.\n");
  const auto cli =
      test::runCairn("verify " + q(path) + " --robots 2 --algorithm 2 --alg2-literal --json");
  REQUIRE(cli.exitCode == 1);
  nlohmann::json expected = untimed(nlohmann::json::parse(cli.out));
  expected.erase("file");
  expected.erase("cells");
  CHECK(doc == expected);

  // Combinations no search honours are refused before the design is used, naming the option.
  request.algorithm = "1B";
  CHECK_THROWS_WITH(service::checkRobotRequest(request), Catch::Contains("--algorithm 2 only"));
  request.alg2Literal = false;
  request.anyRobots = true;
  request.symmetry = true;
  CHECK_THROWS_WITH(service::robotVerify(request, tromino), Catch::Contains("--symmetry"));
}
