#pragma once
// Opening, reading and writing files that may block for ever — a FIFO with no reader or writer, a
// terminal, a slow device, standard input — without ever ignoring SIGINT/SIGTERM. The signal
// handler (tools/Signals.h) only sets the interrupt flag and restarts the interrupted call, so a
// plain blocking open(2) or read(2) would never return; here every wait is a poll(2) of at most
// a tenth of a second that rechecks verifier::interruptRequested() and ends with
// InterruptedWhileBlocked, which the command line turns into exit 3 with "limit": "interrupted".
//
// Standard output and error are not waited for here: what goes there is the answer itself (or
// the report of the stop), and a reader that stalls it is stopped by a signal sent again after
// cairn said it is stopping (tools/Signals.h), which ends the process at once.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace cairn::service {

// Thrown when an interruption arrives while a file is being waited for; `what()` names the file.
class InterruptedWhileBlocked : public std::runtime_error {
 public:
  explicit InterruptedWhileBlocked(const std::string& path)
      : std::runtime_error("interrupted while waiting for " + path), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Opens `path` for writing (O_WRONLY | extraFlags), waiting for a reader when it is a FIFO.
// Returns a non-blocking descriptor (write it with writeAllInterruptibly); -1 with errno set when
// the open fails for another reason.
int openForWritingInterruptibly(const std::string& path, int extraFlags);

// Writes all of `text` to `fd`, waiting while a pipe is full. Returns 0, or the errno of the
// failed write.
int writeAllInterruptibly(int fd, const std::string& text, const std::string& path);

// The whole content of `path` ("-": standard input, shown as <stdin>), at most maxBytes (more is
// an InputError of the file saying so). A file that cannot be opened is an InputError naming
// `what` ("cannot read the certificate: No such file or directory").
std::string readWholeFile(const std::string& path, const std::string& what, std::uint64_t maxBytes);

}  // namespace cairn::service
