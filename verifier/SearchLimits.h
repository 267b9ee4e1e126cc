#pragma once
// What every explicit search of cairn shares: the limits it honours (states, memory, time, an
// interruption) and the progress it reports. The rule-level layered search (verifier/
// LayeredSearch.h), the robot-level interleaving search (planner/InterleavingSearch.h), the
// partial order (planner/PartialOrder.h) and the exact schedule search (planner/
// ConstructionOrder.h) take their options as a SearchLimits, so that one --max-states,
// --max-memory, --time-limit and SIGINT mean the same to all of them and one progress printer
// serves them all.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "verifier/Interrupt.h"

namespace cairn::verifier {

// Interrupted: verifier/Interrupt.h was requested (a signal), not a budget. Engine: a symbolic
// engine ran to its own end without an answer (induction's surviving template clauses allow a
// bad state, ABC's PDR gave up), with every budget left: the limit is the method, and another
// --engine or a longer --time-limit may answer.
enum class Limit { None, States, Memory, Time, Interrupted, Engine };

// Each limit's option (without "--"; the one to change for another answer) and its SPEC §4.1
// JSON name, indexed by the enum.
inline constexpr std::array<std::array<std::string_view, 2>, 6> kLimitNames{{
    {"", ""},
    {"max-states", "states"},
    {"max-memory", "memory"},
    {"time-limit", "time"},
    {"interrupted", "interrupted"},
    {"engine", "engine"},
}};

// "max-states", "max-memory", "time-limit", "engine" (the option that was hit or that chose
// the engine), "interrupted"; "" for None.
constexpr std::string_view toString(Limit l) { return kLimitNames[static_cast<std::size_t>(l)][0]; }

// SPEC §4.1's JSON `limit`: "states", "memory", "time", "interrupted", "engine"; "" for None.
constexpr std::string_view limitName(Limit l) { return kLimitNames[static_cast<std::size_t>(l)][1]; }

// What stopped a search, for a sentence "stopped by ...": "--max-states", "an interruption
// (SIGINT/SIGTERM)" or "the engine's method (it ended without an answer)".
inline std::string limitPhrase(Limit l) {
  if (l == Limit::Interrupted) return "an interruption (SIGINT/SIGTERM)";
  if (l == Limit::Engine) return "the engine's method (it ended without an answer)";
  return "--" + std::string(toString(l));
}

// One progress report, whichever search sends it.
struct SearchProgress {
  std::size_t layer = 0;     // the layer (BFS depth, schedule round) being expanded
  std::uint64_t states = 0;  // the search's own count of the states done so far
  double seconds = 0;        // since the search started
  std::uint64_t memoryBytes = 0;  // the search's own memory; 0 when it does not count it
  // The distinct projections of each layer completed so far, where the search keeps them (the
  // layered search does; verifier/SearchEstimate.h extrapolates them).
  std::vector<std::uint64_t> layerStates;
};

struct SearchLimits {
  // 0: no limit. Each search says what it counts: distinct projections (rule level), distinct
  // states (robot level, partial order), generated states (schedule).
  std::uint64_t maxStates = 0;
  std::uint64_t maxMemoryBytes = 0;  // 0: no limit
  double timeLimitSeconds = 0;       // 0: no limit
  // An interruption (verifier/Interrupt.h) is the fourth limit: it is process-wide, so it has no
  // field; every search polls it where it polls the clock (clock() below).
  // A request that concerns this search alone (another engine of a portfolio answered first):
  // polled with the clock and reported as Interrupted, which the requester knows to discard.
  // Not owned; null: none.
  const std::atomic<bool>* cancel = nullptr;
  // Asked where the clock is polled (verifier/search/LimitGuard.h): while it answers true, the
  // polling thread waits there, so that its core is another engine's (a portfolio gives it to
  // an engine that can prove what this search cannot finish). The other limits still end the
  // wait. Empty: never. Called from the search's threads.
  std::function<bool()> pause;

  // Called from a search thread at most every progressInterval seconds once the search has run
  // for progressDelay seconds.
  std::function<void(const SearchProgress&)> progress;
  double progressDelay = 1.0;
  double progressInterval = 0.5;

  // The limit of the clock at `seconds` into the search: Interrupted when an interruption was
  // requested, Time past the time limit, else None.
  Limit clock(double seconds) const {
    if (interruptRequested() || cancelled()) return Limit::Interrupted;
    if (timeLimitSeconds > 0 && seconds >= timeLimitSeconds) return Limit::Time;
    return Limit::None;
  }
  bool cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  bool overStates(std::uint64_t states) const { return maxStates != 0 && states > maxStates; }
};

// Paces the progress calls of one search as SearchLimits says (not thread-safe: one thread
// reports).
class ProgressPacer {
 public:
  explicit ProgressPacer(const SearchLimits& limits) : limits_(limits) {}
  // Calls limits.progress(report()) when one is due at `seconds`.
  template <class Report>
  void maybe(double seconds, Report&& report) {
    if (!limits_.progress || seconds < limits_.progressDelay ||
        seconds - last_ < limits_.progressInterval)
      return;
    last_ = seconds;
    limits_.progress(report());
  }

 private:
  const SearchLimits& limits_;
  double last_ = -1e300;
};

}  // namespace cairn::verifier
