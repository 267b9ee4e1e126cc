#pragma once
// A process-wide request to stop early (SIGINT/SIGTERM in the CLI, KeyboardInterrupt in a
// binding). Long loops poll it at their safe points — a layer boundary, between two designs, a
// simulation tick — and end as `incomplete` with Limit::Interrupted, so a user who stops a run
// still gets how far it got. Nothing here installs a handler: only tools/ knows about signals.

#include <atomic>

namespace cairn::verifier {

// Set from a signal handler (lock-free, so async-signal-safe); never cleared by the engines.
inline std::atomic<bool>& interruptFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline bool interruptRequested() { return interruptFlag().load(std::memory_order_relaxed); }

inline void requestInterrupt() { interruptFlag().store(true, std::memory_order_relaxed); }

}  // namespace cairn::verifier
