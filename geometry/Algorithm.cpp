#include "geometry/Algorithm.h"

namespace cairn::geometry {

std::string_view toString(Algorithm a) {
  switch (a) {
    case Algorithm::A1A: return "1A";
    case Algorithm::A1B: return "1B";
    case Algorithm::A1C: return "1C";
    case Algorithm::A2: return "2";
  }
  return "?";
}

std::optional<Algorithm> parseAlgorithm(std::string_view s) {
  for (Algorithm a : {Algorithm::A1A, Algorithm::A1B, Algorithm::A1C, Algorithm::A2})
    if (toString(a) == s) return a;
  return std::nullopt;
}

}  // namespace cairn::geometry
