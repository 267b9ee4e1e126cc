#include "verifier/ChildProcesses.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <stdexcept>

namespace cairn::verifier {
namespace {

// Read from a signal handler: fixed buffers and lock-free atomics, no allocation.
struct Slot {
  std::atomic<bool> used{false};
  std::atomic<pid_t> pid{0};
  std::atomic<bool> hasPath{false};
  char path[4096]{};
};

Slot slots[ChildRegistration::kMaxChildren];

}  // namespace

ChildRegistration::ChildRegistration(const char* scratchPath) : slot_(-1) {
  for (int i = 0; i < kMaxChildren; ++i) {
    bool expected = false;
    if (slots[i].used.compare_exchange_strong(expected, true)) {
      slot_ = i;
      break;
    }
  }
  if (slot_ < 0) throw std::runtime_error("too many child processes at once");
  Slot& s = slots[slot_];
  s.pid = 0;
  if (scratchPath != nullptr) {
    std::strncpy(s.path, scratchPath, sizeof s.path - 1);
    s.path[sizeof s.path - 1] = '\0';
    s.hasPath = true;
  }
}

ChildRegistration::~ChildRegistration() {
  Slot& s = slots[slot_];
  s.hasPath = false;
  s.pid = 0;
  s.used = false;
}

void ChildRegistration::setPid(pid_t pid) noexcept { slots[slot_].pid = pid; }

void endChildProcesses() noexcept {
  for (Slot& s : slots) {
    if (!s.used.load()) continue;
    if (const pid_t pid = s.pid.load(); pid > 0) ::kill(pid, SIGKILL);
    if (s.hasPath.exchange(false)) ::unlink(s.path);
  }
}

}  // namespace cairn::verifier
