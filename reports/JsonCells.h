#pragma once
// Cells in JSON as SPEC §4 writes them: [x, y], marker-relative, and lists of them.

#include <nlohmann/json.hpp>
#include <vector>

#include "geometry/Cell.h"

namespace cairn::reports {

inline nlohmann::json cellJson(geometry::Cell c) { return nlohmann::json::array({c.x, c.y}); }

inline nlohmann::json cellsJson(const std::vector<geometry::Cell>& cells) {
  nlohmann::json a = nlohmann::json::array();
  for (geometry::Cell c : cells) a.push_back(cellJson(c));
  return a;
}

}  // namespace cairn::reports
