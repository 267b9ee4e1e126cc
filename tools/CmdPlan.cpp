// `cairn plan FILE [--rules NAME] [--variant V] [--robots K] [--robot FILE] [--marker X,Y]
//  [--seed S] [--json] [--svg OUT] [--order-dot F] [--order-svg F] [--max-states N]
//  [--order-max-states N] [--max-memory BYTES] [--threads N] [--drop-time-budget SECONDS]`
//
// A build plan: the schedule of rounds for K robots under a rule set, and for every
// attachment a gripper drop planned with OMPL against the blocks of earlier rounds plus the other
// sites of its round (planner/BuildPlan.h). Exit 0 when the order is complete and every drop
// succeeds, 1 when the plan is shown impossible (planner::PlanOutcome::Failed), 2 for input
// errors, 3 when no plan was found within the budgets but none was shown impossible, or when the
// partial order asked for (--order-dot / --order-svg) hit its state cap and the plan itself
// holds. Files are written atomically, and only once everything was computed.
//
// --max-memory and --threads are verify's (the same defaults, service/ExplicitVerify.h): they
// bound and run the two layered searches, the exact schedule search (which stops at the limit
// with the greedy schedule kept and the note saying so) and the partial order (which is then
// incomplete); neither changes what either finds.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "geometry/InputError.h"
#include "planner/BuildPlan.h"
#include "planner/PartialOrder.h"
#include "planner/RobotModel.h"
#include "reports/PlanReport.h"
#include "service/ExplicitVerify.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "tools/SearchProgressLine.h"
#include "tools/Terminal.h"
#include "verifier/DesignMasks.h"
#include "verifier/Interrupt.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

namespace cairn::tools {
namespace {

struct PlanOptions {
  std::string file;
  std::string rules = "row";
  std::string variant;
  std::string robotFile;
  std::string marker;
  std::string svg;
  std::string orderDot;
  std::string orderSvg;
  std::string maxMemory;
  unsigned robots = 1;
  unsigned threads = 0;
  unsigned seed = 1;
  bool json = false;
  std::uint64_t maxStates = 2000000;
  std::uint64_t orderMaxStates = 2000000;
  double dropTimeBudget = 1.0;
};

int runPlan(const PlanOptions& o) {
  for (const auto& [path, option] : {std::pair{o.svg, "--svg"}, {o.orderDot, "--order-dot"},
                                      {o.orderSvg, "--order-svg"}})
    if (!path.empty()) checkOutputPath(path, option);
  geometry::ShapeMap design = loadShape(o.file);
  checkCellLimit(o.file, design, verifier::kMaxVerifierCells, "plan");
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  const planner::RobotModel robot = robotModel(o.robotFile);
  const verifier::RuleSetInfo& info = ruleSetByName(o.rules, o.variant);
  const auto rules = makeRuleSet(info, design, o.file, o.variant);
  // Checked with this robot's width, not the file's: a concavity the robot cannot pass makes
  // drops fail one by one further down, which is harder to read than this one warning.
  warnIfInvalid(o.file, design, "planning", std::nullopt, planner::passageWidth(robot));

  const std::uint64_t maxMemoryBytes = service::memoryLimit(o.maxMemory);
  const unsigned threads = service::searchThreads(o.threads);
  auto progress = std::make_shared<ProgressLine>("plan");
  planner::BuildPlanOptions options;
  options.schedule.robots = o.robots;
  options.schedule.maxStates = o.maxStates;
  options.schedule.maxMemoryBytes = maxMemoryBytes;
  options.schedule.threads = threads;
  options.schedule.progressInterval = 1;
  options.schedule.progress = [progress](const verifier::SearchProgress& p) {
    if (progress->due())
      progress->show("exact schedule search, round " + std::to_string(p.layer + 1) + ", " +
                     roughCount(static_cast<double>(p.states)) + " states, " +
                     roughDuration(p.seconds));
  };
  options.schedule.stageProgress = [progress](std::string_view stage, std::uint64_t done,
                                              std::uint64_t total) {
    if (progress->due())
      progress->show(std::string(stage) + " " + std::to_string(done) + " of " +
                     std::to_string(total));
  };
  options.drops.seed = o.seed;
  options.drops.timeBudgetSeconds = o.dropTimeBudget;
  options.drops.progress = [progress](std::size_t done, std::size_t total) {
    if (progress->due())
      progress->show("planning drops " +
                     progressBar(static_cast<double>(done) / std::max<std::size_t>(total, 1), 12) +
                     " " + std::to_string(done) + " of " + std::to_string(total));
  };
  planner::BuildPlan plan;
  std::optional<planner::PartialOrder> order;
  try {
    plan = planner::planBuild(design, *rules, info.name, robot, options);
    if (!o.orderDot.empty() || !o.orderSvg.empty()) {
      planner::PartialOrderOptions po;
      po.maxStates = o.orderMaxStates;
      po.maxMemoryBytes = maxMemoryBytes;
      po.threads = threads;
      po.progress = [progress](const verifier::SearchProgress& p) {
        if (progress->due())
          progress->show("partial order, layer " + std::to_string(p.layer) + ", " +
                         roughCount(static_cast<double>(p.states)) + " states");
      };
      order = planner::computePartialOrder(design, *rules, po);
    }
  } catch (const std::length_error& e) {
    throw InputError(o.file, 0, 0, e.what());
  }

  if (verifier::interruptRequested()) {
    // A cut plan would read as failed drops or a worse schedule: say how far it got instead,
    // and write no file.
    std::cerr << "cairn plan: interrupted after " << plan.drops.size() << " of "
              << design.size() - 1 << " drops; no plan written\n";
    if (o.json) printJson(reports::interruptedPlanJson(o.file, info.name, plan.drops.size()));
    return kLimit;
  }
  // Everything is computed: now the files, then stdout.
  if (!o.svg.empty()) writeOutputFile(o.svg, reports::planSvg(design, plan));
  const std::string title = o.file + " under " + info.name;
  if (order && !o.orderDot.empty())
    writeOutputFile(o.orderDot, reports::partialOrderDot(*order, title));
  if (order && !o.orderSvg.empty())
    writeOutputFile(o.orderSvg, reports::partialOrderSvg(*order, title));

  emit({o.json, o.file, design.size(), false},
       [&] { return reports::planJson(plan, order ? &*order : nullptr); },
       [&] {
         return reports::planText(o.file, design, plan, order ? &*order : nullptr,
                                  {o.marker, variantInForce(info, o.variant)});
       });
  if (plan.outcome() == planner::PlanOutcome::Failed) return kFails;
  if (plan.outcome() == planner::PlanOutcome::OutOfBudget) return kLimit;
  if (order && !order->complete) return kLimit;
  return kHolds;
}

const CommandRegistration registration(30, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<PlanOptions>();
  auto* sub = app.add_subcommand(
      "plan",
      "Schedule the construction in rounds for K robots under a rule set (every order within a "
      "round allowed; fewest rounds, exactly up to 40 cells) and plan every gripper drop with "
      "OMPL. Exit 0 ok, 1 shown impossible (no complete order exists, or a drop can never be "
      "made), 2 input error, 3 incomplete: no plan found within --max-states, --max-memory or "
      "--drop-time-budget but none shown impossible, or the partial order hit its state cap.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--rules", o->rules, "rule set (see `cairn rules`; default row)");
  sub->add_option("--variant", o->variant, "Alg 1 variant for --rules alg1: 1A, 1B, 1C");
  sub->add_option("--robots", o->robots, "robots K: at most K sites per round (default 1)")
      ->check(wholeNumber(1, kMaxPlanRobots));
  sub->add_option("--robot", o->robotFile,
                  "robot model JSON, or `default`: the paper's ER1 (the default)");
  sub->add_option("--marker", o->marker,
                  "use the design cell X,Y (in the file's marker frame) as the marker");
  sub->add_option("--seed", o->seed, "seed of the drop planner (default 1)")
      ->check(wholeNumber(0, maxOf<unsigned>()));
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4)");
  sub->add_option("--svg", o->svg, "write an SVG of the schedule and the drop paths");
  sub->add_option("--order-dot", o->orderDot,
                  "write the partial order (transitive reduction) as Graphviz DOT");
  sub->add_option("--order-svg", o->orderSvg, "write the partial order as an SVG drawing");
  sub->add_option("--max-states", o->maxStates,
                  "states the exact schedule search may generate before falling back to greedy "
                  "(default 2000000; 0: no limit)")
      ->check(wholeNumber(0, maxOf<std::uint64_t>()));
  sub->add_option("--order-max-states", o->orderMaxStates,
                  "states the partial order may enumerate before it is incomplete (default "
                  "2000000; 0: no limit)")
      ->check(wholeNumber(0, maxOf<std::uint64_t>()));
  sub->add_option("--max-memory", o->maxMemory,
                  "stop the exact schedule search (the greedy schedule kept) and the partial "
                  "order (incomplete) before the process uses more than BYTES of memory "
                  "(suffixes K, M, G, T: powers of 1024; default 80% of the memory available: "
                  "physical memory, or a cgroup or ulimit bound when lower)");
  sub->add_option("--threads", o->threads, "search threads (default: 2, or fewer cores)")
      ->check(wholeNumber(0, kMaxThreads));
  sub->add_option("--drop-time-budget", o->dropTimeBudget,
                  "seconds each drop may take before it fails as no-approach (default 1)")
      ->check(finiteNumber(0, 3600, true));
  return [o] { return runPlan(*o); };
});

}  // namespace
}  // namespace cairn::tools
