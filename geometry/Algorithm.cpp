#include "geometry/Algorithm.h"

#include "geometry/EnumNames.h"

namespace cairn::geometry {

namespace {
constexpr EnumNames<Algorithm, 4> kNames({"1A", "1B", "1C", "2"});
}  // namespace

std::string_view toString(Algorithm a) { return kNames[a]; }

std::optional<Algorithm> parseAlgorithm(std::string_view s) { return kNames.parse(s); }

}  // namespace cairn::geometry
