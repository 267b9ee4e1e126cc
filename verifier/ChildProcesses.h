#pragma once
// Child processes that cairn runs (ABC's PDR) and the scratch files they read, registered so that
// nothing outlives cairn: a second SIGINT/SIGTERM ends cairn at once (tools/Signals.h), and its
// handler calls endChildProcesses() first. The engines themselves stop a child at the first
// signal, when they see verifier/Interrupt.h's flag at their next poll.

#include <sys/types.h>

namespace cairn::verifier {

// One registered child and its scratch file, unregistered on destruction (which neither kills
// nor removes anything: the owner has waited for the child and removed the file by then).
// At most kMaxChildren at a time; the constructor throws std::runtime_error past that.
class ChildRegistration {
 public:
  static constexpr int kMaxChildren = 8;
  // \pre path is null or shorter than 4096 bytes
  explicit ChildRegistration(const char* scratchPath);
  ~ChildRegistration();
  ChildRegistration(const ChildRegistration&) = delete;
  ChildRegistration& operator=(const ChildRegistration&) = delete;

  // The child, once it runs; 0 again after it was waited for.
  void setPid(pid_t pid) noexcept;

 private:
  int slot_;
};

// Async-signal-safe: SIGKILL to every registered child, and unlink of every registered file.
void endChildProcesses() noexcept;

}  // namespace cairn::verifier
