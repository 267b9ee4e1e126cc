#pragma once
// The CLI11 validators of the numeric command-line options, shared by every command so that each
// number a user types is finite and inside a documented range or refused (exit 2) with the
// option's name and a range printed readably. CLI11's own Range lets NaN through (every
// comparison with NaN is false) and prints a double's limits with hundreds of digits, hence
// these. The checks themselves are the service layer's (service/NumberChecks.h), which the
// Python module calls too.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "service/NumberChecks.h"

namespace cairn::tools {

using namespace cairn::service;

// A finite number in [lo, hi] (in (lo, hi] when openLow).
CLI::Validator finiteNumber(double lo, double hi, bool openLow = false);

// A probability: a finite number in [0, 1].
CLI::Validator probability();

// The CLI11 validator of wholeNumberProblem, for every integer option of every command.
CLI::Validator wholeNumber(std::uint64_t lo, std::uint64_t hi);

// A net under the per-option ranges: every integer option of `app`'s subcommands that has no
// wholeNumber check gets one for its type's range, so that no command takes "-1" for a count.
void guardIntegerOptions(CLI::App& app);

// A time budget in seconds: finite, in [0, 1 year] (0: no limit) or (0, 1 year] when positive.
CLI::Validator seconds(bool positive = false);

}  // namespace cairn::tools
