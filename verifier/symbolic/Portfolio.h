#pragma once
// `--engine auto` above the designs it searches explicitly: explicit breadth-first search
// (verifier/Explorer.h) beside the symbolic engines (verifier/symbolic/Engine.h: induction, then
// the PDR/BMC pair), within one set of limits, and the first definite answer (correct or a
// counterexample) wins. A shallow counterexample that explicit search finds in a second then
// never waits for BMC to unroll its frames, and a proof that induction finds in a second never
// waits for explicit search to enumerate its states.
//
// A third side, the directed search of verifier/DirectedSearch.h (single walks through the rule
// set, for counterexamples deeper than breadth-first search and BMC reach), starts once explicit
// search has had kDirectedDelaySeconds to find a shortest counterexample, or at once when explicit
// search cannot hold the design. Its counterexample has been replayed under the rule set and is
// not shown to be shortest (Counterexample::shortest false); it wins like any other answer. It
// stops after PortfolioOptions::directedAttachments attachments' worth of walks (they find
// nothing on a correct design, and the core they take is the other sides').
//
// Yielding. On a block protocol the face relation (verifier/symbolic/SiteSplit.h) is what
// proves the designs explicit search cannot finish, and it splits its site codes between
// SymbolicOptions::relationThreads threads: from explicitYieldSeconds on, explicit search waits
// at its next poll of the clock while the relation runs (SearchLimits::pause), and goes on when
// the relation has ended (it ends at the first step that falsifies it). Both are said on stderr.
//
// Limits. The time limit and an interruption bind both sides alike. Explicit search gets
// kExplicitMemoryShare of the memory limit, measured as the resident memory of the whole
// process (so it also stops when the symbolic side has grown past that share); the symbolic side
// keeps the whole limit, which includes what explicit search holds while it runs, and gives ABC
// its half of what is left as before. Explicit search that stops at its share, or that cannot
// hold the design at all (more than kMaxVerifierCells cells, keys too wide), leaves the symbolic
// side running: it is not a limit of the run. The loser is stopped through its own cancellation
// flag (SearchLimits::cancel, SymbolicOptions::cancel) at its next poll; ABC is killed within
// 0.1 s, and the explicit search's threads are joined before this returns.

#include <optional>
#include <string>

#include "geometry/ShapeMap.h"
#include "verifier/DirectedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Engine.h"

namespace cairn::verifier::symbolic {

inline constexpr double kExplicitMemoryShare = 0.5;
// A shallow counterexample is found shortest by explicit search within this; the directed
// search's would not be.
inline constexpr double kDirectedDelaySeconds = 2.0;
// The symbolic side starts after explicit search has had this long alone (or has ended), so a
// shallow counterexample that explicit search finds at once does not share the cores with the
// symbolic engines' set-up; a proof waits at most this long for it.
inline constexpr double kExplicitHeadStartSeconds = 0.5;
inline constexpr std::uint64_t kMinDirectedWalks = 50;
// On a protocol, explicit search waits while the face relation runs from this on (the same
// time as the directed search's delay: a shallow counterexample is explicit search's before).
inline constexpr double kExplicitYieldSeconds = kDirectedDelaySeconds;

struct PortfolioOptions {
  // The time and memory limits of the whole run, the progress lines of both sides ("auto: ..."
  // for what the portfolio does), and ABC.
  SymbolicOptions symbolic;
  // The symbolic side: an engine of verifySymbolically ("symbolic": induction, then PDR/BMC).
  std::string engine = "symbolic";
  // The circuit the symbolic side builds (circuitKey: "alg1:1A" names the variant); empty: the
  // rule set's name.
  std::string circuit;
  // Explicit search's threads: the symbolic side keeps a core busy (two during PDR/BMC).
  unsigned explicitThreads = 1;
  // How long explicit search runs alone before the symbolic side starts (it starts at once when
  // explicit search ends or cannot run).
  double explicitHeadStartSeconds = kExplicitHeadStartSeconds;
  // On a protocol (RuleSet::protocolBytes), explicit search waits from this on while the face
  // relation runs (verifier/symbolic/SiteSplit.h); negative: it never waits.
  double explicitYieldSeconds = kExplicitYieldSeconds;
  // The directed search's budget in attachments (0: no directed search): as many walks as make
  // this many attachments on the design (a walk that completes it makes cells - 1), at least
  // kMinDirectedWalks; it stops earlier when another side answers.
  std::uint64_t directedAttachments = 100000;
  std::uint64_t directedSeed = 1;
};

struct PortfolioOutcome {
  // The side whose answer this is: true when explicit search answered first; then
  // `explicitSearch` is the answer (with its state counts), else `symbolic` is.
  bool explicitAnswered = false;
  // What explicit search found or how far it got; nullopt when it did not run, and then
  // `explicitSkipped` says why.
  std::optional<Verification> explicitSearch;
  std::string explicitSkipped;
  // The symbolic side's outcome. When neither side answered, the run's outcome: its limit, and
  // its reason, which then also says where explicit search stopped.
  SymbolicOutcome symbolic;
  // True when the directed search answered first; then `directedSearch` holds the answer, with
  // `directed` the walks it took (explicitAnswered is then false).
  bool directedAnswered = false;
  std::optional<Verification> directedSearch;
  std::optional<DirectedSearchResult> directed;
  // "explicit", "directed" or the symbolic engine that answered; when none did, the symbolic
  // engine that ran last.
  std::string engine() const {
    return explicitAnswered ? "explicit" : directedAnswered ? "directed" : symbolic.engine;
  }
};

// Runs both sides and returns when one has answered and the other has stopped, or when both
// have stopped without an answer. Throws what verifySymbolically throws (a rule set without a
// circuit, ABC that cannot run), after explicit search has stopped.
// \pre rules was made for this very design (same marker); circuitSupports(rulesName)
PortfolioOutcome verifyPortfolio(const geometry::ShapeMap& design, const RuleSet& rules,
                                 const std::string& rulesName, const PortfolioOptions& options);

}  // namespace cairn::verifier::symbolic
