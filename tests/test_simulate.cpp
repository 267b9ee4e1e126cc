// `cairn simulate` as a user runs it: JSON fields (SPEC §4 plus extras), text output, snapshots,
// and the exit codes (0 every run complete, 1 some run incomplete or the design invalid, 2 bad
// input).

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/CliRunner.h"

using cairn::test::runCairn;
using cairn::test::sourcePath;
namespace fs = std::filesystem;

TEST_CASE("simulate --json: SPEC fields per run, extras and the summary", "[simulate]") {
  const auto r = runCairn("simulate '" + sourcePath("shapes/default.shape") +
                          "' --algorithm 2 --robots 3 --runs 3 --seed 5 --json");
  REQUIRE(r.exitCode == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["algorithm"] == "2");
  CHECK(doc["robots"] == 3);
  CHECK(doc["collisions"] == "share-sites, no-drop-on-robot");
  CHECK(doc["protocol"] == "alg2-fixed");
  REQUIRE(doc["runs"].size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& run = doc["runs"][i];
    CHECK(run["seed"] == 5 + i);
    CHECK(run["complete"] == true);
    CHECK(run["blocks"] == 15);
    CHECK(run["missing"] == 0);
    CHECK(run["end_reason"] == "complete");
    CHECK(run["steps"].get<int>() > 0);
    CHECK(run["ticks"].get<int>() > 0);
    CHECK(run["max_sites"].get<int>() >= 1);
    CHECK(run["messages"].get<int>() > 0);
    for (const char* key : {"lost_robots", "misplaced", "failed_attachments", "corrections",
                            "removed_robots", "lock_conflicts", "displaced_robots"})
      CHECK(run.contains(key));
  }
  CHECK(doc["summary"]["runs"] == 3);
  CHECK(doc["summary"]["complete"] == true);
  const double meanSteps =
      (doc["runs"][0]["steps"].get<double>() + doc["runs"][1]["steps"].get<double>() +
       doc["runs"][2]["steps"].get<double>()) /
      3;
  CHECK(doc["summary"]["steps"].get<double>() == Approx(meanSteps));

  // The same seeds give the same document; no protocol field for Alg 1.
  const auto again = runCairn("simulate '" + sourcePath("shapes/default.shape") +
                              "' --algorithm 2 --robots 3 --runs 3 --seed 5 --json");
  CHECK(again.out == r.out);
  const auto alg1 = runCairn("simulate '" + sourcePath("shapes/default.shape") +
                             "' --algorithm 1A --robots 2 --json --collisions wait");
  REQUIRE(alg1.exitCode == 0);
  const auto d1 = nlohmann::json::parse(alg1.out);
  CHECK(!d1.contains("protocol"));
  CHECK(d1["collisions"] == "wait, no-drop-on-robot");
  CHECK(d1["runs"][0]["messages"] == 0);
  const auto first = runCairn("simulate '" + sourcePath("shapes/default.shape") +
                              "' --algorithm 1B --robots 4 --runs 2 --ties first --json");
  REQUIRE(first.exitCode == 0);
  const auto d2 = nlohmann::json::parse(first.out);
  CHECK(d2["collisions"] == "share-sites, no-drop-on-robot, first-wins");
  for (const auto& run : d2["runs"]) CHECK(run["complete"] == true);
}

TEST_CASE("simulate: text table and means", "[simulate]") {
  const auto r = runCairn("simulate '" + sourcePath("shapes/paper/square-04.shape") +
                          "' --algorithm 1C --robots 3 --runs 2");
  REQUIRE(r.exitCode == 0);
  CHECK(r.out.find("Alg 1C, 3 robots, share-sites, no-drop-on-robot") != std::string::npos);
  CHECK(r.out.find("means over 2 runs: steps ") != std::string::npos);
  CHECK(r.out.find("every run built the design") != std::string::npos);
}

TEST_CASE("simulate: an incomplete run exits 1 and says why", "[simulate]") {
  // The literal Alg 2 protocol dead-ends on the demo T (docs/rules-alg1-alg2.md).
  const auto r = runCairn("simulate '" + sourcePath("shapes/default.shape") +
                          "' --algorithm 2 --alg2-literal --robots 3 --json");
  CHECK(r.exitCode == 1);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["protocol"] == "alg2");
  CHECK(doc["runs"][0]["complete"] == false);
  CHECK(doc["runs"][0]["end_reason"] == "dead end: no site is attachable (alg2)");
  // A tick limit the user chose is an incomplete run, not an error.
  const auto limited = runCairn("simulate '" + sourcePath("shapes/default.shape") +
                                "' --algorithm 1A --max-ticks 3");
  CHECK(limited.exitCode == 1);
  CHECK(limited.out.find("tick limit (3)") != std::string::npos);
}

TEST_CASE("simulate: faults are reported per run", "[simulate]") {
  const auto r = runCairn("simulate '" + sourcePath("shapes/paper/square-07.shape") +
                          "' --algorithm 1C --robots 10 --drop-rate 0.2 --robot-loss 5@20 "
                          "--miscount-rate 0.05 --json");
  REQUIRE(r.exitCode == 0);
  const auto run = nlohmann::json::parse(r.out)["runs"][0];
  CHECK(run["complete"] == true);
  CHECK(run["removed_robots"] == 5);
  CHECK(run["failed_attachments"].get<int>() > 0);
  CHECK(run["corrections"].get<int>() > 0);
}

TEST_CASE("simulate: an invalid design is reported as validate does, exit 1", "[simulate]") {
  const auto r = runCairn("simulate '" + sourcePath("shapes/adversarial/hole-one-cell.shape") +
                          "' --algorithm 1B");
  CHECK(r.exitCode == 1);
  CHECK(r.out.find("INVALID") != std::string::npos);
  CHECK(r.out.find("a) hole: a hole of 1 cell") != std::string::npos);
  CHECK(r.err.find("is not a valid design for Alg 1B; nothing simulated") != std::string::npos);
  // 1A needs the marker's distinct edge: a square with the marker in the centre has none.
  const auto a = runCairn("simulate '" + sourcePath("shapes/squares-centre/square-04.shape") +
                          "' --algorithm 1A --json");
  CHECK(a.exitCode == 1);
  const auto doc = nlohmann::json::parse(a.out);
  CHECK(doc["valid"] == false);
  CHECK(doc["problems"][0]["kind"] == "marker-edge");
}

TEST_CASE("simulate: bad input exits 2 with a message", "[simulate]") {
  const std::string file = "'" + sourcePath("shapes/default.shape") + "'";
  auto r = runCairn("simulate " + file + " --algorithm 3");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--algorithm") != std::string::npos);
  r = runCairn("simulate " + file + " --algorithm 1A --robot-loss 2@x");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--robot-loss: expected N or N@TICK (non-negative integers), not '2@x'") !=
        std::string::npos);
  r = runCairn("simulate " + file + " --algorithm 1A --drop-rate 1.5");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("--drop-rate: expected a number in [0, 1], not 1.5") != std::string::npos);
  r = runCairn("simulate /nonexistent.shape --algorithm 1A");
  CHECK(r.exitCode == 2);
  r = runCairn("simulate " + file + " --algorithm 1A --collisions maybe");
  CHECK(r.exitCode == 2);
}

TEST_CASE("simulate --snapshots writes one SVG per snapshot", "[simulate]") {
  const fs::path dir = fs::temp_directory_path() / ("cairn_snaps_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto r = runCairn("simulate '" + sourcePath("shapes/default.shape") +
                          "' --algorithm 2 --robots 3 --runs 2 --json --snapshots '" +
                          (dir / "sub").string() + "' --snapshot-every 10");
  REQUIRE(r.exitCode == 0);
  const auto doc = nlohmann::json::parse(r.out);
  for (int run = 0; run < 2; ++run) {
    const int ticks = doc["runs"][run]["ticks"];
    // Named by the run's seed (1 and 2 here), so that `--seed S` finds the run again.
    const std::string prefix = "seed" + std::to_string(run + 1) + "-tick";
    for (int t = 0; t < ticks; t += 10)
      CHECK(fs::exists(dir / "sub" / (prefix + std::to_string(t) + ".svg")));
    CHECK(fs::exists(dir / "sub" / (prefix + std::to_string(ticks) + ".svg")));
    const std::string svg =
        cairn::test::slurp((dir / "sub" / (prefix + std::to_string(ticks) + ".svg")).string());
    CHECK(svg.find("<svg") != std::string::npos);
  }
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "sub")) files += e.is_regular_file();
  const int t0 = doc["runs"][0]["ticks"], t1 = doc["runs"][1]["ticks"];
  const auto count = [](int ticks) { return ticks / 10 + 1 + (ticks % 10 ? 1 : 0); };
  CHECK(files == static_cast<std::size_t>(count(t0) + count(t1)));
  fs::remove_all(dir);
}
