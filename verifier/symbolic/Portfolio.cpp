#include "verifier/symbolic/Portfolio.h"

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "verifier/DesignMasks.h"
#include "verifier/Interrupt.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Disposal.h"

namespace cairn::verifier::symbolic {

namespace {

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s", s);
  return text;
}

std::string mebibytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f MiB", static_cast<double>(bytes) / 1048576.0);
  return text;
}

// "correct", or "counterexample (trapped, 10 steps)"; `kind` may be empty.
std::string answerWords(Verdict verdict, std::string_view kind, std::size_t steps) {
  if (verdict == Verdict::Correct) return "correct";
  std::string words = "counterexample (";
  if (!kind.empty()) words += std::string(kind) + ", ";
  return words + std::to_string(steps) + (steps == 1 ? " step)" : " steps)");
}

// Who answered: set once, by the first side with a definite answer.
enum Winner : int { kNone = 0, kExplicit = 1, kSymbolic = 2, kDirected = 3 };

// The directed search's answer as explicit search's Verification would carry it: the states on
// its trace (distinct, and reachable) and its attachments as transitions, no layers.
Verification directedVerification(const std::string& rulesName, const RuleSet& rules,
                                  const DirectedSearchResult& d) {
  Verification v;
  v.rules = rulesName;
  v.verdict = d.verdict;
  v.protocol = rules.protocolBytes() > 0;
  v.stats.seconds = d.seconds;
  v.stats.limit = d.limit;
  if (d.counterexample) {
    v.stats.states = d.counterexample->trace.size() + 1;
    v.stats.protocolStates = v.stats.states;
    v.stats.transitions = d.counterexample->trace.size();
    v.counterexample = d.counterexample;
  }
  return v;
}

}  // namespace

PortfolioOutcome verifyPortfolio(const geometry::ShapeMap& design, const RuleSet& rules,
                                 const std::string& rulesName, const PortfolioOptions& options) {
  if (!circuitSupports(rulesName)) (void)buildCircuit(design, rulesName);  // its reason
  const auto say = [&](const std::string& line) {
    if (options.symbolic.progress) options.symbolic.progress("auto: " + line);
  };
  const auto start = std::chrono::steady_clock::now();
  const auto since = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // The symbolic side's flag outlives this call when its engines are left to the exit
  // (verifySymbolically after keepUntilExit()), which still poll it then.
  const Disposable<std::atomic<bool>> stopSymbolic = makeDisposable<std::atomic<bool>>(false);
  std::atomic<bool> stopExplicit{false};
  std::atomic<bool> stopDirected{false};
  std::atomic<int> winner{kNone};
  std::atomic<bool> explicitDone{false};
  std::atomic<bool> symbolicStarted{false};
  // Set by the symbolic side while the face relation runs (a protocol's proof, SiteSplit.h).
  std::atomic<bool> relationRunning{false};
  std::atomic<bool> yielding{false};
  double explicitEnded = 0, symbolicEnded = 0;  // seconds since the start; read after the join

  PortfolioOutcome out;
  SearchOptions search;
  search.timeLimitSeconds = options.symbolic.timeLimitSeconds;
  search.maxMemoryBytes = static_cast<std::uint64_t>(
      static_cast<double>(options.symbolic.maxMemoryBytes) * kExplicitMemoryShare);
  search.threads = std::max(1u, options.explicitThreads);
  search.cancel = &stopExplicit;
  // On a protocol the face relation is the engine that proves the designs explicit search is
  // out of its depth on (a 2 x 200 rectangle: millions of states), and it is CPU-bound: from
  // kYieldAfterSeconds on, explicit search waits while the relation runs and lets it have its
  // core (its threads, SymbolicOptions::relationThreads). Shallow counterexamples are found
  // before that; deep ones are the directed search's, which does not wait.
  const bool yieldToRelation = rules.protocolBytes() > 0 && options.engine != "pdr" &&
                               options.explicitYieldSeconds >= 0;
  if (yieldToRelation)
    search.pause = [&] {
      const bool wait = relationRunning.load(std::memory_order_relaxed) &&
                        since() >= options.explicitYieldSeconds;
      if (wait != yielding.load(std::memory_order_relaxed)) {
        yielding = wait;
        say(wait ? "explicit search yields its core to the face relation while it runs (from " +
                       seconds(since()) + ")"
                 : "the face relation has ended: explicit search goes on (" + seconds(since()) +
                       ")");
      }
      return wait;
    };
  const std::string symbolicSide =
      options.engine == "symbolic" ? "induction, then pdr/bmc," : options.engine;
  std::exception_ptr explicitFailure;
  std::optional<std::thread> explicitThread;
  if (design.size() > kMaxVerifierCells) {
    out.explicitSkipped =
        "explicit search holds at most " + std::to_string(kMaxVerifierCells) + " cells";
  } else {
    say("explicit search (" + std::to_string(search.threads) +
        (search.threads == 1 ? " thread" : " threads") +
        (search.maxMemoryBytes ? ", up to " + mebibytes(search.maxMemoryBytes) : std::string()) +
        ") and " + symbolicSide + " in parallel, the symbolic side after explicit search's " +
        seconds(options.explicitHeadStartSeconds) + " head start; the first answer wins" +
        (yieldToRelation ? "; the face relation on " +
                               std::to_string(std::max(1u, options.symbolic.relationThreads)) +
                               (options.symbolic.relationThreads > 1 ? " threads" : " thread") +
                               ", explicit search yielding to it from " +
                               seconds(options.explicitYieldSeconds)
                         : std::string()));
    explicitThread.emplace([&] {
      try {
        Verification v = explore(design, rules, rulesName, search);
        const bool definite = v.verdict != Verdict::Incomplete;
        out.explicitSearch = std::move(v);
        int none = kNone;
        if (definite && winner.compare_exchange_strong(none, kExplicit)) {
          stopSymbolic->store(true);
          stopDirected = true;
          const Verification& r = *out.explicitSearch;
          say("explicit search answered first: " +
              answerWords(r.verdict, r.counterexample ? toString(r.counterexample->kind) : "",
                          r.counterexample ? r.counterexample->trace.size() : 0) +
              " after " + std::to_string(r.stats.states) + " states in " + seconds(since()) +
              (symbolicStarted.load() ? "; stopping the symbolic engines" : ""));
        } else if (!definite && !stopExplicit.load() &&
                   out.explicitSearch->stats.limit == Limit::Memory) {
          say("explicit search stopped at its share of the memory limit (" +
              mebibytes(search.maxMemoryBytes) + ") after " +
              std::to_string(out.explicitSearch->stats.states) + " states, " + seconds(since()) +
              "; the symbolic engines go on");
        }
      } catch (const std::length_error& e) {
        // The design's states do not fit the explicit verifier's keys: the symbolic side alone.
        out.explicitSkipped = e.what();
        say("explicit search cannot run here (" + out.explicitSkipped +
            "); the symbolic engines go on");
      } catch (...) {
        explicitFailure = std::current_exception();
      }
      // What the search's own threads allocated outside its pool goes back to the system, for
      // the symbolic side (and ABC's share of what is left) to have.
      ::malloc_trim(0);
      explicitEnded = since();
      explicitDone = true;
    });
  }
  if (!out.explicitSkipped.empty() && !explicitThread)
    say(out.explicitSkipped + ": " + symbolicSide + " alone");

  std::exception_ptr directedFailure;
  std::optional<std::thread> directedThread;
  if (options.directedAttachments > 0 && design.size() <= kMaxVerifierCells) {
    directedThread.emplace([&] {
      try {
        // Explicit search first has its chance at a shortest counterexample.
        while (since() < kDirectedDelaySeconds && !explicitDone.load() && !stopDirected.load())
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (stopDirected.load()) return;
        DirectedSearchOptions d;
        d.seed = options.directedSeed;
        d.maxWalks = std::max<std::uint64_t>(
            kMinDirectedWalks,
            options.directedAttachments / std::max<std::size_t>(1, design.size() - 1));
        d.cancel = &stopDirected;
        if (options.symbolic.timeLimitSeconds > 0)
          d.timeLimitSeconds = std::max(0.001, options.symbolic.timeLimitSeconds - since());
        say("directed search: up to " + std::to_string(d.maxWalks) +
            " walks through the rule set, from " + seconds(since()));
        DirectedSearchResult r = searchDirected(design, rules, d);
        out.directed = r;
        int none = kNone;
        if (r.counterexample && winner.compare_exchange_strong(none, kDirected)) {
          stopSymbolic->store(true);
          stopExplicit = true;
          out.directedSearch = directedVerification(rulesName, rules, r);
          say("directed search answered first: " +
              answerWords(Verdict::Counterexample, toString(r.counterexample->kind),
                          r.counterexample->trace.size()) +
              ", not shown to be shortest, after " + std::to_string(r.walks) +
              (r.walks == 1 ? " walk" : " walks") + " in " + seconds(since()) +
              "; stopping the other engines");
        } else if (!r.counterexample && !stopDirected.load()) {
          say("directed search found no counterexample in " + std::to_string(r.walks) +
              (r.walks == 1 ? " walk" : " walks") + " (" + seconds(since()) +
              "); that proves nothing, the other engines go on");
        }
      } catch (...) {
        directedFailure = std::current_exception();
      }
    });
  }
  const auto joinDirected = [&] {
    if (directedThread && directedThread->joinable()) directedThread->join();
  };

  SymbolicOptions symbolic = options.symbolic;
  symbolic.cancel = stopSymbolic.get();
  symbolic.relationRunning = &relationRunning;
  if (explicitThread) {
    while (since() < options.explicitHeadStartSeconds && !explicitDone.load() &&
           winner.load() == kNone && !interruptRequested())
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    // The head start comes out of the run's time limit, not on top of it.
    if (symbolic.timeLimitSeconds > 0)
      symbolic.timeLimitSeconds = std::max(0.001, symbolic.timeLimitSeconds - since());
  }
  const auto unstarted = [&] {
    SymbolicOutcome o;
    o.engine = options.engine == "pdr" ? "pdr" : "induction";
    o.limit = Limit::Interrupted;
    return o;
  };
  // Explicit search may have answered within its head start: then the symbolic engines never run.
  symbolicStarted = true;
  const bool symbolicRan = winner.load() != kExplicit;
  if (!symbolicRan) {
    out.symbolic = unstarted();
    say("the symbolic side did not start");
  } else {
    try {
      out.symbolic = verifySymbolically(
          design, options.circuit.empty() ? rulesName : options.circuit, options.engine, symbolic);
    } catch (...) {
      // A failure of the symbolic side (ABC that cannot run) after explicit search has answered
      // changes nothing; before, it is the run's.
      if (winner.load() != kExplicit && winner.load() != kDirected) {
        stopExplicit = true;
        stopDirected = true;
        if (explicitThread) explicitThread->join();
        joinDirected();
        throw;
      }
      out.symbolic = unstarted();
    }
  }
  symbolicEnded = since();
  const bool definite = out.symbolic.verdict != Verdict::Incomplete;
  int none = kNone;
  if (definite && winner.compare_exchange_strong(none, kSymbolic)) {
    stopExplicit = true;
    stopDirected = true;
    if (explicitThread)
      say(out.symbolic.engine + " answered first: " +
          answerWords(out.symbolic.verdict,
                      out.symbolic.violated.empty() ? "" : toString(out.symbolic.violated.front()),
                      out.symbolic.trace.size()) +
          " in " + seconds(since()) + "; stopping explicit search");
  } else if (symbolicRan && (winner.load() == kExplicit || winner.load() == kDirected)) {
    say("stopped " + out.symbolic.engine + " after " + seconds(since()));
  } else if (symbolicRan && explicitThread && !explicitDone.load()) {
    // Only a side that ran stops: when explicit search won within its head start, its thread
    // may still be ending (explicitDone is set last), and "did not start" has been said.
    say(out.symbolic.engine + " stopped without an answer" +
        (out.symbolic.limit != Limit::None ? " (" + std::string(limitName(out.symbolic.limit)) + ")"
                                           : std::string()) +
        "; explicit search goes on");
  }
  if (explicitThread) explicitThread->join();
  // Explicit search has stopped with no answer (or lost): the directed search's walks are
  // bounded, and it stops at the time limit.
  if (winner.load() != kNone) stopDirected = true;
  joinDirected();
  if (explicitFailure) std::rethrow_exception(explicitFailure);
  if (directedFailure) std::rethrow_exception(directedFailure);
  out.explicitAnswered = winner.load() == kExplicit;
  out.directedAnswered = winner.load() == kDirected;
  if (winner.load() == kSymbolic && out.explicitSearch)
    say("stopped explicit search after " + std::to_string(out.explicitSearch->stats.states) +
        " states");
  if (winner.load() != kNone) return out;

  // Neither answered: the symbolic side's limit, and where explicit search stopped.
  SymbolicOutcome& s = out.symbolic;
  std::string explicitWords;
  if (out.explicitSearch) {
    const SearchStats& st = out.explicitSearch->stats;
    explicitWords = "explicit search stopped by " +
                    (st.limit == Limit::Memory ? "its share of the memory limit (" +
                                                     mebibytes(search.maxMemoryBytes) + ")"
                                               : limitPhrase(st.limit)) +
                    " after " + std::to_string(st.states) + " states";
  } else if (!out.explicitSkipped.empty()) {
    explicitWords = "explicit search did not run: " + out.explicitSkipped;
  }
  if (out.directed)
    explicitWords += (explicitWords.empty() ? "" : "; ") + std::string("the directed search ") +
                     "found no counterexample in " + std::to_string(out.directed->walks) +
                     (out.directed->walks == 1 ? " walk" : " walks");
  if (!explicitWords.empty())
    s.reason = s.reason.empty() ? explicitWords : s.reason + "; " + explicitWords;
  // The limit is the one that ended the side that ran last: a symbolic engine that gave up
  // (limit engine) early, beside explicit search that ran to --time-limit, ended at the time.
  if (out.explicitSearch && explicitEnded > symbolicEnded &&
      out.explicitSearch->stats.limit != Limit::None)
    s.limit = out.explicitSearch->stats.limit;
  // The run ended when its last side did.
  s.seconds = since();
  return out;
}

}  // namespace cairn::verifier::symbolic
