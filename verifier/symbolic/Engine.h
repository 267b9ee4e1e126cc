#pragma once
// The symbolic engines of `cairn verify --engine`: induction (verifier/symbolic/Induction.h),
// bounded model checking with CaDiCaL, and ABC's PDR run as a child process, with PDR and BMC as
// a portfolio on the two cores. They answer for designs far past what explicit search reaches,
// but count no states.
//
// Limits. Every phase honours the time limit, the memory limit and an interruption: building
// the circuit, the candidates and the CNF polls them every few thousand gates or clauses, every
// SAT call has the deadline as its terminator, and ABC is killed at the deadline. The memory
// limit bounds the resident memory of this process (verifier/MemoryBudget.h), read at most every
// 10 ms; ABC gets half of what is left when it starts, as its address-space limit, and this
// process the other half. A design whose encoding cannot fit is refused before it is built: by
// encodingBytesAtLeast() from its cell count, and once the circuit is built, from its gates.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/Explorer.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::verifier::symbolic {

struct SymbolicOptions {
  double timeLimitSeconds = 0;  // 0: none
  std::uint64_t maxMemoryBytes = 0;  // the process's resident memory; 0: none
  std::function<void(const std::string&)> progress;
  std::string abc = "berkeley-abc";  // the ABC binary, looked up on PATH
  // Stops the run as an interruption would, for this run alone (verifier/symbolic/Portfolio.h
  // sets it when explicit search has answered); not owned, null: none.
  const std::atomic<bool>* cancel = nullptr;
  // The face relation's threads (verifier/symbolic/SiteSplit.h: the site codes split between
  // them; the answer is the same for any number).
  unsigned relationThreads = 1;
  // Set while the face relation runs, and cleared when it ends (not owned; null: none): the
  // portfolio's explicit search yields its core to the relation then.
  std::atomic<bool>* relationRunning = nullptr;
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
// counterexample found is a shortest one. Stops at maxDepth (0: none) or at any limit of the
// deadline (Limit::Time, Memory, Interrupted), also while it adds a frame.
SymbolicOutcome bmc(const Circuit& circuit, const geometry::ShapeMap& design, Deadline& deadline,
                    std::size_t maxDepth, const std::function<void(const std::string&)>& progress,
                    const std::atomic<bool>* cancel = nullptr);

// `engine` is "induction", "pdr" or "symbolic" (induction, then PDR with what time is left).
// `rules` is a rule set's name or a circuit key (verifier/symbolic/Circuit.h: "alg1:1A"). A
// counterexample of an over-approximating circuit (alg1) is reported only when it replays under
// the rule set; otherwise the outcome is incomplete, limit engine, and `reason` names the
// trace and why it is the abstraction's own.
// Throws std::invalid_argument for a rule set without a circuit, std::runtime_error when ABC
// cannot be run. After keepUntilExit() (verifier/symbolic/Disposal.h) the engines run on a
// thread of their own, which is left to the process's exit when it has not stopped
// kAbandonSeconds after a limit; the outcome then says so in `reason`.
SymbolicOutcome verifySymbolically(const geometry::ShapeMap& design, const std::string& rules,
                                   const std::string& engine, const SymbolicOptions& options);

inline constexpr double kAbandonSeconds = 0.3;

// A counterexample of an over-approximating circuit (Circuit::overApproximate) replayed under
// the rule set itself (`key`: a circuit key, verifier/symbolic/Circuit.h). Returned as it is,
// with the violations the rule set sees, when it replays to a violation; otherwise it is the
// abstraction's own (or, past kMaxVerifierCells, cannot be replayed), and the result is
// incomplete, limit engine, with a reason that names the trace's length and why.
// \pre abstract.verdict == Verdict::Counterexample
SymbolicOutcome confirmUnderRules(SymbolicOutcome abstract, const geometry::ShapeMap& design,
                                  const std::string& key);

// Whether `--engine auto` verifies this design explicitly: at most kAutoExplicitCells cells
// (the 6 × 6 square, 36 cells, has 709,207 `row` states and takes about a second; the 8 × 8
// has 232 M). Rule sets without a circuit are always explicit, and so are designs the rule set's
// encoder refuses (circuitObstacle). `rules` is a rule set's name or a circuit key ("alg1:1A"):
// a refusal can depend on the variant.
inline constexpr std::size_t kAutoExplicitCells = 40;
bool autoChoosesExplicit(const geometry::ShapeMap& design, const std::string& rules);

// The least memory that the circuit and one frame of it in CaDiCaL take for a design of `cells`
// cells under `rules` (every engine builds both): the fewest gates per cell of any design shape
// (a one-cell-wide bar: 11 for adjacent and physical, 15 for row, 18 for alg1, 42 for the block protocols;
// a square has 2-5 times as many) times the bytes per gate below. A lower bound, so that no
// design that could fit is refused.
std::uint64_t encodingBytesAtLeast(std::size_t cells, std::string_view rules);
// The least memory one frame of a circuit of `gates` and gates takes in CaDiCaL.
std::uint64_t frameBytesAtLeast(std::size_t gates);
// Bytes per and gate: in the Aig (the gate, its hash entry), and in CaDiCaL (three clauses with
// their watches, the gate's variable). Measured with the 100 × 100 and 200 × 200 squares: the
// Aig 60-65, one induction step (a frame and the invariant's definitions) 575-670.
inline constexpr std::uint64_t kAigBytesPerGate = 50;
inline constexpr std::uint64_t kFrameBytesPerGate = 400;

}  // namespace cairn::verifier::symbolic
