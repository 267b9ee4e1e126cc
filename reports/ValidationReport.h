#pragma once
// Rendering a design-validation result (geometry::ValidationReport) for people and for tools.

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/ShapeMap.h"
#include "geometry/Validation.h"

namespace cairn::reports {

// SPEC §4's validate document: valid, cells, problems, warnings; plus file, name, robot_width,
// and narrowest_width on narrow-concavity problems.
nlohmann::json validationJson(const std::string& file, const geometry::ShapeMap& shape,
                              const geometry::ValidationReport& report);

// The letter that marks the i-th problem (warnings continue after the problems) in pictures and
// lists: a, b, ..., z, then '*'. Text and HTML reports share it so their letters agree.
char problemLetter(std::size_t i);

// A summary line, the design drawn as a grid with each problem's cells marked by its letter, then
// the problems and warnings. Designs too large to draw (over kMaxDrawnWidth x kMaxDrawnHeight)
// are summarised without the picture.
inline constexpr int kMaxDrawnWidth = 120;
inline constexpr int kMaxDrawnHeight = 80;
std::string validationText(const std::string& file, const geometry::ShapeMap& shape,
                           const geometry::ValidationReport& report);

}  // namespace cairn::reports
