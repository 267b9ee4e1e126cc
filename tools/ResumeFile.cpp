#include "tools/ResumeFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "geometry/InputError.h"

namespace cairn::tools {
namespace {

std::string kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string readResumeFile(const std::string& path, const std::string& what) {
  if (path.empty()) throw InputError("(empty file name)", 0, 0, "expected " + what + " file");
  const auto refuse = [&](const std::string& why) {
    return InputError(path, 0, 0,
                      why + ", not " + what + " (expected the regular file cairn wrote)");
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, 0, 0, "cannot read " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw refuse("is " + kindOf(st.st_mode));
  // O_NONBLOCK: should the path have become a FIFO since, the open does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, 0, "cannot read " + what + ": " + std::strerror(errno));
  std::string bytes;
  try {
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) throw refuse("is " + kindOf(st.st_mode));
    bytes.reserve(static_cast<std::size_t>(st.st_size));
    char buffer[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(path, 0, 0, "cannot read " + what + ": " + std::strerror(errno));
      if (n == 0) break;
      bytes.append(buffer, static_cast<std::size_t>(n));
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  if (bytes.empty()) throw refuse("is empty");
  return bytes;
}

}  // namespace cairn::tools
