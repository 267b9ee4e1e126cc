#pragma once
// How much memory a search may use, measured the way the operating system counts it. The engines
// account for their own arenas, but a limit a user sets (--max-memory) is a bound on the
// process: binary, libraries, every vector. So the engines also compare the resident set size
// with the limit at their allocation points and stop cleanly (Limit::Memory) before it is
// crossed, rather than being killed by the OOM killer or failing in an allocation.

#include <cstdint>

namespace cairn::verifier {

// Resident set size of this process in bytes (/proc/self/statm); 0 where it cannot be read.
std::uint64_t residentBytes();

// The memory this process can have: the least of physical memory, the cgroup's memory.max and
// the address-space and data limits (ulimit -v, ulimit -d); 0 when none can be read.
std::uint64_t availableMemoryBytes();

// The share of availableMemoryBytes() a search uses when no --max-memory is given.
inline constexpr double kDefaultMemoryShare = 0.8;

// kDefaultMemoryShare of availableMemoryBytes() (0, "no limit", when that is unknown).
std::uint64_t defaultMemoryLimit();

// True when the process's resident set has reached `limitBytes` (never for a limit of 0).
// Reads /proc, a few microseconds: callers check every few hundred allocations, not every one.
bool residentAtLeast(std::uint64_t limitBytes);

}  // namespace cairn::verifier
