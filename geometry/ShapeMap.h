#pragma once
// The design (SPEC §1, the paper's "shape map"): the finite set S of cells that must hold a
// block, with the marker at (0, 0). Every coordinate a ShapeMap hands out is marker-relative.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/Cell.h"

namespace cairn::geometry {

// The header lines of a shape file (SPEC §1).
struct ShapeHeader {
  std::string name;
  std::optional<Direction> markerEdge;
  double robotWidth = 1.0;  // in block widths; the clearance test uses twice this
};

class ShapeMap {
 public:
  // Largest bounding box a ShapeMap accepts (the documented input limit): 5000 x 5000 sites.
  // The dense index below costs 4 bytes per bounding-box site, so this caps it at 100 MB.
  static constexpr std::int64_t kMaxBoxSites = 5000LL * 5000LL;

  using Header = ShapeHeader;

  ShapeMap() = default;
  // \pre cells are marker-relative; if non-empty they contain (0, 0), the marker.
  // Duplicates are dropped. Throws std::length_error beyond kMaxBoxSites.
  ShapeMap(std::vector<Cell> cells, Header header = {});

  const Header& header() const { return header_; }
  const std::string& name() const { return header_.name; }
  std::optional<Direction> markerEdge() const { return header_.markerEdge; }
  double robotWidth() const { return header_.robotWidth; }

  // Row-major order, south to north, then west to east. A cell's position in this vector is
  // its index, which the verifier uses as a bit position.
  const std::vector<Cell>& cells() const { return cells_; }
  std::size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  const Box& bounds() const { return box_; }

  bool contains(Cell c) const { return indexOf(c) >= 0; }
  // -1 when c is not a design cell.
  int indexOf(Cell c) const {
    if (!box_.contains(c)) return -1;
    return index_[static_cast<std::size_t>(c.y - box_.minY) * box_.width() + (c.x - box_.minX)];
  }
  // The same design re-expressed with `c` as the marker (for --all-markers).
  // \pre contains(c)
  ShapeMap withMarkerAt(Cell c) const;

  friend bool operator==(const ShapeMap& a, const ShapeMap& b) {
    return a.cells_ == b.cells_ && a.header_.name == b.header_.name &&
           a.header_.markerEdge == b.header_.markerEdge &&
           a.header_.robotWidth == b.header_.robotWidth;
  }

 private:
  Header header_;
  std::vector<Cell> cells_;
  Box box_;
  std::vector<std::int32_t> index_;
};

// Row-major comparison used for ShapeMap::cells().
inline bool rowMajorLess(Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; }

}  // namespace cairn::geometry
