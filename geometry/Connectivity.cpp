#include "geometry/Connectivity.h"

#include <cassert>

namespace cairn::geometry {

GridComponents::GridComponents(const std::vector<std::uint8_t>& member, int width, int height)
    : width_(width), height_(height) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  assert(member.size() == n);
  label_.assign(n, -1);
  // Breadth-first search from each unlabelled member in row-major order; `queue` holds the
  // frontier of the current component only, so it never exceeds n entries in total.
  std::vector<std::int32_t> queue;
  queue.reserve(1024);
  std::vector<std::size_t> sizes;
  for (std::size_t start = 0; start < n; ++start) {
    if (!member[start] || label_[start] >= 0) continue;
    const auto k = static_cast<std::int32_t>(bounds_.size());
    Box box;
    queue.clear();
    queue.push_back(static_cast<std::int32_t>(start));
    label_[start] = k;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::int32_t s = queue[head];
      const int col = s % width, row = s / width;
      box.include({col, row});
      const auto visit = [&](std::int32_t t) {
        if (member[t] && label_[t] < 0) {
          label_[t] = k;
          queue.push_back(t);
        }
      };
      if (col > 0) visit(s - 1);
      if (col + 1 < width) visit(s + 1);
      if (row > 0) visit(s - width);
      if (row + 1 < height) visit(s + width);
    }
    bounds_.push_back(box);
    sizes.push_back(queue.size());
  }
  // Counting sort by label keeps each component's sites in row-major order.
  offset_.assign(bounds_.size() + 1, 0);
  for (std::size_t k = 0; k < sizes.size(); ++k) offset_[k + 1] = offset_[k] + sizes[k];
  sites_.resize(offset_.back());
  std::vector<std::size_t> next(offset_.begin(), offset_.end() - 1);
  for (std::size_t s = 0; s < n; ++s)
    if (label_[s] >= 0) sites_[next[label_[s]]++] = static_cast<std::int32_t>(s);
}

}  // namespace cairn::geometry
