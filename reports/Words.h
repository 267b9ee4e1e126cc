#pragma once
// Counted nouns for the text reports, so that no line says "1 frames": "1 state", "2 states".

#include <cstdint>
#include <string>

namespace cairn::reports {

inline std::string plural(std::uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace cairn::reports
