#include "tools/Signals.h"

#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>

#include "service/OutputFile.h"
#include "verifier/ChildProcesses.h"
#include "verifier/Interrupt.h"

namespace cairn::tools {
namespace {

// When the first signal arrived (CLOCK_MONOTONIC, ns); 0 before it. A lock-free atomic, so the
// handler may read and write it.
std::atomic<long long> firstSignalNs{0};
static_assert(std::atomic<long long>::is_always_lock_free);

long long monotonicNs() {
  // clock_gettime is async-signal-safe (POSIX.1-2008).
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<long long>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

void say(const char* text) {
  // write(2) is async-signal-safe; iostreams are not.
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

void onSignal(int) {
  // Never 0, so that 0 keeps meaning "no signal yet".
  const long long now = std::max(monotonicNs(), 1LL);
  long long first = 0;
  if (firstSignalNs.compare_exchange_strong(first, now)) {
    verifier::requestInterrupt();
    say("\ncairn: interrupted; stopping at the next safe point (interrupt again to stop at once)\n");
    return;
  }
  // The echo of the first signal (timeout's second kill, the process group's copy): one request.
  if (now - first < kSignalRepeatWindowNs) return;
  service::removePendingTemporaryFile();
  verifier::endChildProcesses();
  say("cairn: interrupted again; stopped at once, no result\n");
  ::_exit(3);
}

}  // namespace

void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace cairn::tools
