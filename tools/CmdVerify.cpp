// `cairn verify FILE --rules NAME [--variant 1A|1B|1C] [--all-markers | --marker X,Y] [--json]
//  [--explore-all] [--max-states N] [--max-memory BYTES] [--time-limit SECONDS] [--threads N]
//  [--engine explicit|induction|pdr|auto] [--certificate FILE] [--symmetry]`
// `cairn verify FILE --robots K --algorithm 1A|1B|1C|2 [--collisions share|wait]
//  [--drop-on-robot] [--alg2-literal] [--marker X,Y] [--json] [--max-states N]
//  [--max-memory BYTES] [--time-limit SECONDS]`
//
// Exhaustive verification of a rule set on a design (SPEC §3), or with --robots of the robot step
// machines (SPEC §5, planner/RobotVerifier.h: every interleaving of K robots' single steps): exit
// 0 correct, 1 counterexample, 2 input or usage error, 3 a limit was reached first. A design that
// fails validation is verified anyway, with a warning on stderr. A progress line goes to stderr
// at most twice a second once a run has taken a second.

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "geometry/InputError.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "reports/GridText.h"
#include "reports/JsonCells.h"
#include "reports/VerifyReport.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/CmdVerifySymbolic.h"
#include "tools/OptionChecks.h"
#include "verifier/BlockPool.h"
#include "verifier/DesignMasks.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/Explorer.h"
#include "verifier/MemoryBudget.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

namespace cairn::tools {
namespace {

struct VerifyOptions {
  std::string file;
  std::string rules;
  std::string variant;
  std::string marker;
  std::string maxMemory;
  bool allMarkers = false;
  bool json = false;
  bool exploreAll = false;
  bool resources = false;
  std::uint64_t maxStates = 0;
  double timeLimit = 0;
  unsigned threads = 0;
  // Robot level (--robots K > 0).
  int robots = 0;
  std::string algorithm;
  std::string collisions;
  bool dropOnRobot = false;
  bool alg2Literal = false;
  std::string engine = "auto";
  std::string certificate;
  bool symmetry = false;
};

// --max-memory, or by default a share of what the machine (or its cgroup, or ulimit) allows, so
// that a search ends with an answer instead of the OOM killer.
std::uint64_t memoryLimit(const std::string& option) {
  if (!option.empty()) return parseByteSize("--max-memory", option);
  return verifier::defaultMemoryLimit();
}

std::function<void(const verifier::SearchProgress&)> progressPrinter(std::string prefix) {
  return [prefix = std::move(prefix)](const verifier::SearchProgress& p) {
    std::fprintf(stderr, "cairn verify: %slayer %zu, %.2f M states, %.2f M states/s, %.0f MB\n",
                 prefix.c_str(), p.layer, p.states / 1e6,
                 p.seconds > 0 ? p.states / p.seconds / 1e6 : 0.0, p.memoryBytes / 1048576.0);
  };
}

// With `symmetry`, the reduced search (verifier/DesignSymmetry.h); a note on stderr when the
// design has no symmetry the rule set respects, so that the run is in fact unreduced.
verifier::Verification exploreOrThrow(const geometry::ShapeMap& design,
                                      const verifier::RuleSet& rules,
                                      const verifier::RuleSetInfo& info, const std::string& variant,
                                      const verifier::SearchOptions& options,
                                      const std::string& file, bool symmetry,
                                      const std::string& where = {}) {
  try {
    if (symmetry) {
      verifier::DesignSymmetry group;
      try {
        group = verifier::symmetryFor(design, info, variant, rules);
      } catch (const std::invalid_argument& e) {
        throw InputError("--symmetry", 0, 0, e.what());
      }
      if (group.order() == 1)
        std::fprintf(stderr,
                     "cairn verify: %s%s: the design has no symmetry about the marker that %s is "
                     "invariant under; --symmetry explores every state\n",
                     file.c_str(), where.c_str(), info.name.c_str());
      return verifier::exploreSymmetric(design, rules, info.name, options, group);
    }
    return verifier::explore(design, rules, info.name, options);
  } catch (const std::length_error& e) {
    throw InputError(file, 0, 0, e.what());
  }
}

std::uint64_t peakRssBytes() {
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024;
}

int exitCodeFor(verifier::Verdict v) {
  switch (v) {
    case verifier::Verdict::Correct:
      return kHolds;
    case verifier::Verdict::Counterexample:
      return kFails;
    case verifier::Verdict::Incomplete:
      return kLimit;
  }
  return kUsage;
}


// ---- robot level (--robots) ------------------------------------------------------------------

using reports::cellJson;
using reports::cellsJson;

std::string plural(std::uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

nlohmann::json robotVerificationJson(const planner::RobotVerification& v,
                                     const planner::Swarm& swarm) {
  nlohmann::json violations;
  for (std::size_t p = 0; p < planner::kRobotProperties; ++p)
    violations[std::string(toString(static_cast<planner::RobotProperty>(p)))] = v.violations[p];
  nlohmann::json cx = nullptr, steps = nullptr;
  if (v.counterexample) {
    const auto& c = *v.counterexample;
    nlohmann::json robots = nlohmann::json::array();
    for (std::size_t r = 0; r < c.state.robots.size(); ++r) {
      const planner::RobotState& o = c.state.robots[r];
      nlohmann::json robot = {{"robot", r}, {"phase", std::string(planner::toString(o.phase))}};
      if (o.atStructure() || o.phase == planner::RobotPhase::Lost) {
        robot["site"] = cellJson({o.x, o.y});
        robot["heading"] = std::string(geometry::toString(o.heading));
      }
      robots.push_back(robot);
    }
    cx = {{"kind", std::string(toString(c.kind))},
          {"trace", cellsJson(c.trace)},
          {"cells", cellsJson(c.cells)},
          {"structure", cellsJson(swarm.structure(c.state))},
          {"deadlock", c.deadlock},
          {"stuck", c.stuck},
          {"no_return_step",
           c.noReturnStep ? nlohmann::json(*c.noReturnStep) : nlohmann::json(nullptr)},
          {"step_count", c.steps.size()},
          {"robots", robots}};
    steps = c.steps;
  }
  nlohmann::json limit = nullptr, limitDetail = nullptr;
  if (v.limit != verifier::Limit::None) {
    limit = std::string(limitName(v.limit));
    limitDetail = {{"depth", v.depth}, {"states", v.states}};
    if (v.limit != verifier::Limit::Interrupted)
      limitDetail["option"] = "--" + std::string(toString(v.limit));
  }
  return {{"rules", v.rules},
          {"states", v.states},
          {"transitions", v.transitions},
          {"verdict", std::string(toString(v.verdict))},
          {"violations", violations},
          {"counterexample", cx},
          {"steps", steps},
          {"robots", v.robots},
          {"algorithm", v.algorithm},
          {"collisions", v.collisions},
          {"protocol", v.protocol.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.protocol)},
          {"reduced", v.reduced},
          {"complete_states", v.completeStates},
          {"deadlocks", v.deadlocks},
          {"stuck", v.stuck},
          {"liveness_checked", v.livenessChecked},
          {"depth", v.depth},
          {"elapsed_seconds", v.seconds},
          {"limit", limit},
          {"limit_detail", limitDetail}};
}

// The state drawn: M marker, # block, X misplaced block, + empty design site, . outside; robots
// at the structure as their id (0-9, then a-z; * for several robots on one site), lower case x
// for the cells the violation names that are not blocks or robots.
std::string drawRobotState(const geometry::ShapeMap& design, const planner::SwarmView& view,
                           const std::vector<geometry::Cell>& marked) {
  std::map<geometry::Cell, char> glyphs;
  geometry::Box box = design.bounds();
  for (geometry::Cell c : marked) glyphs[c] = 'x';
  for (geometry::Cell c : view.blocks) {
    glyphs[c] = design.contains(c) ? '#' : 'X';
    box.include(c);
  }
  for (const planner::RobotMark& m : view.robots) {
    const char id = m.id < 10 ? static_cast<char>('0' + m.id)
                    : m.id < 36 ? static_cast<char>('a' + m.id - 10)
                                : '?';
    auto it = glyphs.find(m.site);
    const bool robotThere = it != glyphs.end() && it->second != 'x' && it->second != '#' &&
                            it->second != 'X';
    glyphs[m.site] = robotThere ? '*' : id;
    box.include(m.site);
  }
  return reports::drawGrid(box, [&](geometry::Cell c) {
    if (c == geometry::Cell{0, 0}) return 'M';
    if (auto it = glyphs.find(c); it != glyphs.end()) return it->second;
    return design.contains(c) ? '+' : '.';
  });
}

std::string robotVerificationText(const std::string& file, const geometry::ShapeMap& design,
                                  const planner::RobotVerification& v) {
  std::ostringstream out;
  out << v.rules << ", " << plural(v.robots, "robot", "robots") << " (" << v.collisions;
  if (!v.protocol.empty()) out << ", protocol " << v.protocol;
  out << ") on " << file << " (" << plural(design.size(), "cell", "cells") << "): ";
  switch (v.verdict) {
    case verifier::Verdict::Correct:
      out << "correct: every interleaving can still finish the design from every reachable "
             "state, and no state has a misplaced block, a blocked site or a trapped site\n";
      break;
    case verifier::Verdict::Incomplete:
      out << "incomplete\n";
      break;
    case verifier::Verdict::Counterexample: {
      const auto& c = *v.counterexample;
      out << "counterexample, "
          << (c.kind != planner::RobotProperty::DeadEnd
                  ? "a " + std::string(toString(c.kind)) + " state"
                  : c.deadlock ? std::string("a deadlock")
                  : c.stuck    ? std::string("a dead end where no block is attached any more")
                               : std::string("a dead end"))
          << " after " << plural(c.steps.size(), "step", "steps") << " ("
          << plural(c.trace.size(), "attachment", "attachments") << ")\n";
      break;
    }
  }
  out << "  " << plural(v.states, "state", "states") << ", "
      << plural(v.transitions, "transition", "transitions") << ", depth " << v.depth << ", "
      << plural(v.completeStates, "complete state", "complete states") << ", ";
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.2f s", v.seconds);
  out << secs << "\n";
  if (v.violations[0] + v.violations[1] + v.violations[2] + v.violations[3] != 0)
    out << "  violating states: dead end " << v.violations[0] << " (deadlocks " << v.deadlocks
        << ", stuck " << v.stuck << "), blocked " << v.violations[1] << ", trapped " << v.violations[2] << ", misplaced "
        << v.violations[3] << "\n";
  if (v.limit != verifier::Limit::None)
    out << "  stopped by " << limitPhrase(v.limit) << " at depth " << v.depth << " after "
        << plural(v.states, "state", "states")
        << (v.livenessChecked ? "" : "; liveness (dead ends other than deadlocks) not checked")
        << "\n";
  if (!v.counterexample) return out.str();
  const auto& c = *v.counterexample;
  out << "shortest interleaving:\n";
  if (c.steps.empty()) out << "  (none: the initial state)\n";
  for (std::size_t i = 0; i < c.steps.size(); ++i) out << "  " << (i + 1) << ". " << c.steps[i] << "\n";
  out << "attachments in order:";
  for (geometry::Cell a : c.trace) out << " " << geometry::toString(a);
  out << (c.trace.empty() ? " none\n" : "\n");
  out << "state after the interleaving:\n"
      << drawRobotState(design, c.view, c.cells)
      << "  M marker  # block  X misplaced block  + empty design site  . outside the design\n"
         "  0-9 robot at the structure (* several)  x the cells the violation names\n";
  for (const planner::RobotMark& m : c.view.robots)
    out << "  robot " << m.id << " at " << geometry::toString(m.site) << " facing "
        << geometry::toString(m.heading) << (m.lost ? " (lost)" : "") << "\n";
  switch (c.kind) {
    case planner::RobotProperty::Misplaced:
      out << "a block lies outside the design:";
      break;
    case planner::RobotProperty::Blocked:
      out << "blocked site: the first cell has blocks on the two opposite sides that follow, so "
             "it can never be filled:";
      break;
    case planner::RobotProperty::Trapped:
      out << "trapped: no robot can reach these empty design sites from outside:";
      break;
    case planner::RobotProperty::DeadEnd:
      out << (c.deadlock ? "deadlock: no robot can act, and these design sites are still empty:"
              : c.stuck  ? "dead end: robots can still act, but none will ever attach another "
                           "block; still empty:"
                         : "dead end: robots can still act, but no interleaving from here "
                           "finishes the design; still empty:");
      break;
  }
  for (geometry::Cell a : c.cells) out << " " << geometry::toString(a);
  out << "\n";
  if (c.noReturnStep)
    out << (*c.noReturnStep == 0
                ? std::string("no interleaving finishes the design, even from the start")
                : "the design could still be finished before step " +
                      std::to_string(*c.noReturnStep) + ", not after it")
        << "\n";
  return out.str();
}

int runRobotVerify(const VerifyOptions& o) {
  if (!o.rules.empty() || !o.variant.empty())
    throw InputError("--robots", 0, 0,
                     "robot-level verification takes --algorithm, not --rules or --variant");
  if (o.allMarkers) throw InputError("--robots", 0, 0, "cannot be combined with --all-markers");
  if (o.algorithm.empty())
    throw InputError("--robots", 0, 0, "needs --algorithm " + planner::robotAlgorithmNames());
  const planner::RobotAlgorithmInfo& algorithm = robotAlgorithmByName(o.algorithm);
  if (o.alg2Literal && !algorithm.hasLiteralProtocol())
    throw InputError("--alg2-literal", 0, 0, "applies to --algorithm 2 only");
  planner::SwarmOptions swarmOptions;
  swarmOptions.collisions = collisionsFor(algorithm, o.collisions, o.dropOnRobot);
  swarmOptions.alg2Literal = o.alg2Literal;

  geometry::ShapeMap design = loadShape(o.file);
  checkCellLimit(o.file, design, verifier::kMaxVerifierCells, "robot-level verification");
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  warnIfInvalid(o.file, design, "verifying", algorithm.markerRules);
  std::optional<planner::Swarm> swarm;
  try {
    swarm.emplace(design, algorithm, o.robots, swarmOptions);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.file, 0, 0, std::string("algorithm ") + o.algorithm + ": " + e.what());
  }
  planner::InterleavingOptions search;
  search.maxStates = o.maxStates;
  search.maxMemoryBytes = memoryLimit(o.maxMemory);
  search.timeLimitSeconds = o.timeLimit;
  search.progress = [](const verifier::SearchProgress& p) {
    std::fprintf(stderr, "cairn verify: depth %zu, %.2f M states, %.2f M states/s, %.0f MB\n",
                 p.layer, p.states / 1e6, p.seconds > 0 ? p.states / p.seconds / 1e6 : 0.0,
                 p.memoryBytes / 1048576.0);
  };
  planner::RobotVerification v;
  try {
    v = planner::verifyRobots(*swarm, search);
  } catch (const std::length_error& e) {
    throw InputError(o.file, 0, 0, e.what());
  } catch (const std::bad_alloc&) {
    // The system refused memory before the limit was reached: still an answer.
    v = planner::RobotVerification{};
    v.rules = "robots";
    v.robots = o.robots;
    v.algorithm = o.algorithm;
    v.verdict = verifier::Verdict::Incomplete;
    v.limit = verifier::Limit::Memory;
  }
  if (o.json) {
    nlohmann::json doc = robotVerificationJson(v, *swarm);
    doc["file"] = o.file;
    doc["cells"] = design.size();
    if (o.resources)
      doc["resources"] = {{"engine_peak_bytes", v.peakMemoryBytes}, {"peak_rss_bytes", peakRssBytes()}};
    printJson(doc);
  } else {
    std::cout << robotVerificationText(o.file, design, v) << std::flush;
  }
  return exitCodeFor(v.verdict);
}

int runVerify(const VerifyOptions& o) {
  const bool robotOptions = !o.algorithm.empty() || !o.collisions.empty() || o.dropOnRobot ||
                            o.alg2Literal;
  if (o.robots > 0) {
    if (o.symmetry)
      throw InputError("--symmetry", 0, 0, "applies to rule sets (--rules), not to --robots");
    return runRobotVerify(o);
  }
  if (robotOptions)
    throw InputError("--robots", 0, 0,
                     "--algorithm, --collisions, --drop-on-robot and --alg2-literal need --robots "
                     "K (robot-level verification)");
  if (o.rules.empty())
    throw InputError("--rules", 0, 0,
                     "is required (or --robots K --algorithm A for robot-level verification)");
  if (o.symmetry && (o.engine == "induction" || o.engine == "pdr" || !o.certificate.empty()))
    throw InputError("--symmetry", 0, 0,
                     "reduces the explicit search; it cannot be combined with --engine induction "
                     "or pdr, nor with --certificate");
  geometry::ShapeMap design = loadShape(o.file);
  // The symbolic engines have no cell limit; the explicit one is checked before any work.
  const bool symbolic =
      wantsSymbolic(o.engine, o.certificate, design, o.rules, o.allMarkers,
                    o.maxStates != 0 || !o.maxMemory.empty() || o.exploreAll || o.symmetry);
  if (!symbolic) checkCellLimit(o.file, design, verifier::kMaxVerifierCells, "the explicit verifier");
  if (o.allMarkers && !o.marker.empty())
    throw InputError("--marker", 0, 0, "cannot be combined with --all-markers");
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  const verifier::RuleSetInfo& info = ruleSetByName(o.rules, o.variant);
  verifier::SearchOptions search;
  search.exploreAll = o.exploreAll;
  search.maxStates = o.maxStates;
  search.maxMemoryBytes = memoryLimit(o.maxMemory);
  search.timeLimitSeconds = o.timeLimit;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  search.threads = o.threads != 0 ? o.threads : std::min(2u, cores);
  warnIfInvalid(o.file, design, "verifying");
  if (symbolic)
    return exitCodeFor(runSymbolicVerify(
        {o.file, &design, &info, o.variant, o.engine, o.certificate, o.timeLimit, o.json}));

  if (!o.allMarkers) {
    search.progress = progressPrinter("");
    const auto rules = makeRuleSet(info, design, o.file, o.variant);
    const verifier::Verification v =
        exploreOrThrow(design, *rules, info, o.variant, search, o.file, o.symmetry);
    if (o.json) {
      nlohmann::json doc = reports::verificationJson(v, o.exploreAll);
      doc["engine"] = "explicit";
      doc["file"] = o.file;
      doc["cells"] = design.size();
      if (o.resources) {
        doc["resources"] = reports::resourcesJson(v);
        doc["resources"]["peak_rss_bytes"] = peakRssBytes();
      }
      printJson(doc);
    } else {
      std::cout << reports::verificationText(o.file, design, v, o.exploreAll) << std::flush;
    }
    return exitCodeFor(v.verdict);
  }

  // Every design cell as the marker, sharing one memory pool so that pages touched by one run
  // are reused by the next.
  verifier::BlockPool pool;
  search.pool = &pool;
  const auto start = std::chrono::steady_clock::now();
  std::vector<reports::MarkerRun> runs;
  for (const geometry::Cell m : design.cells()) {
    reports::MarkerRun run{m, design.withMarkerAt(m), std::nullopt, {}};
    std::unique_ptr<verifier::RuleSet> rules;
    try {
      rules = info.make(run.design, o.variant);
    } catch (const std::invalid_argument& e) {
      run.skipped = e.what();
      runs.push_back(std::move(run));
      continue;
    }
    verifier::SearchOptions each = search;
    if (o.timeLimit > 0) {
      const double used =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      each.timeLimitSeconds = std::max(o.timeLimit - used, 1e-9);
    }
    each.progress = progressPrinter("marker " + geometry::toString(m) + ": ");
    run.result = exploreOrThrow(run.design, *rules, info, o.variant, each, o.file, o.symmetry,
                                " (marker " + geometry::toString(m) + ")");
    runs.push_back(std::move(run));
  }
  if (o.json) {
    nlohmann::json doc = reports::allMarkersJson(info.name, runs, o.exploreAll);
    doc["file"] = o.file;
    doc["cells"] = design.size();
    if (o.resources) doc["resources"] = {{"peak_rss_bytes", peakRssBytes()}};
    printJson(doc);
  } else {
    std::cout << reports::allMarkersText(o.file, info.name, runs, o.exploreAll) << std::flush;
  }
  return exitCodeFor(reports::combinedVerdict(runs));
}

const CommandRegistration registration(20, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<VerifyOptions>();
  auto* sub = app.add_subcommand(
      "verify",
      "Explore every order of attachment under a rule set and prove that no reachable partial "
      "structure has a dead end, a blocked site or a trapped site, or print the shortest "
      "counterexample (SPEC §3). Exit 0 correct, 1 counterexample, 2 input error, 3 limit "
      "reached.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--rules", o->rules,
                  "rule set (see `cairn rules`); required unless --robots is given");
  sub->add_option("--variant", o->variant, "Alg 1 variant for --rules alg1: 1A, 1B (default), 1C");
  sub->add_flag("--all-markers", o->allMarkers,
                "verify with every design cell as the marker and report which fail");
  sub->add_option("--marker", o->marker,
                  "use the design cell X,Y (in the file's marker frame) as the marker");
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4)");
  sub->add_flag("--resources", o->resources,
                "with --json: add the memory used (peak RSS, the engine's own peak), which varies "
                "from run to run and with --threads; without it the document is deterministic");
  sub->add_flag("--explore-all", o->exploreAll,
                "do not stop at the first violating layer: expand every reachable state, so that "
                "states, transitions and violations are totals");
  sub->add_option("--max-states", o->maxStates,
                  "stop (incomplete, exit 3) before checking more than N states");
  sub->add_option("--max-memory", o->maxMemory,
                  "stop (incomplete, exit 3) before the process uses more than BYTES of memory "
                  "(suffixes K, M, G, T: powers of 1024; default 80% of the memory available: "
                  "physical memory, or a cgroup or ulimit bound when lower)");
  sub->add_option("--time-limit", o->timeLimit,
                  "stop (incomplete, exit 3) after SECONDS (over all markers with --all-markers)")
      ->check(seconds());
  sub->add_option("--threads", o->threads,
                  "search threads (default: 2, or fewer cores; the robot-level search uses one)")
      ->check(CLI::Range(0u, kMaxThreads));
  sub->add_option("--engine", o->engine,
                  "explicit (exhaustive search), induction (template invariants, Houdini, "
                  "CaDiCaL), pdr (ABC's PDR with BMC), or auto (the default: explicit up to 40 "
                  "cells or with --max-states/--max-memory/--explore-all, else induction then "
                  "pdr)");
  sub->add_option("--certificate", o->certificate,
                  "with an induction proof, write the invariant to this file (check it with "
                  "`cairn check-certificate`)");
  sub->add_flag("--symmetry", o->symmetry,
                "explore one partial structure per orbit under the symmetries of the square that "
                "map the design onto itself about the marker and that the rule set respects: the "
                "same verdict and counts; the JSON's `symmetry` holds the group and the states "
                "explored (--max-states counts those); not for alg1 1A");
  sub->add_option("--robots", o->robots,
                  "robot-level verification: every interleaving of K robots' single steps "
                  "(planner/RobotVerifier.h) instead of a rule set")
      ->check(CLI::Range(1, 64));
  sub->add_option("--algorithm", o->algorithm, "with --robots: " + planner::robotAlgorithmNames());
  sub->add_option("--collisions", o->collisions,
                  "with --robots: share (robots may stand on one site; the default) or wait (a "
                  "robot waits behind another)");
  sub->add_flag("--drop-on-robot", o->dropOnRobot,
                "with --robots: a block may be dropped on a site another robot stands on");
  sub->add_flag("--alg2-literal", o->alg2Literal,
                "with --robots --algorithm 2: the literal Alg 2 protocol (alg2), not alg2-fixed");
  return [o] { return runVerify(*o); };
});

}  // namespace
}  // namespace cairn::tools
