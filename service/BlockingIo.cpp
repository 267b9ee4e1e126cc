#include "service/BlockingIo.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "geometry/InputError.h"
#include "verifier/Interrupt.h"

namespace cairn::service {
namespace {

// Each wait is this long at most, so that an interruption is noticed within it.
constexpr int kPollMs = 100;

void throwIfInterrupted(const std::string& path) {
  if (verifier::interruptRequested()) throw InterruptedWhileBlocked(path);
}

// Waits until `fd` is ready for `events` (or has hung up); false on a poll error.
bool waitFor(int fd, short events, const std::string& path) {
  for (;;) {
    throwIfInterrupted(path);
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, kPollMs);
    if (n > 0) return true;
    if (n < 0 && errno != EINTR) return false;
  }
}

}  // namespace

int openForWritingInterruptibly(const std::string& path, int extraFlags) {
  for (;;) {
    throwIfInterrupted(path);
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | extraFlags);
    if (fd >= 0) return fd;
    // ENXIO: a FIFO that no process has open for reading yet; it may come.
    if (errno != ENXIO && errno != EINTR) return -1;
    ::poll(nullptr, 0, kPollMs);
  }
}

int writeAllInterruptibly(int fd, const std::string& text, const std::string& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!waitFor(fd, POLLOUT, path)) return errno;
      continue;
    }
    return n == 0 ? EIO : errno;
  }
  return 0;
}

std::string readWholeFile(const std::string& path, const std::string& what,
                          std::uint64_t maxBytes) {
  const bool standardInput = path == "-";
  const std::string shown = standardInput ? "<stdin>" : path;
  // Standard input keeps its flags (its file description is shared with the shell); poll says
  // when a read will not block. Anything else is opened non-blocking, so that a FIFO with no
  // writer does not hold the open(2).
  const int fd =
      standardInput ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(shown, 0, 0, "cannot read " + what + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    bool own;
    ~Closer() {
      if (own) ::close(fd);
    }
  } closer{fd, !standardInput};
  std::string text;
  char buf[65536];
  for (;;) {
    // A FIFO that no writer has opened yet polls as not ready (not as hung up), so this waits
    // for one; a regular file is always ready.
    if (!waitFor(fd, POLLIN, shown))
      throw InputError(shown, 0, 0, "cannot read " + what + ": " + std::strerror(errno));
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      throw InputError(shown, 0, 0, "cannot read " + what + ": " + std::strerror(errno));
    }
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > maxBytes)
      throw InputError(
          shown, 0, 0,
          what + " is larger than the limit of " + std::to_string(maxBytes >> 20) + " MiB");
  }
  return text;
}

}  // namespace cairn::service
