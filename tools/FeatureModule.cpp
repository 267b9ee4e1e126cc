#include "tools/FeatureModule.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <string_view>

namespace cairn::tools {
namespace {

// The running binary's own folder, symbolic links resolved: where a build or an install put it,
// whatever argv[0] or the working directory say.
std::string binaryDirectory() {
  char buffer[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (n <= 0) return {};
  const std::string_view path(buffer, static_cast<std::size_t>(n));
  const std::size_t slash = path.rfind('/');
  return slash == std::string_view::npos ? std::string() : std::string(path.substr(0, slash));
}

std::string lastError() {
  const char* e = ::dlerror();
  return e ? e : "unknown error";
}

void* open(const std::string& path, bool global, std::string& why) {
  if (::access(path.c_str(), F_OK) != 0) {
    why = path + " (no such file)";
    return nullptr;
  }
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
  if (!handle) why = path + " (" + lastError() + ")";
  return handle;
}

void* entryOf(void* handle, const std::string& feature, const std::string& path,
              const char* entry) {
  ::dlerror();
  void* symbol = ::dlsym(handle, entry);
  if (!symbol)
    throw ModuleUnavailable("the module for " + feature + ", " + path + ", has no entry point " +
                            entry + " (" + lastError() + "); reinstall or rebuild cairn");
  return symbol;
}

}  // namespace

std::vector<std::string> moduleDirectories() {
  const std::string dir = binaryDirectory();
  if (dir.empty()) return {};
  return {dir, dir + "/" CAIRN_MODULE_DIR};
}

void* openModuleEntry(const std::string& feature, const std::string& fileName, const char* entry,
                      bool global) {
  std::string tried;
  for (const std::string& dir : moduleDirectories()) {
    const std::string path = dir + "/" + fileName;
    std::string why;
    if (void* handle = open(path, global, why)) return entryOf(handle, feature, path, entry);
    tried += (tried.empty() ? "" : ", ") + why;
  }
  if (tried.empty()) tried = "the binary's own location is unknown (/proc/self/exe)";
  throw ModuleUnavailable(feature + " needs cairn's module " + fileName +
                          ", which could not be loaded: tried " + tried +
                          "; reinstall cairn (cmake --install) or rebuild it");
}

void* openModuleEntryAt(const std::string& feature, const std::string& path, const char* entry,
                        bool global) {
  std::string why;
  void* handle = open(path, global, why);
  if (!handle)
    throw ModuleUnavailable(feature + " needs cairn's module, which could not be loaded: " + why);
  return entryOf(handle, feature, path, entry);
}

}  // namespace cairn::tools
