#include "tests/fuzz/FuzzTargets.h"

#include <memory>
#include <optional>
#include <string>

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "geometry/ShapeWriter.h"
#include "geometry/Validation.h"
#include "planner/RobotModel.h"
#include "verifier/DistributedSearch.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

namespace cairn::fuzz {
namespace {

using geometry::ShapeMap;

void require(bool holds, const std::string& what) {
  if (!holds) throw Finding(what);
}

geometry::ValidationReport validateChecked(const ShapeMap& shape,
                                           const geometry::ValidationOptions& options) {
  // The parser accepts only positive finite robot widths, so validate's std::invalid_argument
  // cannot be a correct answer here: it escapes as a finding.
  geometry::ValidationReport r = geometry::validate(shape, options);
  require(r.valid == r.problems.empty(), "validate: 'valid' disagrees with the problem list");
  require(r.cells == shape.size(), "validate: cell count differs from the design's");
  require(r.clearanceMethod != geometry::ClearanceMethod::Auto,
          "validate: the report names no clearance method");
  for (const auto& p : r.problems) require(!p.message.empty(), "validate: a problem without text");
  return r;
}

// Small designs the traces are replayed on: the demo's T (with a marker edge, so alg1 1A
// applies), and a ring around a one-cell hole with the marker in a corner.
const std::vector<ShapeMap>& replayDesigns() {
  static const std::vector<ShapeMap> designs = [] {
    std::vector<ShapeMap> d;
    d.push_back(geometry::parseShape("name = tee\nmarker-edge = south\n"
                                     "######\n######\n..##..\n..M#..\n",
                                     "tee"));
    d.push_back(geometry::parseShape("###\n#.#\nM##\n", "ring"));
    return d;
  }();
  return designs;
}

void replayOn(const ShapeMap& design, const verifier::RuleSet& rules,
              const std::vector<geometry::Cell>& trace) {
  verifier::ReplayResult r;
  try {
    r = verifier::replay(design, rules, trace);
  } catch (const std::invalid_argument&) {
    return;  // a cell outside the design, the marker or a repeated cell: documented
  }
  require(r.traceLength == trace.size(), "replay: trace length differs from the input's");
  require(r.steps.size() <= trace.size(), "replay: more steps than the trace has");
  if (r.refused) {
    require(*r.refused + 1 == r.steps.size(), "replay: steps go on after the refused one");
    require(!r.steps.back().allowed, "replay: the refused step is marked allowed");
  } else {
    require(r.steps.size() == trace.size(), "replay: a step is missing without a refusal");
  }
  for (std::size_t i = 0; i < r.steps.size(); ++i)
    require(r.steps[i].cell == trace[i], "replay: a step names another cell than the trace");
  require(r.complete == (r.structure.size() == design.size()),
          "replay: 'complete' disagrees with the final structure");
}

}  // namespace

void shapeTarget(std::string_view bytes) {
  ShapeMap shape;
  try {
    shape = geometry::parseShape(bytes, "fuzz.shape");
  } catch (const InputError&) {
    return;
  }
  // 1A and 1B between them take every path of validate (marker-edge, marker-interior); the
  // clearance method is Auto, the CLI's default. Comparing the grid and the exact (CGAL) tests
  // would be a stronger check, but CGAL under the sanitizers costs about 0.5 s even for a 6 x 4
  // design, which would leave the fuzzer at a few inputs per second.
  geometry::ValidationOptions options;
  options.algorithm = geometry::Algorithm::A1A;
  const auto a = validateChecked(shape, options);
  options.algorithm = geometry::Algorithm::A1B;
  const auto b = validateChecked(shape, options);
  require(a.cells == b.cells && a.clearanceMethod == b.clearanceMethod,
          "validate: the marker rules changed the design's figures");
  if (!shape.empty()) {
    const std::string written = geometry::writeShape(shape);
    require(geometry::parseShape(written, "written.shape") == shape,
            "writeShape: the written design parses to another design");
  }
}

void replayTarget(std::string_view bytes) {
  std::vector<geometry::Cell> trace;
  try {
    trace = verifier::parseTrace(bytes);
  } catch (const std::invalid_argument&) {
    return;
  }
  for (const ShapeMap& design : replayDesigns()) {
    for (const verifier::RuleSetInfo& info : verifier::ruleSets()) {
      const bool alg1 = info.name == "alg1";
      for (const std::string_view variant : {"1A", "1B", "1C"}) {
        std::unique_ptr<verifier::RuleSet> rules;
        try {
          rules = info.make(design, variant);
        } catch (const std::invalid_argument&) {
          continue;  // the rule set does not apply to this design (e.g. 1A on the ring)
        }
        replayOn(design, *rules, trace);
        if (!alg1) break;
      }
    }
  }
}

void robotTarget(std::string_view bytes) {
  planner::RobotModel model;
  try {
    model = planner::parseRobotModel(std::string(bytes), "fuzz.json");
  } catch (const InputError&) {
    return;
  }
  require(planner::parseRobotModel(planner::toJson(model), "written.json") == model,
          "toJson: the written robot model parses to another model");
}

const std::vector<CheckpointRun>& checkpointRuns() {
  // The T of the replay target under row (correct) and alg2 (protocol state, a counterexample),
  // and the ring under physical with --explore-all (the counterexample's path is stored).
  static const std::vector<CheckpointRun> runs = {
      {"fuzz=checkpoint\nrun=tee row", "name = tee\n######\n######\n..##..\n..M#..\n", "row",
       false},
      {"fuzz=checkpoint\nrun=tee alg2", "name = tee\n######\n######\n..##..\n..M#..\n",
       "alg2", false},
      {"fuzz=checkpoint\nrun=ring physical explore-all", "###\n#.#\n#.#\nM##\n", "physical",
       true},
  };
  return runs;
}

namespace {

void resumeOn(const CheckpointRun& run, const std::string& bytes) {
  const ShapeMap design = geometry::parseShape(run.shape, "checkpoint-run.shape");
  const std::unique_ptr<verifier::RuleSet> rules = verifier::ruleSetNamed(run.rules).make(design, "");
  verifier::SearchOptions options;
  options.exploreAll = run.exploreAll;
  options.maxStates = 20000;  // whatever a crafted file claims, the run stays small
  verifier::DistributedOptions d;
  d.fingerprint = run.fingerprint;
  d.resume = bytes;
  verifier::Verification v;
  try {
    v = verifier::exploreDistributed(design, *rules, run.rules, options, d);
  } catch (const verifier::CheckpointMismatch&) {
    return;
  }
  std::uint64_t states = 0;
  for (const std::uint64_t n : v.stats.layerStates) states += n;
  require(states == v.stats.states, "resume: the layer sizes do not add up to the states");
  require(v.stats.protocolStates >= v.stats.states, "resume: fewer protocol states than states");
  if (v.verdict == verifier::Verdict::Counterexample) {
    const verifier::ReplayResult r = verifier::replay(design, *rules, v.counterexample->trace);
    require(!r.refused, "resume: the counterexample's trace is refused by its rule set");
    bool shown = false;
    for (const auto& x : r.violations) shown = shown || x.kind == v.counterexample->kind;
    require(shown, "resume: the counterexample does not replay to its violation");
  }
}

}  // namespace

void checkpointTarget(std::string_view bytes) {
  const std::string asIs(bytes);
  std::string sealed = asIs;
  if (sealed.size() >= 8) {
    const std::uint64_t sum =
        verifier::checkpointChecksum(std::string_view(sealed).substr(0, sealed.size() - 8));
    for (int i = 0; i < 8; ++i) sealed[sealed.size() - 8 + i] = static_cast<char>(sum >> (8 * i));
  }
  for (const CheckpointRun& run : checkpointRuns()) {
    resumeOn(run, asIs);
    if (sealed != asIs) resumeOn(run, sealed);
  }
}

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {{"shape", shapeTarget},
                                          {"replay", replayTarget},
                                          {"robot", robotTarget},
                                          {"checkpoint", checkpointTarget}};
  return all;
}

const Target* findTarget(std::string_view name) {
  for (const Target& t : targets())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace cairn::fuzz
