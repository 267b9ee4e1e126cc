#pragma once
// Design validity (SPEC §2): whether a robot team could build this design at all.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "geometry/Algorithm.h"
#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"

namespace cairn::geometry {

// One failure (or warning) of SPEC §2. `kind` is one of: empty, disconnected, hole,
// narrow-concavity, marker-edge, marker-interior. `cells` are marker-relative and sorted
// row-major; `message` says where and what to change, in words a designer can act on.
struct Problem {
  std::string kind;
  std::vector<Cell> cells;
  std::string message;
  // For narrow-concavity: the narrowest width of the region, in block widths; 0 otherwise.
  double narrowestWidth = 0;
};

enum class ClearanceMethod {
  Auto,   // the grid fast path when 2 x robot-width is an integer, CGAL otherwise
  Exact,  // always CGAL (exact Minkowski-sum opening of the free-space polygon)
  Grid,   // always the integer grid test; \pre 2 x robot-width is an integer
};

struct ValidationOptions {
  // Which marker checks apply (marker-edge for 1A, marker-interior for 1B); none when unset.
  std::optional<Algorithm> algorithm;
  // Overrides the design's own robot-width header when set.
  std::optional<double> robotWidth;
  ClearanceMethod clearance = ClearanceMethod::Auto;
};

struct ValidationReport {
  bool valid = true;           // no problems (warnings do not count)
  std::size_t cells = 0;       // |S|
  double robotWidth = 1;       // the width the clearance test used
  std::vector<Problem> problems;
  std::vector<Problem> warnings;
};

// Runs every check of SPEC §2 and reports every problem found, not only the first.
// Thread-safe: no shared state.
ValidationReport validate(const ShapeMap& shape, const ValidationOptions& options = {});

}  // namespace cairn::geometry
