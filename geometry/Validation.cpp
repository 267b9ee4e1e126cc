#include "geometry/Validation.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "geometry/Clearance.h"
#include "geometry/Connectivity.h"

namespace cairn::geometry {
namespace {

// Shortest decimal that reads back as `v`: "1", "0.75", "1.5".
std::string formatNumber(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The dense picture of the bounding box all checks share. Sites are row-major from the
// south-west corner of the box; cell(site) turns a site back into marker-relative coordinates.
class BoxGrid {
 public:
  explicit BoxGrid(const ShapeMap& shape)
      : box_(shape.bounds()), width_(box_.width()), height_(box_.height()) {
    design_.assign(static_cast<std::size_t>(width_) * height_, 0);
    for (Cell c : shape.cells()) design_[site(c)] = 1;
  }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& design() const { return design_; }
  std::size_t site(Cell c) const {
    return static_cast<std::size_t>(c.y - box_.minY) * width_ + (c.x - box_.minX);
  }
  Cell cell(std::size_t site) const {
    return {box_.minX + static_cast<int>(site % width_),
            box_.minY + static_cast<int>(site / width_)};
  }
  // A component's grid-coordinate box in marker-relative coordinates, as "x=a..b, y=c..d".
  std::string where(const Box& b) const {
    return "x=" + std::to_string(box_.minX + b.minX) + ".." + std::to_string(box_.minX + b.maxX) +
           ", y=" + std::to_string(box_.minY + b.minY) + ".." + std::to_string(box_.minY + b.maxY);
  }
  std::vector<Cell> cells(std::span<const std::int32_t> sites) const {
    std::vector<Cell> out;
    out.reserve(sites.size());
    for (const std::int32_t s : sites) out.push_back(cell(static_cast<std::size_t>(s)));
    return out;  // row-major, as the sites are
  }

 private:
  Box box_;
  int width_;
  int height_;
  std::vector<std::uint8_t> design_;
};

// Counts a problem of `kind`; true when it is still to be listed in full (under the cap).
bool listed(ValidationReport& report, const ValidationOptions& options, const std::string& kind) {
  ++report.problemCounts[kind];
  return options.maxProblems == 0 || report.problems.size() < options.maxProblems;
}

// The cells of `sites` (row-major), at most options.maxCellsPerProblem of them; the total in p.
void setCells(Problem& p, const BoxGrid& grid, std::span<const std::int32_t> sites,
              const ValidationOptions& options) {
  p.cellsTotal = sites.size();
  if (options.maxCellsPerProblem != 0 && sites.size() > options.maxCellsPerProblem)
    sites = sites.first(options.maxCellsPerProblem);
  p.cells = grid.cells(sites);
}

void checkConnected(const BoxGrid& grid, const ShapeMap& shape, const ValidationOptions& options,
                    ValidationReport& report) {
  const GridComponents pieces(grid.design(), grid.width(), grid.height());
  if (pieces.count() <= 1) return;
  const int home = pieces.label(grid.site({0, 0}));
  // The others, largest first (ties row-major), so the message names the ones that matter.
  std::vector<int> others;
  for (int k = 0; k < pieces.count(); ++k)
    if (k != home) others.push_back(k);
  std::stable_sort(others.begin(), others.end(),
                   [&](int a, int b) { return pieces.size(a) > pieces.size(b); });
  constexpr std::size_t kNamed = 5;
  std::string msg = "the design falls apart into " + std::to_string(pieces.count()) +
                    " pieces that share no edge: the marker's piece has " +
                    plural(pieces.size(home), "cell", "cells") + " at " +
                    grid.where(pieces.bounds(home)) + "; the other" +
                    (others.size() == 1 ? " has " : "s have ");
  std::size_t restCells = 0;
  for (std::size_t i = 0; i < others.size(); ++i) {
    if (i < kNamed) {
      if (i > 0) msg += ", ";
      msg += plural(pieces.size(others[i]), "cell", "cells") + " at " +
             grid.where(pieces.bounds(others[i]));
    } else {
      restCells += pieces.size(others[i]);
    }
  }
  if (others.size() > kNamed)
    msg += " and " + std::to_string(others.size() - kNamed) + " more pieces of " +
           std::to_string(restCells) + " cells in all";
  msg +=
      "; join every piece to the marker's through cells that share an edge (touching at a "
      "corner does not connect)";
  if (!listed(report, options, "disconnected")) return;
  Problem p{"disconnected", {}, std::move(msg)};
  p.cellsTotal = shape.size() - pieces.size(home);
  const std::size_t cap = options.maxCellsPerProblem ? options.maxCellsPerProblem : p.cellsTotal;
  p.cells.reserve(std::min(cap, p.cellsTotal));
  for (std::size_t s = 0; s < grid.design().size() && p.cells.size() < cap; ++s)
    if (grid.design()[s] && pieces.label(s) != home) p.cells.push_back(grid.cell(s));
  report.problems.push_back(std::move(p));
}

// Reports every hole and returns the outer free space F inside the box.
FreeSpace checkHoles(const BoxGrid& grid, const ValidationOptions& options,
                     ValidationReport& report) {
  FreeSpace space{grid.width(), grid.height(), {}};
  space.free.resize(grid.design().size());
  for (std::size_t s = 0; s < space.free.size(); ++s) space.free[s] = !grid.design()[s];
  const GridComponents empties(space.free, grid.width(), grid.height());
  for (int k = 0; k < empties.count(); ++k) {
    if (empties.touchesBorder(k)) continue;  // reaches the outside of the box
    for (const std::int32_t s : empties.sites(k)) space.free[s] = 0;
    if (!listed(report, options, "hole")) continue;
    Problem p{"hole", {},
              "a hole of " + plural(empties.size(k), "cell", "cells") + " at " +
                  grid.where(empties.bounds(k)) +
                  " would be enclosed; robots cannot reach it and the structure must be solid: "
                  "fill it or open it to the outside"};
    setCells(p, grid, empties.sites(k), options);
    report.problems.push_back(std::move(p));
  }
  return space;
}

void checkClearance(const BoxGrid& grid, const FreeSpace& space, const ValidationOptions& options,
                    ValidationReport& report) {
  const double c = report.clearance;
  const bool integral = std::floor(c) == c;
  const long long sites = static_cast<long long>(grid.width()) * grid.height();
  ClearanceMethod method = options.clearance;
  if (method == ClearanceMethod::Auto)
    method =
        integral || sites > kExactAutoMaxSites ? ClearanceMethod::Grid : ClearanceMethod::Exact;
  report.clearanceMethod = method;
  const std::vector<std::uint8_t> narrow =
      method == ClearanceMethod::Exact ? narrowCellsExact(space, c) : narrowCellsGrid(space, c);
  if (std::none_of(narrow.begin(), narrow.end(), [](std::uint8_t v) { return v != 0; })) return;
  const GridComponents regions(narrow, grid.width(), grid.height());
  const long long needBlocks = static_cast<long long>(std::ceil(c));
  for (int k = 0; k < regions.count(); ++k) {
    if (!listed(report, options, "narrow-concavity")) continue;
    const int width = narrowestWidth(space, regions.sites(k), c);
    Problem p{"narrow-concavity", {},
              "the notch at " + grid.where(regions.bounds(k)) + " is " +
                  plural(static_cast<std::size_t>(width), "block", "blocks") +
                  " wide; two robots of width " + formatNumber(report.robotWidth) + " need " +
                  formatNumber(c) + ": widen it to at least " +
                  plural(static_cast<std::size_t>(needBlocks), "block", "blocks") + " or fill it"};
    p.narrowestWidth = width;
    setCells(p, grid, regions.sites(k), options);
    report.problems.push_back(std::move(p));
  }
}

void checkMarker(const ShapeMap& shape, const FreeSpace& space, const BoxGrid& grid,
                 Algorithm algorithm, const ValidationOptions& options,
                 ValidationReport& report) {
  const Cell marker{0, 0};
  // A face is on the boundary when the site beyond it belongs to the outer free space.
  const auto onBoundary = [&](Direction d) {
    const Cell beyond = neighbour(marker, d);
    if (!shape.bounds().contains(beyond)) return true;
    return space.free[grid.site(beyond)] != 0;
  };
  std::string boundaryFaces;
  for (Direction d : kDirections)
    if (onBoundary(d))
      boundaryFaces += (boundaryFaces.empty() ? "" : ", ") + std::string(toString(d));
  const std::string suggestion =
      boundaryFaces.empty()
          ? "no face of the marker is on the boundary, so move the marker to a boundary cell"
          : "faces on the boundary here: " + boundaryFaces;

  if (algorithm == Algorithm::A1A) {
    const std::optional<Direction> edge = shape.markerEdge();
    const bool failing = !edge || shape.contains(neighbour(marker, *edge));
    if (failing && !listed(report, options, "marker-edge")) {
      // counted, but over the cap
    } else if (!edge) {
      report.problems.push_back(
          {"marker-edge",
           {marker},
           "Alg 1A starts every robot at the marker's distinct edge, but the design names none: "
           "add a header line `marker-edge = <north|south|east|west>` naming a face with no "
           "design cell beyond it (" +
               suggestion + ")"});
    } else if (const Cell beyond = neighbour(marker, *edge); shape.contains(beyond)) {
      std::vector<Cell> cells{marker, beyond};
      std::sort(cells.begin(), cells.end(), rowMajorLess);
      report.problems.push_back(
          {"marker-edge", std::move(cells),
           "the marker's distinct edge faces " + std::string(toString(*edge)) + ", but " +
               toString(beyond) +
               " beyond it is a design cell, so the edge ends up inside the structure and robots "
               "running Alg 1A never meet it: name another face in marker-edge or move the "
               "marker (" +
               suggestion + ")"});
    }
  }
  if (algorithm == Algorithm::A1B && boundaryFaces.empty()) {
    report.warnings.push_back(
        {"marker-interior",
         {marker},
         "the marker at (0, 0) has no face on the boundary of the design (beyond each face is a "
         "design cell or an enclosed hole); robots running Alg 1B may find no known label on the "
         "perimeter and get lost, though construction still completes: move the marker to a "
         "boundary cell"});
  }
}

}  // namespace

ValidationReport validate(const ShapeMap& shape, const ValidationOptions& options) {
  ValidationReport report;
  report.cells = shape.size();
  report.robotWidth = options.robotWidth.value_or(shape.robotWidth());
  if (!std::isfinite(report.robotWidth) || report.robotWidth <= 0)
    throw std::invalid_argument("robot width must be a positive number of block widths, not " +
                                formatNumber(report.robotWidth));
  report.clearance = 2 * report.robotWidth;
  if (shape.empty()) {
    ++report.problemCounts["empty"];
    report.problems.push_back(
        {"empty", {}, "the design has no cells: draw at least the marker 'M'"});
    report.valid = false;
    return report;
  }
  const BoxGrid grid(shape);
  checkConnected(grid, shape, options, report);
  const FreeSpace space = checkHoles(grid, options, report);
  checkClearance(grid, space, options, report);
  if (options.algorithm) checkMarker(shape, space, grid, *options.algorithm, options, report);
  for (Problem& p : report.problems)
    if (p.cellsTotal == 0) p.cellsTotal = p.cells.size();
  report.valid = report.problemTotal() == 0;
  return report;
}

std::size_t ValidationReport::problemTotal() const {
  std::size_t n = 0;
  for (const auto& [kind, count] : problemCounts) n += count;
  return n;
}

}  // namespace cairn::geometry
