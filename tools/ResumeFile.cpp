#include "tools/ResumeFile.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "geometry/InputError.h"
#include "service/BlockingIo.h"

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
  // Read as every other input file is: should the path have become a FIFO since, the read
  // waits for it interruptibly rather than blocking past a signal.
  // ("./-": readWholeFile reads "-" as standard input, and this is a file of that name.)
  const std::string bytes = service::readWholeFile(path == "-" ? "./-" : path, what,
                                          std::numeric_limits<std::uint64_t>::max());
  if (bytes.empty()) throw refuse("is empty");
  return bytes;
}

}  // namespace cairn::tools
