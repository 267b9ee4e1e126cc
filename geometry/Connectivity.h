#pragma once
// 4-connected components on a dense grid (SPEC §1: neighbours share a face, so a diagonal contact
// does not connect). Validation labels the design, the empty sites (holes) and the clearance
// regions with it. Linear time and memory: 10^6 sites take a few milliseconds.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/Cell.h"

namespace cairn::geometry {

// The components of one membership mask over a width x height grid whose sites are numbered
// row-major, site = row * width + col (row 0 is the southmost). Coordinates in bounds() are
// grid coordinates: x = col, y = row.
class GridComponents {
 public:
  // Labels the 4-connected components of the sites where member[site] != 0. Components are
  // numbered 0, 1, ... in the row-major order of their first site.
  // \pre member.size() == width * height
  GridComponents(const std::vector<std::uint8_t>& member, int width, int height);

  int count() const { return static_cast<int>(bounds_.size()); }
  // The component of `site`, or -1 when the site is not a member.
  std::int32_t label(std::size_t site) const { return label_[site]; }
  // The sites of component k, in row-major order.
  std::span<const std::int32_t> sites(int k) const {
    return {sites_.data() + offset_[k], sites_.data() + offset_[k + 1]};
  }
  std::size_t size(int k) const { return offset_[k + 1] - offset_[k]; }
  const Box& bounds(int k) const { return bounds_[k]; }
  // Whether component k has a site on the outermost ring of the grid.
  bool touchesBorder(int k) const {
    const Box& b = bounds_[k];
    return b.minX == 0 || b.minY == 0 || b.maxX == width_ - 1 || b.maxY == height_ - 1;
  }

 private:
  int width_;
  int height_;
  std::vector<std::int32_t> label_;
  std::vector<std::int32_t> sites_;  // all member sites, grouped by component
  std::vector<std::size_t> offset_;  // component k owns sites_[offset_[k], offset_[k+1])
  std::vector<Box> bounds_;
};

}  // namespace cairn::geometry
