#pragma once
// Verification with `--engine induction|pdr|auto` for one design and marker: the engine choice,
// the symbolic engines of verifier/symbolic/Engine.h (or under `auto` their portfolio with
// explicit search), their counterexamples replayed under the explicit rule set, and the
// certificate file. `cairn verify`, `cairn report` and the Python module's verify() call it.

#include <functional>
#include <optional>
#include <string>

#include "geometry/ShapeMap.h"
#include "verifier/DirectedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Engine.h"

namespace cairn::service {

struct SymbolicRequest {
  std::string file;
  const geometry::ShapeMap* design = nullptr;
  const verifier::RuleSetInfo* info = nullptr;
  std::string variant;
  std::string engine;  // induction, pdr, auto
  std::string certificate;
  double timeLimit = 0;
  bool json = false;
  std::string maxMemory = "";  // --max-memory as given; "": the default share of the machine
  // Where the engine's log lines go (its rounds, a certificate not written); empty: stderr as
  // "cairn verify: <line>". The Python module hands them to its logger instead.
  std::function<void(const std::string&)> log = {};
  std::string marker = "";  // --marker as given (for the text report of explicit search)
  // --threads: the face relation's threads (verifier/symbolic/SiteSplit.h); 0: searchThreads'
  // default (service/ExplicitVerify.h). Explicit search under `auto` keeps one thread.
  unsigned threads = 0;
};

// Whether `--engine E` (with --certificate C) takes the symbolic path for this design; throws
// InputError for an unknown engine or a combination that cannot work. `auto` is explicit for
// small designs (verifier/symbolic/Engine.h), for rule sets without a circuit, with
// --all-markers, and when an option of explicit search (`explicitOptions`: --max-states,
// --explore-all, --symmetry, the distributed driver's) was given; --certificate makes it
// symbolic. (--max-memory binds every engine, so it chooses none.) `variant` is --variant as
// given ("" for the default): `auto` is explicit, too, where the circuit of the rule set and
// that variant refuses the design (verifier/symbolic/Circuit.h, circuitObstacle), which then
// only explicit search can verify.
bool wantsSymbolic(const std::string& engine, const std::string& certificate,
                   const geometry::ShapeMap& design, const std::string& rules,
                   const std::string& variant, bool allMarkers, bool explicitOptions);

// The run without its report: the engine's outcome, the same as the explicit engine's
// Verification, and the certificate file written ("" when none). Under `auto` (without
// --certificate, on a design explicit search can hold) the run is the portfolio of
// verifier/symbolic/Portfolio.h: when explicit search answered first, `explicitAnswered` is set
// and `verification` is its own, state counts included (reported as `--engine explicit` reports).
struct SymbolicRun {
  verifier::symbolic::SymbolicOutcome outcome;
  verifier::Verification verification;
  std::string certificate;
  bool explicitAnswered = false;
  // With explicitAnswered: the engine whose Verification it is, "explicit" or "directed" (the
  // portfolio's directed search: its counterexample is not shown to be shortest); the directed
  // search's walks when it answered.
  std::string answeredBy = "explicit";
  std::optional<verifier::DirectedSearchResult> directed;
};
SymbolicRun symbolicVerify(const SymbolicRequest& request);

}  // namespace cairn::service
