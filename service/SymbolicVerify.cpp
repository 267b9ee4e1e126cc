#include "service/SymbolicVerify.h"

#include <algorithm>
#include <cstdio>

#include "geometry/InputError.h"
#include "service/ExplicitVerify.h"
#include "service/Lookups.h"
#include "service/OutputFile.h"
#include "verifier/DesignMasks.h"
#include "verifier/Replay.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Engine.h"
#include "verifier/symbolic/Portfolio.h"

namespace cairn::service {

namespace sym = verifier::symbolic;

bool wantsSymbolic(const std::string& engine, const std::string& certificate,
                   const geometry::ShapeMap& design, const std::string& rules,
                   const std::string& variant, bool allMarkers, bool explicitOptions) {
  if (engine != "auto" && engine != "explicit" && engine != "induction" && engine != "pdr")
    throw InputError("--engine", 0, 0,
                     "expected explicit, induction, pdr or auto, not '" + engine + "'");
  if (!certificate.empty() && (engine == "explicit" || engine == "pdr"))
    throw InputError("--certificate", 0, 0,
                     "needs --engine induction or auto (only induction proofs have a certificate)");
  if (engine == "explicit") return false;
  // --max-states, --max-memory and --explore-all are about explicit search: auto honours them.
  if (engine == "auto" && explicitOptions && certificate.empty()) return false;
  if (allMarkers) {
    if (engine == "auto" && certificate.empty()) return false;
    throw InputError("--all-markers", 0, 0, "works with --engine explicit only");
  }
  if (!sym::circuitSupports(rules)) {
    if (engine == "auto" && certificate.empty()) return false;
    throw InputError("--engine", 0, 0,
                     "the rule set '" + rules + "' has no circuit encoding; use --engine explicit");
  }
  if (engine == "auto")
    return !certificate.empty() ||
           !sym::autoChoosesExplicit(design, sym::circuitKey(rules, variant));
  return true;
}

namespace {

// The outcome as the explicit engine's Verification: a counterexample replayed under the
// explicit rule set (where the design is small enough for it), its violations and structure.
verifier::Verification asVerification(const SymbolicRequest& r, const sym::SymbolicOutcome& o) {
  using verifier::Property;
  verifier::Verification v;
  v.rules = r.info->name;
  v.verdict = o.verdict;
  v.stats.seconds = o.seconds;
  v.stats.limit = o.limit;
  if (o.verdict != verifier::Verdict::Counterexample) return v;
  verifier::Counterexample cx;
  cx.trace = o.trace;
  if (r.design->size() <= verifier::kMaxVerifierCells) {
    const auto rules = makeRuleSet(*r.info, *r.design, r.file, r.variant);
    v.protocol = rules->protocolBytes() > 0;
    const verifier::ReplayResult replayed = verifier::replay(*r.design, *rules, o.trace);
    if (replayed.refused || replayed.violations.empty())
      throw std::logic_error("the symbolic counterexample does not replay under " + v.rules);
    std::uint8_t mask = 0;
    for (const auto& viol : replayed.violations) mask |= verifier::bitOf(viol.kind);
    cx.kind = verifier::primaryViolation(mask);
    for (const auto& viol : replayed.violations)
      if (viol.kind == cx.kind) cx.violations.push_back(viol);
    for (const auto& viol : replayed.violations)
      if (viol.kind != cx.kind) cx.violations.push_back(viol);
    cx.structure = replayed.structure;
  } else {
    // Too large for the explicit rule sets: the circuit's word for the violation, no cells.
    std::uint8_t mask = 0;
    for (Property p : o.violated) mask |= verifier::bitOf(p);
    cx.kind = verifier::primaryViolation(mask);
    cx.violations.push_back({cx.kind, {}});
    cx.structure.push_back({0, 0});
    for (const geometry::Cell c : o.trace) cx.structure.push_back(c);
    std::sort(cx.structure.begin(), cx.structure.end(), geometry::rowMajorLess);
  }
  v.counterexample = std::move(cx);
  return v;
}

}  // namespace

SymbolicRun symbolicVerify(const SymbolicRequest& r) {
  sym::SymbolicOptions options;
  options.timeLimitSeconds = r.timeLimit;
  options.maxMemoryBytes = memoryLimit(r.maxMemory);
  const auto log = [&r](const std::string& line) {
    if (r.log)
      r.log(line);
    else
      std::fprintf(stderr, "cairn verify: %s\n", line.c_str());
  };
  options.progress = log;
  options.relationThreads = searchThreads(r.threads);
  const std::string engine = r.engine == "auto" ? "symbolic" : r.engine;
  // A certificate needs an induction proof, which explicit search's answer would not give;
  // past kMaxVerifierCells there is no explicit rule set to search with.
  const bool portfolio = r.engine == "auto" && r.certificate.empty() &&
                         r.design->size() <= verifier::kMaxVerifierCells;
  sym::SymbolicOutcome o;
  try {
    if (portfolio) {
      const auto rules = makeRuleSet(*r.info, *r.design, r.file, r.variant);
      sym::PortfolioOptions p;
      p.symbolic = options;
      p.engine = engine;
      p.circuit = sym::circuitKey(r.info->name, r.variant);
      sym::PortfolioOutcome both = sym::verifyPortfolio(*r.design, *rules, r.info->name, p);
      if (both.explicitAnswered || both.directedAnswered) {
        SymbolicRun run;
        run.outcome = std::move(both.symbolic);
        run.verification =
            std::move(both.directedAnswered ? *both.directedSearch : *both.explicitSearch);
        run.explicitAnswered = true;
        if (both.directedAnswered) {
          run.answeredBy = "directed";
          run.directed = std::move(both.directed);
        }
        return run;
      }
      o = std::move(both.symbolic);
    } else {
      if (r.engine == "auto")
        log(std::string("auto: induction, then pdr/bmc, without explicit search (") +
            (r.certificate.empty()
                 ? "it holds at most " + std::to_string(verifier::kMaxVerifierCells) + " cells"
                 : std::string("a certificate needs an induction proof")) +
            ")");
      o = sym::verifySymbolically(*r.design, sym::circuitKey(r.info->name, r.variant), engine,
                                  options);
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(r.file, 0, 0, e.what());
  }
  std::string written;
  if (!r.certificate.empty()) {
    if (o.verdict == verifier::Verdict::Correct && o.engine == "induction") {
      writeOutputFile(
          r.certificate,
          sym::writeCertificate(*r.design, sym::circuitKey(r.info->name, r.variant), o.invariant));
      written = r.certificate;
    } else {
      log(std::string("no certificate written: ") +
          (o.verdict == verifier::Verdict::Correct
               ? "the proof came from PDR, whose invariant cairn does not keep"
               : "nothing was proved"));
    }
  }
  verifier::Verification v = asVerification(r, o);
  return {std::move(o), std::move(v), std::move(written)};
}

}  // namespace cairn::service
