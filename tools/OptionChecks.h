#pragma once
// Checks for numeric command-line options, shared by every command so that each number a user
// types is finite and inside a documented range or refused (exit 2) with the option's name and a
// range printed readably. CLI11's own Range lets NaN through (every comparison with NaN is false)
// and prints a double's limits with hundreds of digits, hence these.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace cairn::tools {

// A finite number in [lo, hi] (in (lo, hi] when openLow).
CLI::Validator finiteNumber(double lo, double hi, bool openLow = false);

// A probability: a finite number in [0, 1].
CLI::Validator probability();

// The largest --threads a search accepts: more threads than this only cost memory.
inline constexpr unsigned kMaxThreads = 256;

// A time budget in seconds: finite, in [0, 1 year] (0: no limit) or (0, 1 year] when positive.
CLI::Validator seconds(bool positive = false);

// "1e+06" rather than "1000000.000000": numbers in messages as a person writes them.
std::string readableNumber(double v);

// The comma-separated parts of a list option, empty parts included ("4,,6," has four).
std::vector<std::string> splitList(const std::string& text);

// An integer option checked after parsing: an InputError of `option` ("expected 1 to 1000, not
// 0") unless lo <= value <= hi.
void checkRange(const std::string& option, long long value, long long lo, long long hi);

// A size in bytes: "" -> 0 (no limit); "123", "64K", "1.5G", "512MB", "2GiB" (powers of 1024).
// Anything else is an InputError of `option`.
std::uint64_t parseByteSize(const std::string& option, const std::string& text);

}  // namespace cairn::tools
