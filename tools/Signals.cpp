#include "tools/Signals.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

#include "tools/OutputFile.h"
#include "verifier/ChildProcesses.h"
#include "verifier/Interrupt.h"

namespace cairn::tools {
namespace {

std::atomic<int> received{0};

void say(const char* text) {
  // write(2) is async-signal-safe; iostreams are not.
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

void onSignal(int) {
  if (received.fetch_add(1) == 0) {
    verifier::requestInterrupt();
    say("\ncairn: interrupted; stopping at the next safe point (interrupt again to stop at once)\n");
    return;
  }
  removePendingTemporaryFile();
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
