#pragma once
// The one limit guard of the explicit searches: the clock, the interruption (a signal or the
// options' cancel flag), the memory check with the one margin (verifier/search/MemoryMargin.h)
// and the pacing of progress reports, all as SearchLimits (verifier/SearchLimits.h) states them.
// A driver keeps one guard per run and asks it at its own safe points; what it does on a limit
// (finish the layer, agree with other ranks) stays the driver's.
//
// Thread safety: elapsed(), clock(), memoryNear() and overStates() may be called from any thread
// at once (clock() may wait, SearchLimits::pause); progress() from one thread at a time (the
// thread that reports).

#include <chrono>
#include <cstdint>
#include <thread>

#include "verifier/SearchLimits.h"
#include "verifier/search/MemoryMargin.h"

namespace cairn::verifier::search {

class LimitGuard {
 public:
  // `limits` must outlive the guard. The clock starts now (and again at restart()).
  explicit LimitGuard(const SearchLimits& limits)
      : limits_(limits), start_(Clock::now()), pacer_(limits) {}

  void restart() { start_ = Clock::now(); }
  // Seconds since the start.
  double elapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }
  // Interrupted (a signal, or the cancel flag), Time (past --time-limit) or None; first waits
  // while the options' pause asks it to (polling the clock every few milliseconds).
  Limit clock() const {
    if (limits_.pause)
      while (limits_.pause()) {
        if (const Limit l = limits_.clock(elapsed()); l != Limit::None) return l;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    return limits_.clock(elapsed());
  }
  // Whether `states` exceed --max-states.
  bool overStates(std::uint64_t states) const { return limits_.overStates(states); }
  // Whether the resident set, with `headroomBytes` more about to be allocated, has reached
  // --max-memory less the margin; never without a limit.
  bool memoryNear(std::uint64_t headroomBytes = 0) const {
    return nearMemoryLimit(limits_.maxMemoryBytes, headroomBytes);
  }
  // Calls the progress callback with report() when one is due (after progressDelay seconds,
  // then every progressInterval seconds); report is not evaluated otherwise.
  template <class Report>
  void progress(Report&& report) {
    if (!limits_.progress) return;
    pacer_.maybe(elapsed(), static_cast<Report&&>(report));
  }
  // progress() at a time the caller already read from elapsed().
  template <class Report>
  void progressAt(double seconds, Report&& report) {
    pacer_.maybe(seconds, static_cast<Report&&>(report));
  }

 private:
  using Clock = std::chrono::steady_clock;
  const SearchLimits& limits_;
  Clock::time_point start_;
  ProgressPacer pacer_;
};

}  // namespace cairn::verifier::search
