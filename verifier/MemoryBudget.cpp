#include "verifier/MemoryBudget.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

namespace cairn::verifier {

std::uint64_t residentBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long long size = 0, resident = 0;
  const int n = std::fscanf(f, "%llu %llu", &size, &resident);
  std::fclose(f);
  if (n != 2) return 0;
  return static_cast<std::uint64_t>(resident) * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

namespace {

std::uint64_t cgroupLimit() {
  // cgroup v2 first, then v1; "max" (or a huge v1 value) means none.
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream f(path);
    std::string text;
    if (!(f >> text) || text == "max") continue;
    try {
      const unsigned long long v = std::stoull(text);
      if (v > 0 && v < (1ull << 60)) return v;
    } catch (const std::exception&) {
    }
  }
  return 0;
}

std::uint64_t rlimitOf(int resource) {
  struct rlimit r {};
  if (::getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0;
  return static_cast<std::uint64_t>(r.rlim_cur);
}

}  // namespace

std::uint64_t availableMemoryBytes() {
  std::uint64_t best = 0;
  const auto consider = [&](std::uint64_t v) {
    if (v != 0) best = best == 0 ? v : std::min(best, v);
  };
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) consider(static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page));
  consider(cgroupLimit());
  // An address-space limit counts reserved, untouched memory too (thread stacks, malloc arenas,
  // the explorer's slabs): leave half of it for those.
  if (const std::uint64_t as = rlimitOf(RLIMIT_AS)) consider(as / 2);
  consider(rlimitOf(RLIMIT_DATA));
  return best;
}

std::uint64_t defaultMemoryLimit() {
  return static_cast<std::uint64_t>(static_cast<double>(availableMemoryBytes()) * kDefaultMemoryShare);
}

bool residentAtLeast(std::uint64_t limitBytes) {
  return limitBytes != 0 && residentBytes() >= limitBytes;
}

}  // namespace cairn::verifier
