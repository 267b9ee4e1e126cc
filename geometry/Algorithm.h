#pragma once
// The paper's four construction algorithms (Section IV). Geometry needs their names because the
// marker rules of SPEC §2 depend on which one will build the design.

#include <optional>
#include <string_view>

namespace cairn::geometry {

enum class Algorithm { A1A, A1B, A1C, A2 };

// "1A", "1B", "1C", "2"
std::string_view toString(Algorithm a);
std::optional<Algorithm> parseAlgorithm(std::string_view s);

}  // namespace cairn::geometry
