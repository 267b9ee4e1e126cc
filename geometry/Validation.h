#pragma once
// Design validity (SPEC §2): whether a robot team could build this design at all.

#include <cstddef>
#include <map>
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
  // How many cells the problem concerns; more than cells.size() when the list was capped
  // (ValidationOptions::maxCellsPerProblem).
  std::size_t cellsTotal = 0;
};

// Default caps of a report, so that a pathological design inside the input limits (a 5000 x 5000
// checkerboard has 12.5 million holes) yields a report of bounded size: the first problems in
// full, and the count of every kind.
inline constexpr std::size_t kDefaultMaxProblems = 1000;
inline constexpr std::size_t kDefaultMaxProblemCells = 10000;

enum class ClearanceMethod {
  Auto,   // the grid fast path when 2 x robot-width is an integer, CGAL otherwise (but the grid
          // path, exact for every width, for boxes beyond kExactAutoMaxSites; see Clearance.h)
  Exact,  // always CGAL (exact Minkowski-sum opening of the free-space polygon)
  Grid,   // always the integer grid test, with window side ceil(2 x robot-width): exact for
          // integer clearances by definition and for the others by the lemma in Clearance.h
};

// Auto uses the CGAL path for a non-integer clearance only up to this many bounding-box sites
// (100 x 100, at most about 2 s on random designs full of notches on this machine); CGAL's cost
// grows much faster than the grid path's, which gives the same cells (Clearance.h).
inline constexpr long long kExactAutoMaxSites = 100LL * 100LL;

struct ValidationOptions {
  // Which marker checks apply (marker-edge for 1A, marker-interior for 1B); none when unset.
  std::optional<Algorithm> algorithm;
  // Overrides the design's own robot-width header when set.
  std::optional<double> robotWidth;
  ClearanceMethod clearance = ClearanceMethod::Auto;
  // At most this many problems are listed (0: all); every one is still counted.
  std::size_t maxProblems = kDefaultMaxProblems;
  // At most this many cells are listed per problem (0: all); cellsTotal keeps the count.
  std::size_t maxCellsPerProblem = kDefaultMaxProblemCells;
};

struct ValidationReport {
  bool valid = true;           // no problems (warnings do not count)
  std::size_t cells = 0;       // |S|
  double robotWidth = 1;       // the width the clearance test used
  double clearance = 2;        // 2 x robotWidth
  // The path the clearance test took: Grid or Exact (never Auto).
  ClearanceMethod clearanceMethod = ClearanceMethod::Grid;
  std::vector<Problem> problems;  // the first maxProblems, in the order below
  std::vector<Problem> warnings;
  // Problems found per kind, listed or not; the sum exceeds problems.size() when capped.
  std::map<std::string, std::size_t> problemCounts;
  std::size_t problemTotal() const;
};

// Runs every check of SPEC §2 and reports every problem found, not only the first, in the order
// empty, disconnected, hole (row-major by first cell), narrow-concavity (likewise), marker-edge.
// Marker rules (options.algorithm):
// - 1A: `marker-edge` fails when the design names no distinct edge (Alg 1A starts every robot
//   there, so a design for 1A without one cannot be built as the paper describes), and when the
//   cell beyond the named face is a design cell (SPEC §2). A face toward a hole is left to the
//   `hole` problem.
// - 1B: the `marker-interior` warning when no face of the marker borders the outer free space
//   (a face toward a hole does not count: robots never reach it).
// - 1C, 2: no marker rules.
// Thread-safe: no shared state.
// Throws std::invalid_argument when the robot width used is not a positive finite number.
ValidationReport validate(const ShapeMap& shape, const ValidationOptions& options = {});

}  // namespace cairn::geometry
