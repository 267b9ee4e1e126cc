#pragma once
// Checks for the numbers a user types (command-line options, the Python module's arguments), so
// that each is finite and inside a documented range or refused (exit 2) with the option's name
// and a range printed readably. Both front ends check with these functions, so both say the
// same; the command line's CLI11 validators (tools/OptionChecks.h) wrap them.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace cairn::service {

// The message for `text` as a finite number in [lo, hi] (in (lo, hi] when openLow), or "" when
// it is accepted; the Python module checks its float arguments with it (as their repr: "inf",
// "nan").
std::string finiteNumberProblem(const std::string& text, double lo, double hi,
                                bool openLow = false);

// The longest time budget in seconds: 1 year.
inline constexpr double kMaxSeconds = 365.0 * 24 * 3600;

// The same for seconds(): [0, 1 year], or (0, 1 year] when positive.
std::string secondsProblem(const std::string& text, bool positive = false);

// "[lo, hi]" or "(lo, hi]" with readableNumber's numbers.
std::string rangeText(double lo, double hi, bool openLow);

// The largest --threads a search accepts (verify, sweep, and the Python module's `threads`): more
// threads than this only cost memory. A team that the system cannot start in full is an error
// (verifier/ThreadTeam.h), never a hang.
inline constexpr unsigned kMaxThreads = 256;

// Every integer option is a whole number in a documented range: its text is decimal digits only
// (no sign, so no negative count can wrap around to a huge one; no base prefix, no exponent) and
// its value in [lo, hi]. The message for `text`, or "" when it is accepted: "expected 1 to 1000,
// not -1", or "expected a whole number from 1 to 1000, not '2.5'". The Python module checks its
// integer arguments with the same function, so that both say the same.
std::string wholeNumberProblem(const std::string& text, std::uint64_t lo, std::uint64_t hi);

// The value of a text that wholeNumberProblem accepts, or an InputError of `option` with its
// message.
std::uint64_t parseWholeNumber(const std::string& option, const std::string& text, std::uint64_t lo,
                               std::uint64_t hi);

// The largest --max-ticks of simulate and fig7: far beyond any run's derived bound, and far from
// overflowing a tick counter.
inline constexpr std::uint64_t kMaxTicks = 1'000'000'000'000;

// The largest plan --robots (and the Python module's `robots` of plan and simulate).
inline constexpr std::uint64_t kMaxPlanRobots = 10000;

// The largest value of an option of type T (the upper end of ranges that only the type bounds).
template <typename T>
constexpr std::uint64_t maxOf() {
  return static_cast<std::uint64_t>(std::numeric_limits<T>::max());
}

// "1e+06" rather than "1000000.000000": numbers in messages as a person writes them.
std::string readableNumber(double v);

// The comma-separated parts of a list option, empty parts included ("4,,6," has four).
std::vector<std::string> splitList(const std::string& text);

// An integer checked after parsing: an InputError of `option` with wholeNumberProblem's message
// ("expected 1 to 1000, not 0") unless lo <= value <= hi.
void checkRange(const std::string& option, long long value, long long lo, long long hi);

// A size in bytes: "" -> 0 (no limit); "123", "64K", "1.5G", "512MB", "2GiB" (powers of 1024).
// Anything else is an InputError of `option`.
std::uint64_t parseByteSize(const std::string& option, const std::string& text);

}  // namespace cairn::service
