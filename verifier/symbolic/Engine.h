#pragma once
// The symbolic engines of `cairn verify --engine`: induction (verifier/symbolic/Induction.h),
// bounded model checking with CaDiCaL, and ABC's PDR run as a child process, with PDR and BMC as
// a portfolio on the two cores. They answer for designs far past what explicit search reaches,
// but count no states.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/Explorer.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::verifier::symbolic {

struct SymbolicOptions {
  double timeLimitSeconds = 0;  // 0: none
  std::function<void(const std::string&)> progress;
  std::string abc = "berkeley-abc";  // the ABC binary, looked up on PATH
};

struct SymbolicOutcome {
  Verdict verdict = Verdict::Incomplete;
  std::string engine;  // "induction", "pdr", "bmc": the engine that answered (or ran last)
  // Limit::Engine when the engine ended without an answer and without a budget or signal.
  Limit limit = Limit::None;
  std::string reason;  // why incomplete (induction could not prove, PDR gave up, ...)
  std::optional<std::size_t> invariantClauses;  // proofs by induction
  std::optional<std::size_t> frames;  // PDR's frames, BMC's depth, 1 for induction
  Invariant invariant;               // induction proofs: what the certificate holds
  // Counterexamples: the attachments (marker-relative) and the violated properties of the last
  // state according to the circuit (dead_end, blocked, trapped).
  std::vector<geometry::Cell> trace;
  std::vector<Property> violated;
  double seconds = 0;
};

// Bounded model checking from depth 0 upwards (incremental, one frame per depth): the first
// counterexample found is a shortest one. Stops at maxDepth (0: none) or the deadline.
SymbolicOutcome bmc(const Circuit& circuit, const geometry::ShapeMap& design, Deadline& deadline,
                    std::size_t maxDepth, const std::function<void(const std::string&)>& progress,
                    const std::atomic<bool>* cancel = nullptr);

// `engine` is "induction", "pdr" or "symbolic" (induction, then PDR with what time is left).
// Throws std::invalid_argument for a rule set without a circuit, std::runtime_error when ABC
// cannot be run.
SymbolicOutcome verifySymbolically(const geometry::ShapeMap& design, const std::string& rules,
                                   const std::string& engine, const SymbolicOptions& options);

// Whether `--engine auto` verifies this design explicitly: at most kAutoExplicitCells cells
// (the 6 × 6 square, 36 cells, has 709,207 `row` states and takes about a second; the 8 × 8
// has 232 M). Rule sets without a circuit (alg1) are always explicit.
inline constexpr std::size_t kAutoExplicitCells = 40;
bool autoChoosesExplicit(const geometry::ShapeMap& design, const std::string& rules);

}  // namespace cairn::verifier::symbolic
