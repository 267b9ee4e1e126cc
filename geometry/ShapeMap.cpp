#include "geometry/ShapeMap.h"

#include <algorithm>
#include <stdexcept>

namespace cairn::geometry {

ShapeMap::ShapeMap(std::vector<Cell> cells, Header header)
    : header_(std::move(header)), cells_(std::move(cells)) {
  std::sort(cells_.begin(), cells_.end(), rowMajorLess);
  cells_.erase(std::unique(cells_.begin(), cells_.end()), cells_.end());
  for (Cell c : cells_) box_.include(c);
  // In 64 bits: cells at both ends of int's range span 2^32 - 1 sites, which Box::width()'s int
  // cannot hold.
  const auto extent = [](int lo, int hi) {
    return lo > hi ? std::int64_t{0} : static_cast<std::int64_t>(hi) - lo + 1;
  };
  const std::int64_t width = extent(box_.minX, box_.maxX), height = extent(box_.minY, box_.maxY);
  if (width * height > kMaxBoxSites)
    throw std::length_error("design bounding box of " + std::to_string(width) + " x " +
                            std::to_string(height) + " sites exceeds the limit of 5000 x 5000");
  const std::int64_t sites = width * height;
  index_.assign(static_cast<std::size_t>(sites), -1);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const Cell c = cells_[i];
    index_[static_cast<std::size_t>(c.y - box_.minY) * box_.width() + (c.x - box_.minX)] =
        static_cast<std::int32_t>(i);
  }
}

ShapeMap ShapeMap::withMarkerAt(Cell m) const {
  std::vector<Cell> shifted;
  shifted.reserve(cells_.size());
  for (Cell c : cells_) shifted.push_back(c - m);
  return ShapeMap(std::move(shifted), header_);
}

}  // namespace cairn::geometry
