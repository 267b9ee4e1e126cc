#include "tests/fuzz/FuzzTargets.h"

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "geometry/ShapeWriter.h"
#include "geometry/Validation.h"
#include "planner/RobotModel.h"
#include "verifier/DistributedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Invariant.h"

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

namespace {

namespace sym = verifier::symbolic;

// The designs certificates are read for: the demo's T (cells west of the marker) and an L
// whose marker is its north-east end (every other cell west or south of it). Their seeds in
// corpus/certificate/ were written by `cairn verify --certificate` for these very texts.
const std::vector<ShapeMap>& certificateDesigns() {
  static const std::vector<ShapeMap> designs = [] {
    std::vector<ShapeMap> d;
    d.push_back(
        geometry::parseShape("name = tee\nmarker-edge = south\n"
                             "######\n######\n..##..\n..M#..\n",
                             "tee"));
    d.push_back(geometry::parseShape("###M\n#...\n#...\n", "ell"));
    return d;
  }();
  return designs;
}

// What one (design, rule set) pair is, computed once: the circuit, whether explicit search finds
// the rule set correct, and every reachable state as the invariant's state variables (cells,
// then face bits).
struct CertificateModel {
  sym::Circuit circuit;
  bool correct = false;
  std::vector<std::vector<bool>> reachable;
};

const CertificateModel& certificateModel(std::size_t design, const std::string& rules) {
  static std::map<std::pair<std::size_t, std::string>, CertificateModel> models;
  const auto key = std::make_pair(design, rules);
  if (const auto it = models.find(key); it != models.end()) return it->second;
  const ShapeMap& shape = certificateDesigns()[design];
  CertificateModel m;
  m.circuit = sym::buildCircuit(shape, rules);
  verifier::SearchOptions search;
  search.threads = 1;
  m.correct =
      verifier::explore(shape, *verifier::ruleSetNamed(rules).make(shape, ""), rules, search)
          .verdict == verifier::Verdict::Correct;
  // Breadth-first over the circuit's own states, each step one site's input code.
  const sym::Aig& aig = m.circuit.aig;
  sym::Invariant shapeOnly;
  shapeOnly.cells = shape.size();
  std::vector<bool> start(aig.latchCount());
  for (std::size_t i = 0; i < start.size(); ++i) start[i] = aig.latch(i).init;
  std::set<std::vector<bool>> seen{start};
  std::vector<std::vector<bool>> todo{start};
  while (!todo.empty()) {
    const std::vector<bool> latches = todo.back();
    todo.pop_back();
    std::vector<bool> state(shapeOnly.vars(), false);
    for (std::size_t site = 0; site < shape.size(); ++site) {
      const std::vector<bool> values = aig.evaluate(m.circuit.inputsChoosing(site), latches);
      if (site == 0) {
        for (std::size_t i = 0; i < shape.size(); ++i) {
          state[i] = sym::Aig::valueOf(values, m.circuit.block[i]);
          if (m.circuit.face.empty()) continue;
          for (int d = 0; d < 4; ++d)
            for (int b = 0; b < 2; ++b)
              state[shape.size() + 8 * i + 2 * d + b] =
                  sym::Aig::valueOf(values, m.circuit.face[i][d][b]);
        }
        m.reachable.push_back(state);
      }
      std::vector<bool> next(latches.size());
      for (std::size_t l = 0; l < next.size(); ++l)
        next[l] = sym::Aig::valueOf(values, aig.latch(l).next);
      if (seen.insert(next).second) todo.push_back(std::move(next));
    }
  }
  return models.emplace(key, std::move(m)).first->second;
}

bool sameTerms(const std::vector<sym::Term>& a, const std::vector<sym::Term>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].ref != b[i].ref || a[i].negated != b[i].negated) return false;
  return true;
}

}  // namespace

void certificateTarget(std::string_view bytes) {
  const std::string text(bytes);
  std::size_t which = 0;
  for (std::size_t d = 0; d < certificateDesigns().size(); ++d)
    if (text.find("design " + sym::designHash(certificateDesigns()[d])) != std::string::npos)
      which = d;
  const ShapeMap& design = certificateDesigns()[which];
  sym::ParsedCertificate cert;
  try {
    cert = sym::parseCertificate(text, design, "fuzz.cert");
  } catch (const InputError&) {
    return;
  }
  const sym::Invariant& inv = cert.invariant;
  require(cert.version == 1 || cert.version == 2, "parseCertificate: a version it does not know");
  require(cert.clauseLines.size() == inv.clauses.size(),
          "parseCertificate: a clause without its line");
  // Written back (always version 2), the certificate reads as the same invariant.
  const sym::ParsedCertificate again =
      sym::parseCertificate(sym::writeCertificate(design, cert.rules, inv), design, "written.cert");
  require(again.version == sym::kCertificateVersion && again.rules == cert.rules &&
              again.invariant.defs.size() == inv.defs.size() &&
              again.invariant.clauses.size() == inv.clauses.size(),
          "writeCertificate: the written certificate has other items");
  for (std::size_t d = 0; d < inv.defs.size(); ++d)
    require(again.invariant.defs[d].conjunction == inv.defs[d].conjunction &&
                sameTerms(again.invariant.defs[d].args, inv.defs[d].args),
            "writeCertificate: a definition reads back otherwise");
  for (std::size_t j = 0; j < inv.clauses.size(); ++j)
    require(sameTerms(again.invariant.clauses[j], inv.clauses[j]),
            "writeCertificate: a clause reads back otherwise");
  if (!sym::circuitSupports(cert.rules)) return;  // check-certificate refuses it (exit 2)
  const CertificateModel& model = certificateModel(which, cert.rules);
  sym::Deadline deadline(5);
  sym::CertificateCheck check;
  try {
    check = sym::checkInvariant(model.circuit, design, inv, deadline);
  } catch (const std::runtime_error&) {
    return;  // the time limit (exit 3)
  }
  if (!check.holds) {
    require(!check.failed.empty(), "checkInvariant: refused without saying why");
    require(check.failed == "bad" || (check.clause && *check.clause < inv.clauses.size()),
            "checkInvariant: a failing clause that is not one");
    return;
  }
  // Holding means: an inductive invariant of the marker alone that excludes every bad state. So
  // the rule set is correct here, and every reachable state satisfies every clause.
  require(model.correct,
          "checkInvariant: a certificate holds for a rule set with a counterexample");
  for (const std::vector<bool>& state : model.reachable) {
    const std::vector<bool> defs = sym::evaluateDefinitions(inv, state);
    for (const auto& clause : inv.clauses) {
      bool sat = false;
      for (sym::Term t : clause) sat = sat || sym::termValue(inv, state, defs, t);
      require(sat, "checkInvariant: a certificate holds that a reachable state falsifies");
    }
  }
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
                                          {"certificate", certificateTarget},
                                          {"checkpoint", checkpointTarget}};
  return all;
}

const Target* findTarget(std::string_view name) {
  for (const Target& t : targets())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace cairn::fuzz
