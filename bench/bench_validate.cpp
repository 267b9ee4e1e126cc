// Benchmark: validating a design of 10^6 cells (1000 x 1000 with notches
// and holes) on the grid path, against a naive peer in the same process (std::set flood fills
// and a per-cell scan of every c x c window), plus peak RSS at three sizes to show memory grows
// linearly with the design. Not a test: run by hand, figures go to bench/RESULTS.md.
//
//   bench_validate [side]     (default 1000)

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <set>
#include <string>
#include <vector>

#include "geometry/Validation.h"

using namespace cairn::geometry;

namespace {

struct Design {
  std::vector<Cell> cells;
  std::size_t holes = 0, holeCells = 0, notches = 0, notchCells = 0;
};

// A side x side square with the marker at its south-west corner, cut by: rectangular holes of
// 1x1 to 4x3 on a 40-site lattice; 1-wide notches of depth 1..10 every 25 columns from the north
// and the south edge (all offend for robot width 1); 2-wide notches from the east edge and
// 30 x 40 bays from the west edge (both fine). Deterministic.
Design generate(int side) {
  std::vector<std::uint8_t> solid(static_cast<std::size_t>(side) * side, 1);
  const auto clear = [&](int x, int y) { solid[static_cast<std::size_t>(y) * side + x] = 0; };
  Design d;
  int k = 0;
  for (int hy = 40; hy + 3 < side - 40; hy += 40)
    for (int hx = 40; hx + 4 < side - 40; hx += 40, ++k) {
      const int w = 1 + k % 4, h = 1 + k % 3;
      for (int dx = 0; dx < w; ++dx)
        for (int dy = 0; dy < h; ++dy) clear(hx + dx, hy + dy);
      ++d.holes;
      d.holeCells += static_cast<std::size_t>(w) * h;
    }
  for (int x = 12, i = 0; x < side - 12; x += 25, ++i) {
    const int depth = 1 + i % 10;
    for (int dy = 0; dy < depth; ++dy) {
      clear(x, side - 1 - dy);
      clear(x, dy);
    }
    d.notches += 2;
    d.notchCells += 2 * static_cast<std::size_t>(depth);
  }
  for (int y = 20; y + 2 < side - 20; y += 30)
    for (int dx = 0; dx < 6; ++dx)
      for (int dy = 0; dy < 2; ++dy) clear(side - 1 - dx, y + dy);
  for (int y = 60; y + 40 < side - 60; y += 120)
    for (int x = 0; x < 30; ++x)
      for (int dy = 0; dy < 40; ++dy) clear(x, y + dy);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      if (solid[static_cast<std::size_t>(y) * side + x]) d.cells.push_back({x, y});
  return d;
}

double seconds(std::chrono::steady_clock::time_point from) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
}

long peakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

struct Summary {
  std::size_t disconnectedCells = 0, holes = 0, holeCells = 0, narrowCells = 0;
  bool operator==(const Summary&) const = default;
};

Summary summarise(const ValidationReport& r) {
  Summary s;
  for (const Problem& p : r.problems) {
    if (p.kind == "disconnected") s.disconnectedCells += p.cells.size();
    if (p.kind == "hole") ++s.holes, s.holeCells += p.cells.size();
    if (p.kind == "narrow-concavity") s.narrowCells += p.cells.size();
  }
  return s;
}

// The naive peer: the same definitions (SPEC §2), written the obvious way.
Summary naiveValidate(const std::vector<Cell>& cells, int clearance) {
  const std::set<Cell> design(cells.begin(), cells.end());
  Box box;
  for (Cell c : cells) box.include(c);
  const auto flood = [](Cell start, auto&& member, std::set<Cell>& seen) {
    std::deque<Cell> queue{start};
    seen.insert(start);
    std::size_t n = 0;
    while (!queue.empty()) {
      const Cell c = queue.front();
      queue.pop_front();
      ++n;
      for (Direction d : kDirections) {
        const Cell m = neighbour(c, d);
        if (member(m) && seen.insert(m).second) queue.push_back(m);
      }
    }
    return n;
  };
  Summary s;
  std::set<Cell> reached;
  const std::size_t home = flood(
      {0, 0}, [&](Cell c) { return design.count(c) > 0; }, reached);
  s.disconnectedCells = cells.size() - home;
  // Outer free space: flood from the ring just outside the box, through empty sites in the box.
  const Box ring{box.minX - 1, box.minY - 1, box.maxX + 1, box.maxY + 1};
  const auto emptyInRing = [&](Cell c) { return ring.contains(c) && design.count(c) == 0; };
  std::set<Cell> outer;
  flood({ring.minX, ring.minY}, emptyInRing, outer);
  std::set<Cell> holes;
  for (int y = box.minY; y <= box.maxY; ++y)
    for (int x = box.minX; x <= box.maxX; ++x) {
      const Cell c{x, y};
      if (design.count(c) || outer.count(c) || holes.count(c)) continue;
      ++s.holes;
      s.holeCells += flood(
          c, [&](Cell m) { return emptyInRing(m) && !outer.count(m); }, holes);
    }
  const auto inF = [&](Cell c) { return !box.contains(c) || outer.count(c) > 0; };
  for (Cell c : outer) {
    if (!box.contains(c)) continue;
    bool fine = false;
    for (int x0 = c.x - clearance + 1; !fine && x0 <= c.x; ++x0)
      for (int y0 = c.y - clearance + 1; !fine && y0 <= c.y; ++y0) {
        bool ok = true;
        for (int x = x0; ok && x < x0 + clearance; ++x)
          for (int y = y0; ok && y < y0 + clearance; ++y) ok = inF({x, y});
        fine = ok;
      }
    if (!fine) ++s.narrowCells;
  }
  return s;
}

// Runs in a child process so that its peak RSS is its own.
void memoryAtSize(int side) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    const long before = peakRssKb();
    const Design d = generate(side);
    const ShapeMap shape(d.cells);
    const auto t = std::chrono::steady_clock::now();
    const ValidationReport r = validate(shape);
    const double s = seconds(t);
    std::printf(
        "  side %4d: %8zu cells, %3zu problems, %.3f s, peak RSS %6.1f MB (%.1f MB at start)\n",
        side, d.cells.size(), r.problems.size(), s, peakRssKb() / 1024.0, before / 1024.0);
    std::fflush(stdout);
    std::_Exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace

int main(int argc, char** argv) {
  const int side = argc > 1 ? std::atoi(argv[1]) : 1000;
  if (side < 100 || side > 5000) {
    std::fprintf(stderr, "usage: bench_validate [side in 100..5000]\n");
    return 2;
  }
  std::printf("memory by size (grid path, each in its own process):\n");
  for (int s : {side / 4, side / 2, side}) memoryAtSize(s);

  const Design d = generate(side);
  const ShapeMap shape(d.cells);
  std::printf(
      "design: %d x %d box, %zu cells, %zu holes (%zu cells), %zu narrow notches (%zu cells)\n",
      side, side, d.cells.size(), d.holes, d.holeCells, d.notches, d.notchCells);

  double best = 1e9;
  ValidationReport fast;
  for (int run = 0; run < 3; ++run) {
    const auto t = std::chrono::steady_clock::now();
    fast = validate(shape);
    best = std::min(best, seconds(t));
  }
  const Summary fastSummary = summarise(fast);
  std::printf("validate (grid path): %.3f s (best of 3), %zu problems, method %s\n", best,
              fast.problems.size(),
              fast.clearanceMethod == ClearanceMethod::Grid ? "grid" : "exact");

  // Wider robots: c = 3 also runs the narrowest-width probes; c = 1.5 shows Auto keeping the
  // grid path on a box this large.
  for (double width : {1.5, 0.75}) {
    ValidationOptions o;
    o.robotWidth = width;
    const auto t = std::chrono::steady_clock::now();
    const ValidationReport r = validate(shape, o);
    std::printf("validate, robot width %.2f (c = %.1f): %.3f s, %zu problems, method %s\n", width,
                2 * width, seconds(t), r.problems.size(),
                r.clearanceMethod == ClearanceMethod::Grid ? "grid" : "exact");
  }

  const auto t = std::chrono::steady_clock::now();
  const Summary naive = naiveValidate(d.cells, 2);
  const double naiveSeconds = seconds(t);
  std::printf("naive peer (std::set flood fills, per-cell window scan): %.3f s\n", naiveSeconds);
  std::printf("ratio naive / grid path: %.1f\n", naiveSeconds / best);
  std::printf("peak RSS of this process (design, both runs): %.1f MB\n", peakRssKb() / 1024.0);
  const bool expected = fastSummary.holes == d.holes && fastSummary.holeCells == d.holeCells &&
                        fastSummary.narrowCells == d.notchCells &&
                        fastSummary.disconnectedCells == 0;
  std::printf(
      "results: holes %zu (%zu cells), narrow cells %zu; naive agrees: %s; generator's "
      "counts agree: %s\n",
      fastSummary.holes, fastSummary.holeCells, fastSummary.narrowCells,
      fastSummary == naive ? "yes" : "NO", expected ? "yes" : "NO");
  return fastSummary == naive && expected ? 0 : 1;
}
