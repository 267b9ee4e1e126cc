// `cairn simulate FILE --algorithm 1A|1B|1C|2 [--robots N] [--runs R] [--seed S] [--json]
//  [--snapshots DIR] [--snapshot-every T] [--collisions share|wait] [--drop-on-robot]
//  [--ties lowest-id|first]
//  [--alg2-literal] [--miscount-rate p] [--drop-rate p] [--robot-loss N[@TICK]]
//  [--max-ticks T] [--travel-ticks T]`
//
// Runs the multi-robot simulator (planner/Simulator.h) R times, run r with seed S + r. Exit 0
// when every run ends with exactly the design, 1 when some run does not (the design fails
// validation for the algorithm, or a run is incomplete: each run says why) or a run without
// faults ends wrongly for no reason the semantics explain (an error naming the seed), 2 bad input.

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "geometry/InputError.h"
#include "geometry/Validation.h"
#include "planner/Simulator.h"
#include "reports/SimulateReport.h"
#include "reports/SwarmSvg.h"
#include "reports/ValidationReport.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "tools/Terminal.h"
#include "verifier/Interrupt.h"

namespace cairn::tools {
namespace {

struct SimulateCliOptions {
  std::string file;
  std::string algorithm;
  int robots = 10;
  int runs = 1;
  std::uint64_t seed = 1;
  bool json = false;
  std::string snapshots;
  std::uint64_t snapshotEvery = 0;
  std::string collisions;  // empty: the algorithm's default
  bool dropOnRobot = false;
  std::string ties;  // empty: lowest-id
  bool alg2Literal = false;
  double miscountRate = 0;
  double dropRate = 0;
  std::string robotLoss;
  std::uint64_t maxTicks = 0;
  int travelTicks = 1;
  bool force = false;
};

// "N" or "N@TICK".
void parseRobotLoss(const std::string& text, planner::FaultOptions& f) {
  if (text.empty()) return;
  const auto at = text.find('@');
  try {
    std::size_t used = 0;
    const std::string n = text.substr(0, at);
    f.robotLoss = std::stoi(n, &used);
    if (used != n.size() || f.robotLoss < 0) throw std::invalid_argument("n");
    if (at != std::string::npos) {
      const std::string t = text.substr(at + 1);
      f.robotLossTick = std::stoull(t, &used);
      if (used != t.size() || t.empty() || t[0] == '-') throw std::invalid_argument("t");
    }
  } catch (const std::logic_error&) {
    throw InputError("--robot-loss", 0, 0,
                     "expected N or N@TICK (non-negative integers), not '" + text + "'");
  }
}

// Snapshot files are named after the run's seed so that a run can be found again (`--seed S`);
// earlier snapshots in the folder, from any seed, are removed first so that a rerun never mixes
// two builds. Only files of this form are touched.
bool isSnapshotFile(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return p.extension() == ".svg" && name.find("-tick") != std::string::npos &&
         (name.rfind("seed", 0) == 0 || name.rfind("run", 0) == 0);
}

void clearSnapshots(const std::string& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_regular_file() && isSnapshotFile(entry.path()))
      std::filesystem::remove(entry.path(), ec);
}

int runSimulate(const SimulateCliOptions& o) {
  if (!o.snapshots.empty()) checkOutputDirectory(o.snapshots, "--snapshots");
  const geometry::ShapeMap design = loadShape(o.file);
  const planner::RobotAlgorithmInfo& algorithm = robotAlgorithmByName(o.algorithm);

  geometry::ValidationOptions vo;
  vo.algorithm = algorithm.markerRules;
  const geometry::ValidationReport validation = geometry::validate(design, vo);
  if (!validation.valid && !o.force) {
    emit({o.json, "", 0, false},
         [&] { return reports::validationJson(o.file, design, validation); },
         [&] { return reports::validationText(o.file, design, validation); });
    std::cerr << "cairn simulate: " << o.file << " is not a valid design for Alg " << o.algorithm
              << "; nothing simulated (--force simulates it anyway)\n";
    return kFails;
  }
  if (!validation.valid || !validation.warnings.empty())
    warnIfInvalid(o.file, design, "simulating", algorithm.markerRules);

  planner::SimulationOptions so;
  so.algorithm = algorithm.markerRules;
  so.algorithmInfo = &algorithm;
  so.robots = o.robots;
  so.collisions = collisionsFor(algorithm, o.collisions, o.dropOnRobot, o.ties);
  so.alg2Literal = o.alg2Literal;
  so.travelTicks = o.travelTicks;
  so.faults.miscountRate = o.miscountRate;
  so.faults.dropRate = o.dropRate;
  parseRobotLoss(o.robotLoss, so.faults);
  so.maxTicks = o.maxTicks;
  if (!o.snapshots.empty()) {
    makeOutputDirectory(o.snapshots);
    clearSnapshots(o.snapshots);
    so.snapshotEvery = o.snapshotEvery ? o.snapshotEvery : 10;
  }

  so.seed = o.seed;
  std::vector<planner::RunResult> results;
  const auto started = std::chrono::steady_clock::now();
  ProgressLine line("simulate");
  try {
    results = planner::simulateRuns(design, so, o.runs, [&](int i, planner::SimulationOptions& run) {
      if (!o.snapshots.empty())
        run.snapshot = [&o, seed = run.seed](const planner::SwarmView& v) {
          writeOutputFile(
              (std::filesystem::path(o.snapshots) /
               ("seed" + std::to_string(seed) + "-tick" + std::to_string(v.tick) + ".svg"))
                  .string(),
              reports::swarmSvg(v));
        };
      run.progress = [&, i](std::uint64_t tick, std::size_t blocks) {
        if (!line.due()) return;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        // Blocks go in at a roughly steady pace, so the runs' block counts give the estimate.
        const double done =
            (static_cast<double>(i) + static_cast<double>(blocks) / design.size()) / o.runs;
        line.show("run " + std::to_string(i + 1) + " of " + std::to_string(o.runs) + " " +
                  progressBar(done, 12) + " tick " + std::to_string(tick) + ", " +
                  std::to_string(blocks) + " of " + std::to_string(design.size()) + " blocks" +
                  (done > 0 ? ", ~" + roughDuration(seconds * (1 - done) / done) + " left" : ""));
      };
    });
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::logic_error& e) {
    line.done();
    std::cerr << "cairn simulate: error: " << e.what() << "\n";
    if (o.json) printJson({{"error", e.what()}});
    return kFails;
  }

  line.done();
  const bool interrupted = verifier::interruptRequested();
  if (interrupted)
    std::cerr << "cairn simulate: interrupted after " << results.size() << " of " << o.runs
              << " runs" << (results.empty() || !results.back().interrupted ? "" : " (the last one cut short)")
              << "\n";
  const reports::SimulationSummary summary =
      reports::summarizeRuns(o.file, o.algorithm, so, std::move(results), interrupted);
  emit({o.json, "", 0, false}, [&] { return reports::simulationJson(summary); },
       [&] { return reports::simulationText(summary); });
  const bool allComplete = reports::allComplete(summary);
  if (interrupted) return kLimit;
  return allComplete ? kHolds : kFails;
}

const CommandRegistration registration(35, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<SimulateCliOptions>();
  auto* sub = app.add_subcommand(
      "simulate",
      "Simulate N robots building the design with Alg " + planner::robotAlgorithmNames() +
          " (planner/README.md). Exit 0 every run complete, 1 some run incomplete or the design "
          "invalid (see --force), 2 input error, 3 interrupted.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--algorithm", o->algorithm, planner::robotAlgorithmNames())
      ->required()
      ->check(CLI::IsMember(planner::robotAlgorithmList()));
  sub->add_option("--robots", o->robots, "number of robots (default 10)")
      ->check(wholeNumber(1, 10000));
  sub->add_option("--runs", o->runs, "number of runs; run r uses seed S + r (default 1)")
      ->check(wholeNumber(1, 1000000));
  sub->add_option("--seed", o->seed, "seed of the first run (default 1)")
      ->check(wholeNumber(0, maxOf<std::uint64_t>()));
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4)");
  sub->add_option("--snapshots", o->snapshots,
                  "write SVG snapshots seed<S>-tick<T>.svg into this directory (created; "
                  "snapshots of earlier runs in it are removed first)");
  sub->add_flag("--force", o->force,
                "simulate a design that fails validation for the algorithm (with a warning)");
  sub->add_option("--snapshot-every", o->snapshotEvery, "ticks between snapshots (default 10)")
      ->check(wholeNumber(1, kMaxTicks));
  sub->add_option("--collisions", o->collisions,
                  "share: robots may share a site (default); wait: a robot waits while its next "
                  "site holds a robot")
      ->check(CLI::IsMember(kCollisionNames));
  sub->add_flag("--drop-on-robot", o->dropOnRobot,
                "a block may be attached on a site where another robot stands (it backs off)");
  sub->add_option("--ties", o->ties, kTiesHelp)->check(CLI::IsMember(kTieNames));
  sub->add_flag("--alg2-literal", o->alg2Literal,
                "Alg 2: the literal protocol (alg2) instead of alg2-fixed");
  sub->add_option("--miscount-rate", o->miscountRate,
                  "probability per move that a robot miscounts a block")
      ->check(probability());
  sub->add_option("--drop-rate", o->dropRate, "probability that an attachment fails")
      ->check(probability());
  sub->add_option("--robot-loss", o->robotLoss,
                  "N[@TICK]: remove N robots at TICK (default: when half the blocks are placed)");
  sub->add_option("--max-ticks", o->maxTicks, "tick limit (default derived from the design)")
      ->check(wholeNumber(0, kMaxTicks));
  sub->add_option("--travel-ticks", o->travelTicks,
                  "ticks from the structure to the cache and back (default 1)")
      ->check(wholeNumber(1, 60000));
  return [o] { return runSimulate(*o); };
});

}  // namespace
}  // namespace cairn::tools
