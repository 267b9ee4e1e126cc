#include "service/OutputFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "geometry/InputError.h"
#include "service/BlockingIo.h"

namespace cairn::service {
namespace {

// The temporary file being written; read by removePendingTemporaryFile from a signal handler,
// hence a fixed buffer and an atomic flag rather than a std::string.
char pendingPath[PATH_MAX + 64];
std::atomic<bool> pending{false};

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw InputError(path, 0, 0, "cannot write: " + why);
}

std::string errnoText(int e) { return std::strerror(e); }

std::string parentOf(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string parent = p.parent_path().string();
  return parent.empty() ? "." : parent;
}

// Where a write to `path` lands: the path itself, or the final target of a symbolic link.
std::string resolveLinks(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
  char* real = ::realpath(path.c_str(), nullptr);
  if (real != nullptr) {
    std::string r(real);
    std::free(real);
    return r;
  }
  // A dangling link: its target does not exist yet; write the target it names.
  std::string target(PATH_MAX, '\0');
  const ssize_t n = ::readlink(path.c_str(), target.data(), target.size());
  if (n <= 0) fail(path, "cannot read the symbolic link: " + errnoText(errno));
  target.resize(static_cast<std::size_t>(n));
  if (!target.empty() && target.front() != '/') target = parentOf(path) + "/" + target;
  return target;
}

void checkDirectoryWritable(const std::string& path, const std::string& dir,
                            const std::string& option) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0)
    throw InputError(option, 0, 0, "cannot write " + path + ": the directory " + dir + " does not exist");
  if (!S_ISDIR(st.st_mode))
    throw InputError(option, 0, 0, "cannot write " + path + ": " + dir + " is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(option, 0, 0,
                     "cannot write " + path + ": the directory " + dir + " is not writable");
}

void writeAll(int fd, const std::string& text, const std::string& path) {
  if (const int e = writeAllInterruptibly(fd, text, path); e != 0) {
    ::close(fd);
    fail(path, errnoText(e));
  }
}

void writeDirectly(const std::string& path, const std::string& text, bool truncate) {
  // A FIFO waits here for its reader, interruptibly.
  const int fd = openForWritingInterruptibly(path, truncate ? O_TRUNC : 0);
  if (fd < 0) fail(path, errnoText(errno));
  writeAll(fd, text, path);
  if (::close(fd) != 0) fail(path, errnoText(errno));
}

void writeReplacing(const std::string& path, const std::string& text, mode_t mode) {
  const std::string dir = parentOf(path);
  std::string tmpl = dir + "/." + std::filesystem::path(path).filename().string() + ".cairn-XXXXXX";
  if (tmpl.size() >= PATH_MAX) fail(path, "the path is too long");
  std::memcpy(pendingPath, tmpl.c_str(), tmpl.size() + 1);
  const int fd = ::mkstemp(pendingPath);
  if (fd < 0) fail(path, errnoText(errno));
  pending.store(true);
  const std::string tmp(pendingPath);
  auto cleanup = [&] {
    pending.store(false);
    ::unlink(tmp.c_str());
  };
  try {
    writeAll(fd, text, path);
  } catch (...) {
    cleanup();
    throw;
  }
  // mkstemp creates 0600; a new output gets the usual 0666 less the umask, a replaced file its
  // old permissions.
  ::fchmod(fd, mode);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int e = errno;
    cleanup();
    fail(path, errnoText(e));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    cleanup();
    fail(path, errnoText(e));
  }
  pending.store(false);
  // The rename is durable once the directory is synced.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

mode_t newFileMode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

}  // namespace

void checkOutputPath(const std::string& path, const std::string& option) {
  if (path.empty()) throw InputError(option, 0, 0, "expected a file path, got an empty one");
  const std::string target = resolveLinks(path);
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      throw InputError(option, 0, 0, "cannot write " + path + ": it is a directory");
    if (::access(target.c_str(), W_OK) != 0)
      throw InputError(option, 0, 0, "cannot write " + path + ": permission denied");
    if (!S_ISREG(st.st_mode) || st.st_nlink > 1) return;  // written in place
  }
  checkDirectoryWritable(path, parentOf(target), option);
}

void checkOutputDirectory(const std::string& path, const std::string& option) {
  if (path.empty()) throw InputError(option, 0, 0, "expected a directory, got an empty path");
  std::filesystem::path p(path);
  // The nearest existing ancestor decides: it must be a writable directory.
  while (true) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode))
        throw InputError(option, 0, 0, path + ": " + p.string() + " is not a directory");
      if (::access(p.c_str(), W_OK | X_OK) != 0)
        throw InputError(option, 0, 0, path + ": " + p.string() + " is not writable");
      return;
    }
    if (!p.has_parent_path() || p.parent_path() == p) return;
    p = p.parent_path();
  }
}

void makeOutputDirectory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw InputError(path, 0, 0, "cannot create the directory: " + ec.message());
}

void writeOutputFile(const std::string& path, const std::string& text) {
  if (path.empty()) throw InputError("-o", 0, 0, "expected a file path, got an empty one");
  const std::string target = resolveLinks(path);
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) {
    if (errno != ENOENT) fail(path, errnoText(errno));
    writeReplacing(target, text, newFileMode());
    return;
  }
  if (S_ISDIR(st.st_mode)) fail(path, "it is a directory");
  if (!S_ISREG(st.st_mode)) {
    // A device, FIFO or socket is a destination, not a file to replace.
    writeDirectly(target, text, false);
    return;
  }
  if (st.st_nlink > 1) {
    writeDirectly(target, text, true);
    return;
  }
  writeReplacing(target, text, st.st_mode & 07777);
}

void removePendingTemporaryFile() noexcept {
  if (pending.exchange(false)) ::unlink(pendingPath);
}

}  // namespace cairn::service
