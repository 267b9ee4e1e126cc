// The grid path of the clearance test (see Clearance.h): separable sliding windows.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "geometry/Clearance.h"

namespace cairn::geometry {
namespace {

std::int64_t windowSide(double clearance) {
  assert(clearance > 0 && std::isfinite(clearance));
  return static_cast<std::int64_t>(std::ceil(clearance));
}

}  // namespace

std::vector<std::uint8_t> coveredBySquares(const std::vector<std::uint8_t>& blocked, int width,
                                           int height, std::int64_t side) {
  assert(side >= 1);
  assert(blocked.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  std::vector<std::uint8_t> covered(blocked.size(), 0);
  if (blocked.empty()) return covered;
  // A window of side s clipped to the grid meets the same sets of sites as one of side
  // min(s, extent + 1): beyond that every clipped interval containing a site is also reached by
  // the smaller side. So the work stays linear in the grid whatever the side.
  const int ax = static_cast<int>(std::min<std::int64_t>(side, width + 1));
  const int ay = static_cast<int>(std::min<std::int64_t>(side, height + 1));
  // Window start positions x0 in [-(ax-1), width-1] are stored at px = x0 + ax - 1, likewise y0.
  const int pw = width + ax - 1;
  const int ph = height + ay - 1;
  const auto at = [](int row, int col, int stride) {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(stride) +
           static_cast<std::size_t>(col);
  };

  // 1. rowClear(y, x0): sites x0..x0+ax-1 of row y (inside the grid) are all unblocked.
  std::vector<std::uint8_t> rowClear(static_cast<std::size_t>(height) * pw, 0);
  std::vector<int> nextBlocked(static_cast<std::size_t>(width) + 1);
  for (int y = 0; y < height; ++y) {
    nextBlocked[width] = width;
    for (int x = width - 1; x >= 0; --x)
      nextBlocked[x] = blocked[at(y, x, width)] ? x : nextBlocked[x + 1];
    for (int px = 0; px < pw; ++px) {
      const int x0 = px - (ax - 1);
      const int lo = std::max(x0, 0), hi = std::min(x0 + ax - 1, width - 1);
      rowClear[at(y, px, pw)] = nextBlocked[lo] > hi;
    }
  }

  // 2. clear(y0, x0): the whole window (clipped to the grid) is unblocked. Rows are scanned
  // north to south keeping, per start column, the nearest failing row at or above y.
  std::vector<std::uint8_t> clear(static_cast<std::size_t>(ph) * pw, 0);
  std::vector<int> nextFail(static_cast<std::size_t>(pw), height);
  for (int y = height - 1; y >= 0; --y) {
    for (int px = 0; px < pw; ++px)
      if (!rowClear[at(y, px, pw)]) nextFail[px] = y;
    // Windows whose lowest row inside the grid is y: y0 = y, or every y0 < 0 when y == 0.
    const int y0First = y == 0 ? -(ay - 1) : y;
    for (int y0 = y0First; y0 <= y; ++y0) {
      const int hi = std::min(y0 + ay - 1, height - 1);
      const int py = y0 + ay - 1;
      for (int px = 0; px < pw; ++px) clear[at(py, px, pw)] = nextFail[px] > hi;
    }
  }

  // 3. A site (cx, cy) is covered when some clear window starts at x0 in [cx-ax+1, cx] and
  // y0 in [cy-ay+1, cy]: first over y0 per start column (latest clear start so far), then over x0.
  std::vector<int> lastClear(static_cast<std::size_t>(pw), std::numeric_limits<int>::min() / 2);
  std::vector<std::uint8_t> reach(static_cast<std::size_t>(pw));
  int pyDone = 0;  // clear rows py < pyDone are folded into lastClear
  for (int cy = 0; cy < height; ++cy) {
    for (; pyDone <= cy + ay - 1; ++pyDone)
      for (int px = 0; px < pw; ++px)
        if (clear[at(pyDone, px, pw)]) lastClear[px] = pyDone;
    // Starts y0 >= cy - ay + 1 means py >= cy.
    for (int px = 0; px < pw; ++px) reach[px] = lastClear[px] >= cy;
    // Starts x0 >= cx - ax + 1 means px >= cx; walk px <= cx + ax - 1.
    int lastReach = std::numeric_limits<int>::min() / 2;
    int px = 0;
    for (int cx = 0; cx < width; ++cx) {
      for (; px <= cx + ax - 1; ++px)
        if (reach[px]) lastReach = px;
      covered[at(cy, cx, width)] = lastReach >= cx;
    }
  }
  return covered;
}

std::vector<std::uint8_t> narrowCellsGrid(const FreeSpace& space, double clearance) {
  const std::int64_t side = windowSide(clearance);
  std::vector<std::uint8_t> narrow(space.free.size(), 0);
  if (side <= 1) return narrow;  // every cell of F is a 1 x 1 window of F
  std::vector<std::uint8_t> blocked(space.free.size());
  for (std::size_t s = 0; s < blocked.size(); ++s) blocked[s] = !space.free[s];
  const std::vector<std::uint8_t> covered =
      coveredBySquares(blocked, space.width, space.height, side);
  for (std::size_t s = 0; s < narrow.size(); ++s) narrow[s] = space.free[s] && !covered[s];
  return narrow;
}

int narrowestWidth(const FreeSpace& space, std::span<const std::int32_t> region, double clearance) {
  assert(!region.empty());
  int minCol = space.width, maxCol = -1, minRow = space.height, maxRow = -1;
  for (const std::int32_t s : region) {
    minCol = std::min(minCol, s % space.width);
    maxCol = std::max(maxCol, s % space.width);
    minRow = std::min(minRow, s / space.width);
    maxRow = std::max(maxRow, s / space.width);
  }
  // Every offending cell has local width < c, so the answer lies in [1, ceil(c) - 1].
  // A window of side s covering a region cell lies within the region's box grown by s - 1; sites
  // of that grown box outside the design's box are free, as coveredBySquares assumes.
  const auto allCovered = [&](int s) {
    const int c0 = std::max(0, minCol - (s - 1)), c1 = std::min(space.width - 1, maxCol + (s - 1));
    const int r0 = std::max(0, minRow - (s - 1)), r1 = std::min(space.height - 1, maxRow + (s - 1));
    const int w = c1 - c0 + 1, h = r1 - r0 + 1;
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w) * h);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        blocked[static_cast<std::size_t>(r - r0) * w + (c - c0)] =
            !space.free[static_cast<std::size_t>(r) * space.width + c];
    const std::vector<std::uint8_t> covered = coveredBySquares(blocked, w, h, s);
    for (const std::int32_t site : region) {
      const int c = site % space.width, r = site / space.width;
      if (!covered[static_cast<std::size_t>(r - r0) * w + (c - c0)]) return false;
    }
    return true;
  };
  const std::int64_t upper = std::max<std::int64_t>(1, windowSide(clearance) - 1);
  // Local widths never exceed the grid's extent plus one (see coveredBySquares), which also
  // keeps the probes' grown boxes bounded.
  int lo = 1;
  int hi = static_cast<int>(std::min<std::int64_t>(
      upper, static_cast<std::int64_t>(std::max(space.width, space.height)) + 1));
  while (lo < hi) {
    const int mid = lo + (hi - lo + 1) / 2;
    if (allCovered(mid))
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

}  // namespace cairn::geometry
