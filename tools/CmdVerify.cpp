// `cairn verify FILE --rules NAME [--variant 1A|1B|1C] [--all-markers | --marker X,Y] [--json]
//  [--explore-all] [--max-states N] [--max-memory BYTES] [--time-limit SECONDS] [--threads N]
//  [--engine explicit|induction|pdr|auto] [--certificate FILE] [--symmetry]
//  [--mpi] [--checkpoint FILE [--checkpoint-every SECONDS]] [--resume FILE]`
// `cairn verify FILE --robots K --algorithm 1A|1B|1C|2 [--collisions share|wait]
//  [--drop-on-robot] [--ties lowest-id|first] [--alg2-literal] [--marker X,Y] [--json] [--max-states N]
//  [--max-memory BYTES] [--time-limit SECONDS] [--threads N] [--symmetry]
//  [--abstract-memory | --mpi]`
//
// Exhaustive verification of a rule set on a design (SPEC §3), or with --robots of the robot step
// machines (SPEC §5, planner/RobotVerifier.h: every interleaving of K robots' single steps): exit
// 0 correct, 1 counterexample, 2 input or usage error, 3 a limit was reached first. A design that
// fails validation is verified anyway, with a warning on stderr. A progress line goes to stderr
// at most twice a second once a run has taken a second.

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "geometry/InputError.h"
#include "planner/RobotVerifier.h"
#include "reports/RobotVerifyReport.h"
#include "reports/SymbolicReport.h"
#include "reports/VerifyReport.h"
#include "service/CheckpointFingerprint.h"
#include "service/RobotVerify.h"
#include "service/SymbolicVerify.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/Mpi.h"
#include "tools/OptionChecks.h"
#include "tools/ResumeFile.h"
#include "tools/SearchProgressLine.h"
#include "tools/Terminal.h"
#include "verifier/BlockPool.h"
#include "verifier/DesignMasks.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/DistributedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/MemoryBudget.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Disposal.h"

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
  // Robot level (--robots K > 0, or --robots any: robots 1 and anyRobots).
  int robots = 0;
  std::string robotsText;  // as given: K or "any"
  bool anyRobots = false;  // planner/AnyRobotsSearch.h
  std::string algorithm;
  std::string collisions;
  bool dropOnRobot = false;
  std::string ties;
  bool alg2Literal = false;
  std::string engine = "auto";
  std::string certificate;
  bool symmetry = false;
  bool abstractMemory = false;  // --robots: planner/MemoryAbstraction.h
  // The distributed driver (verifier/DistributedSearch.h): under mpirun, or for checkpoints.
  bool mpi = false;
  std::string checkpoint;
  double checkpointEvery = 60;
  bool checkpointEveryGiven = false;
  std::string resume;
  bool resumeGiven = false;  // even as an empty name, which is refused rather than ignored
  bool distributed() const { return mpi || !checkpoint.empty() || resumeGiven; }
};

// Whether --symmetry would shrink this search: the rule set admits a reduction and the design
// has a symmetry about its marker that the rule set respects.
bool symmetryWouldReduce(const geometry::ShapeMap& design, const verifier::RuleSetInfo& info,
                         const std::string& variant, const verifier::RuleSet& rules) {
  try {
    return verifier::symmetryFor(design, info, variant, rules).order() > 1;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

// The progress line and early warning of one explicit search; `prefix` names the marker under
// --all-markers. `symmetryHelps`: whether --symmetry would reduce the search (unknown: the
// warning says "where the design is symmetric").
std::function<void(const verifier::SearchProgress&)> progressLine(
    const VerifyOptions& o, const verifier::SearchOptions& s, std::size_t cells,
    std::string prefix, std::optional<bool> symmetryHelps = std::nullopt) {
  SearchProgressSetup setup;
  setup.prefix = std::move(prefix);
  setup.lastLayer = cells - 1;
  setup.maxStates = s.maxStates;
  setup.maxMemoryBytes = s.maxMemoryBytes;
  setup.defaultMemoryLimit = o.maxMemory.empty();
  setup.timeLimitSeconds = s.timeLimitSeconds;
  if (verifier::symbolic::circuitSupports(o.rules) && !o.allMarkers)
    setup.instead = "the symbolic engines have no state limit: try --engine induction or "
                    "--engine pdr";
  if (!o.symmetry && symmetryHelps.value_or(true)) {
    setup.instead += setup.instead.empty() ? "try " : ", or ";
    setup.instead += symmetryHelps ? "--symmetry" : "--symmetry where the design is symmetric";
  }
  return searchProgressLine(std::move(setup));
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

// Prints the report of a symbolic run; returns the verdict (the exit code follows from it). The
// command ends after it: the engines' circuit and solvers are left to the exit, not freed
// (verifier/symbolic/Disposal.h).
verifier::Verdict runSymbolicVerify(const SymbolicRequest& r) {
  verifier::symbolic::keepUntilExit();
  const SymbolicRun run = symbolicVerify(r);
  if (run.explicitAnswered) {
    const std::string variant = variantInForce(*r.info, r.variant);
    emit(
        {r.json, r.file, r.design->size(), false},
        [&] {
          return reports::portfolioSearchJson(run.verification, variant,
                                              run.directed ? &*run.directed : nullptr);
        },
        [&] {
          return reports::verificationText(r.file, *r.design, run.verification, false,
                                           {r.marker, variant});
        });
    return run.verification.verdict;
  }
  emit(
      {r.json, r.file, r.design->size(), false},
      [&] {
        return reports::symbolicVerificationJson(run.verification, run.outcome, run.certificate);
      },
      [&] {
        return reports::symbolicVerificationText(r.file, *r.design, run.verification, run.outcome,
                                                 run.certificate,
                                                 {r.marker, variantInForce(*r.info, r.variant)});
      });
  return run.verification.verdict;
}

// ---- the distributed driver (--mpi, --checkpoint, --resume) -----------------------------------

// The options the distributed driver cannot honour, refused before any work.
void checkDistributedOptions(const VerifyOptions& o) {
  if (o.checkpointEveryGiven && o.checkpoint.empty())
    throw InputError("--checkpoint-every", 0, 0, "needs --checkpoint FILE");
  if (!o.distributed()) return;
  const std::string what = o.mpi ? "--mpi" : !o.checkpoint.empty() ? "--checkpoint" : "--resume";
  if (o.mpi && !mpi::available())
    throw InputError("--mpi", 0, 0,
                     "this cairn was built without MPI (configure with -DCAIRN_MPI=ON, Debian "
                     "packages openmpi-bin and libopenmpi-dev)");
  if (o.mpi) mpi::requireStarted();
  if (o.robots > 0) {
    // The robot-level search spreads over ranks but keeps no checkpoints.
    if (!o.checkpoint.empty() || o.resumeGiven)
      throw InputError(!o.checkpoint.empty() ? "--checkpoint" : "--resume", 0, 0,
                       "applies to rule sets (--rules): the robot-level search (--robots) writes "
                       "no checkpoints");
    return;
  }
  if (o.allMarkers) throw InputError(what, 0, 0, "cannot be combined with --all-markers");
  if (o.symmetry) throw InputError(what, 0, 0, "cannot be combined with --symmetry");
  if (o.engine == "induction" || o.engine == "pdr" || !o.certificate.empty())
    throw InputError(what, 0, 0,
                     "runs the explicit search; it cannot be combined with --engine induction or "
                     "pdr, nor with --certificate");
  if (!o.checkpoint.empty()) checkOutputPath(o.checkpoint, "--checkpoint");
}

// Rethrows the exception being handled. When the run is spread over ranks, one rank's failure
// would leave the others waiting in a collective, so an allocation failure or an internal error
// ends them all first, with the exit code the failure has on one rank.
[[noreturn]] void rethrowAbortingPeers(bool spread) {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    if (spread) mpi::abortAll(kLimit, "out of memory before an answer; set a lower --max-memory");
    throw;
  } catch (const std::exception& e) {
    if (spread) mpi::abortAll(kUsage, std::string("internal error: ") + e.what());
    throw;
  }
}

verifier::Verification exploreDistributed(const geometry::ShapeMap& design,
                                          const verifier::RuleSet& rules,
                                          const verifier::RuleSetInfo& info,
                                          const std::string& variant,
                                          const verifier::SearchOptions& search,
                                          const VerifyOptions& o, verifier::DistributedStats& cost) {
  verifier::DistributedOptions d;
  if (o.mpi) d.comm = &mpi::world();
  d.fingerprint = checkpointFingerprint(design, info.name, variant, o.exploreAll);
  if (o.resumeGiven) {
    // Every rank reads the file; one that cannot must not leave the others waiting.
    std::optional<InputError> unreadable;
    try {
      d.resume = readResumeFile(o.resume, "a checkpoint");
    } catch (const InputError& e) {
      unreadable = e;
    }
    std::array<std::uint64_t, 1> failed = {unreadable ? 1u : 0u};
    if (d.comm) d.comm->max(failed);
    if (unreadable) throw *unreadable;
    if (failed[0] != 0)
      throw InputError(o.resume, 0, 0, "another rank cannot read the checkpoint");
  }
  if (!o.checkpoint.empty())
    d.writeCheckpoint = [path = o.checkpoint](const std::string& bytes) {
      writeOutputFile(path, bytes);
    };
  d.checkpointEvery = o.checkpointEvery;
  const bool spread = d.comm != nullptr && d.comm->size() > 1;
  try {
    return verifier::exploreDistributed(design, rules, info.name, search, d, &cost);
  } catch (const verifier::CheckpointMismatch& e) {
    // Every rank reads the same checkpoint and refuses it alike.
    throw InputError(o.resume, 0, 0, std::string("cannot resume from this checkpoint: ") + e.what());
  } catch (const std::length_error& e) {
    throw InputError(o.file, 0, 0, e.what());
  } catch (const verifier::PeerFailure&) {
    throw;  // rank 0 reports its own failure
  } catch (const InputError& e) {
    if (!spread || d.comm->rank() == 0) throw;  // the checkpoint's file, agreed by every rank
    throw verifier::PeerFailure(e.what());
  } catch (...) {
    rethrowAbortingPeers(spread);
  }
}

// ---- robot level (--robots) ------------------------------------------------------------------

// The request of `verify --robots`, from the options (the design is read by runRobotVerify).
RobotVerifyRequest robotRequest(const VerifyOptions& o) {
  RobotVerifyRequest r;
  r.file = o.file;
  r.algorithm = o.algorithm;
  r.robots = o.robots;
  r.anyRobots = o.anyRobots;
  r.collisions = o.collisions;
  r.dropOnRobot = o.dropOnRobot;
  r.ties = o.ties;
  r.alg2Literal = o.alg2Literal;
  r.abstractMemory = o.abstractMemory;
  r.symmetry = o.symmetry;
  r.maxStates = o.maxStates;
  r.maxMemory = o.maxMemory;
  r.timeLimit = o.timeLimit;
  r.threads = o.threads;
  if (o.mpi) {
    r.comm = &mpi::world();
    r.ranksOnThisMachine = mpi::ranksOnThisMachine();
  }
  auto line = std::make_shared<ProgressLine>("verify");
  const std::string what =
      o.anyRobots ? "robot-level, any number of robots, depth " : "robot-level, depth ";
  r.progress = [line, what](const verifier::SearchProgress& p) {
    if (line->due())
      line->show(what + std::to_string(p.layer) + ", " + roughCount(p.states) + " states, " +
                 roughCount(p.seconds > 0 ? p.states / p.seconds : 0.0) + "/s, " +
                 roughBytes(p.memoryBytes));
  };
  return r;
}

int runRobotVerify(const VerifyOptions& o) {
  if (!o.rules.empty() || !o.variant.empty())
    throw InputError("--robots", 0, 0,
                     "robot-level verification takes --algorithm, not --rules or --variant");
  if (o.allMarkers) throw InputError("--robots", 0, 0, "cannot be combined with --all-markers");
  if (o.algorithm.empty())
    throw UsageError("--robots", "needs --algorithm " + planner::robotAlgorithmNames());
  const RobotVerifyRequest request = robotRequest(o);
  const planner::RobotAlgorithmInfo& algorithm = checkRobotRequest(request);

  geometry::ShapeMap design = loadShape(o.file);
  checkCellLimit(o.file, design, verifier::kMaxVerifierCells, "robot-level verification");
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  warnIfInvalid(o.file, design, "verifying", algorithm.markerRules);
  const bool spread = request.comm != nullptr && request.comm->size() > 1;
  const RobotVerifyRun run = [&] {
    try {
      return robotVerify(request, design);
    } catch (const InputError&) {
      throw;  // every rank refuses the request alike
    } catch (...) {
      rethrowAbortingPeers(spread);
    }
  }();
  const planner::RobotVerification& v = run.verification;
  emit(
      {o.json, o.file, design.size(), o.resources},
      [&] {
        nlohmann::json doc = reports::robotVerificationJson(v, *run.swarm, run.instead);
        if (o.mpi) doc["mpi"] = reports::distributedRobotJson(v, run.cost);
        if (o.resources) doc["resources"] = {{"engine_peak_bytes", v.peakMemoryBytes}};
        return doc;
      },
      [&] { return reports::robotVerificationText(o.file, design, v, run.instead); });
  return exitCodeFor(v.verdict);
}

int runVerify(const VerifyOptions& o) {
  checkDistributedOptions(o);
  const bool robotOptions = !o.algorithm.empty() || !o.collisions.empty() || o.dropOnRobot ||
                            !o.ties.empty() || o.alg2Literal || o.abstractMemory;
  if (o.robots > 0) {
    return runRobotVerify(o);
  }
  if (robotOptions)
    throw InputError("--robots", 0, 0,
                     "--algorithm, --collisions, --drop-on-robot, --ties, --alg2-literal and "
                     "--abstract-memory need --robots "
                     "K (robot-level verification)");
  if (o.rules.empty())
    throw UsageError("--rules",
                     "is required (or --robots K --algorithm A for robot-level verification)");
  if (o.symmetry && (o.engine == "induction" || o.engine == "pdr" || !o.certificate.empty()))
    throw InputError("--symmetry", 0, 0,
                     "reduces the explicit search; it cannot be combined with --engine induction "
                     "or pdr, nor with --certificate");
  geometry::ShapeMap design = loadShape(o.file);
  if (o.allMarkers && !o.marker.empty())
    throw InputError("--marker", 0, 0, "cannot be combined with --all-markers");
  // Before the engine is chosen: whether a circuit takes the design can depend on the marker.
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  // The symbolic engines have no cell limit; the explicit one is checked before any work.
  const bool explicitOptions = o.maxStates != 0 || o.exploreAll || o.symmetry || o.distributed();
  const bool symbolic = wantsSymbolic(o.engine, o.certificate, design, o.rules, o.variant,
                                      o.allMarkers, explicitOptions);
  // An option of explicit search makes auto search explicitly where it would have chosen a
  // symbolic engine: said, so that a proof that is fast without the option is not lost silently.
  if (!symbolic && o.engine == "auto" && explicitOptions &&
      wantsSymbolic(o.engine, o.certificate, design, o.rules, o.variant, o.allMarkers, false))
    std::cerr << "cairn verify: --max-states, --explore-all, --symmetry, --mpi, --checkpoint and "
                 "--resume are options of explicit search, so --engine auto searches explicitly "
                 "here; without them it would use the symbolic engines on this "
              << design.size() << "-cell design\n";
  if (!symbolic)
    checkCellLimit(o.file, design, verifier::kMaxVerifierCells, "the explicit verifier");
  const verifier::RuleSetInfo& info = ruleSetByName(o.rules, o.variant);
  const std::string variant = variantInForce(info, o.variant);
  verifier::SearchOptions search;
  search.exploreAll = o.exploreAll;
  search.maxStates = o.maxStates;
  search.maxMemoryBytes = rankMemoryLimit(o.maxMemory, o.mpi ? mpi::ranksOnThisMachine() : 1);
  search.timeLimitSeconds = o.timeLimit;
  search.threads = searchThreads(o.threads);
  // From the start: ProgressLine decides what is shown and when.
  search.progressDelay = 0;
  search.progressInterval = 0.2;
  warnIfInvalid(o.file, design, "verifying");
  if (symbolic) {
    SymbolicRequest request{o.file,        &design,     &info,  o.variant,   o.engine,
                            o.certificate, o.timeLimit, o.json, o.maxMemory};
    request.marker = o.marker;
    request.threads = o.threads;
    return exitCodeFor(runSymbolicVerify(request));
  }

  if (!o.allMarkers) {
    const auto rules = makeRuleSet(info, design, o.file, o.variant);
    search.progress = progressLine(o, search, design.size(), "",
                                   !o.symmetry && symmetryWouldReduce(design, info, o.variant, *rules));
    verifier::DistributedStats cost;
    const verifier::Verification v =
        o.distributed()
            ? exploreDistributed(design, *rules, info, variant, search, o, cost)
            : exploreDesign(design, *rules, info, o.variant, search, o.file, o.symmetry);
    emit({o.json, o.file, design.size(), o.resources},
         [&] {
           nlohmann::json doc = reports::explicitVerificationJson(v, o.exploreAll, variant);
           if (o.mpi) doc["mpi"] = reports::distributedJson(v, cost);
           if (!o.checkpoint.empty() || o.resumeGiven)
             doc["checkpoint"] = reports::checkpointJson(o.checkpoint, o.resume, cost);
           if (o.resources) doc["resources"] = reports::resourcesJson(v);
           return doc;
         },
         [&] {
           return reports::verificationText(o.file, design, v, o.exploreAll, {o.marker, variant});
         });
    return exitCodeFor(v.verdict);
  }

  const std::vector<reports::MarkerRun> runs = exploreAllMarkers(
      design, info, o.variant, search, o.file, o.symmetry,
      [&](geometry::Cell m, verifier::SearchOptions& each) {
        each.progress = progressLine(o, each, design.size(), "marker " + geometry::toString(m) + ": ");
      });
  emit({o.json, o.file, design.size(), o.resources},
       [&] {
         return reports::allMarkersJson(info.name, runs, o.exploreAll, variant);
       },
       [&] { return reports::allMarkersText(o.file, info.name, runs, o.exploreAll, variant); });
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
                  "stop (incomplete, exit 3) before checking more than N states")
      ->check(wholeNumber(0, maxOf<std::uint64_t>()));
  sub->add_option("--max-memory", o->maxMemory,
                  "stop (incomplete, exit 3) before the process uses more than BYTES of memory "
                  "(suffixes K, M, G, T: powers of 1024; default 80% of the memory available: "
                  "physical memory, or a cgroup or ulimit bound when lower)");
  sub->add_option("--time-limit", o->timeLimit,
                  "stop (incomplete, exit 3) after SECONDS (over all markers with --all-markers)")
      ->check(seconds());
  sub->add_option("--threads", o->threads, "search threads (default: 2, or fewer cores)")
      ->check(wholeNumber(0, kMaxThreads));
  sub->add_option("--engine", o->engine,
                  "explicit (exhaustive search), induction (template invariants, Houdini, "
                  "CaDiCaL), pdr (ABC's PDR with BMC), or auto (the default: explicit up to 40 "
                  "cells or with --max-states/--explore-all, else induction then pdr)");
  sub->add_option("--certificate", o->certificate,
                  "with an induction proof, write the invariant to this file (check it with "
                  "`cairn check-certificate`)");
  sub->add_flag("--symmetry", o->symmetry,
                "explore one partial structure per orbit under the symmetries of the square that "
                "map the design onto itself about the marker and that the rule set respects: the "
                "same verdict and counts; the JSON's `symmetry` holds the group and the states "
                "explored (--max-states counts those); not for alg1 1A. With --robots: one state "
                "per class of states equal up to a permutation of robot ids, when the robots are "
                "interchangeable (1A, 1C; 1B under --collisions wait, --drop-on-robot or --ties "
                "first; 2 under --ties first): the "
                "same verdict and counts; the JSON's `robot_symmetry` holds the states stored "
                "(--max-states counts those), or why it was not applied");
  sub->add_option("--robots", o->robotsText,
                  "robot-level verification: every interleaving of K robots' single steps "
                  "(planner/RobotVerifier.h) instead of a rule set; `any`: a proof for every "
                  "number of robots (planner/AnyRobotsSearch.h, docs/robots-any.md) for 1A, 1B "
                  "(its memory abstracted), 1C and 2, a counterexample only when the exact "
                  "search of a count K replays it")
      ->check(CLI::Validator(
          [](std::string& text) {
            return text == "any" ? std::string() : wholeNumberProblem(text, 1, 64);
          },
          "K|any"))
      ->type_name("K|any");
  sub->add_option("--algorithm", o->algorithm, "with --robots: " + planner::robotAlgorithmNames());
  sub->add_option("--collisions", o->collisions,
                  "with --robots: share (robots may stand on one site; the default) or wait (a "
                  "robot waits behind another)");
  sub->add_flag("--drop-on-robot", o->dropOnRobot,
                "with --robots: a block may be dropped on a site another robot stands on");
  sub->add_option("--ties", o->ties, std::string("with --robots: ") + kTiesHelp)
      ->check(CLI::IsMember(kTieNames));
  sub->add_flag("--alg2-literal", o->alg2Literal,
                "with --robots --algorithm 2: the literal Alg 2 protocol (alg2), not alg2-fixed");
  sub->add_flag("--abstract-memory", o->abstractMemory,
                "with --robots, for robots that remember (1B): prove the design on the "
                "abstraction that forgets their memory, an adversary answering what the memory "
                "would decide (planner/MemoryAbstraction.h). `correct` is a proof for the real "
                "robots; where the abstraction is too coarse the run is incomplete with limit "
                "`engine` (never a counterexample: run without it for the exact search)");
  sub->add_flag("--mpi", o->mpi,
                "under mpirun: spread the search over the ranks (states owned by a hash, "
                "successors exchanged in rounds per layer or BFS depth; with --robots also the "
                "backward reachability of dead_end); the same verdict, counts and "
                "counterexample as one process; rank 0 prints. Not with --all-markers; with "
                "--rules not with --symmetry; with --robots one thread a rank and no "
                "--checkpoint");
  sub->add_option("--checkpoint", o->checkpoint,
                  "write the search state to FILE at layer boundaries (and when a limit or a "
                  "signal stops the search), to continue with --resume")
      ->type_name("FILE");
  sub->add_option("--checkpoint-every", o->checkpointEvery,
                  "with --checkpoint: at most one checkpoint per SECONDS (default 60; 0: every "
                  "layer)")
      ->check(seconds())
      ->each([o](const std::string&) { o->checkpointEveryGiven = true; });
  sub->add_option("--resume", o->resume,
                  "continue the search a --checkpoint FILE recorded (same design, rule set, "
                  "variant and --explore-all), to the same answer as one uninterrupted run")
      ->type_name("FILE")
      ->each([o](const std::string&) { o->resumeGiven = true; });
  return [o] {
    if (!o->robotsText.empty()) {
      o->anyRobots = o->robotsText == "any";
      o->robots = o->anyRobots ? 1 : static_cast<int>(std::stoi(o->robotsText));
    }
    return runVerify(*o);
  };
});

}  // namespace
}  // namespace cairn::tools
