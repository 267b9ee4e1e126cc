// Counts the convex polyominoes inside a w × h rectangle that contain a given cell, without
// cairn's rule sets or search: the claim checked is that `row` reaches exactly these on
// rectangles (README, "Proving large designs"), so these counts must equal
// `cairn verify --rules row --explore-all`'s `states` for the same rectangle and marker.
//
// A convex polyomino (connected, every row and column meets it in one interval) is a run of
// consecutive rows y0..y1, each holding an interval [l, r], consecutive intervals overlapping,
// with l first non-increasing then non-decreasing and r first non-decreasing then
// non-increasing (that is column convexity). A dynamic programme over rows, top to bottom, with
// state (l, r, whether l has started to increase, whether r has started to decrease, whether
// the marker is covered) counts them.
//
// Usage: bench_convex_polyominoes W H MX MY  (the marker's column and row, 0-based from the
// top-left corner); prints the count.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: bench_convex_polyominoes W H MX MY\n");
    return 2;
  }
  const int w = std::atoi(argv[1]), h = std::atoi(argv[2]);
  const int mx = std::atoi(argv[3]), my = std::atoi(argv[4]);
  using State = std::tuple<int, int, bool, bool, bool>;  // l, r, l rising, r falling, marker
  unsigned long long total = 0;
  for (int y0 = 0; y0 < h; ++y0) {
    std::map<State, unsigned long long> layer;
    for (int l = 0; l < w; ++l)
      for (int r = l; r < w; ++r) layer[{l, r, false, false, y0 == my && l <= mx && mx <= r}] += 1;
    for (int y = y0;; ++y) {
      for (const auto& [s, n] : layer)
        if (std::get<4>(s)) total += n;  // the polyomino may end at row y
      if (y + 1 >= h) break;
      std::map<State, unsigned long long> next;
      for (const auto& [s, n] : layer) {
        const auto [l, r, lUp, rDown, covered] = s;
        for (int nl = 0; nl < w; ++nl)
          for (int nr = nl; nr < w; ++nr) {
            if (nl > r || nr < l) continue;  // consecutive rows overlap
            if (lUp && nl < l) continue;     // l went up, cannot come down again
            if (rDown && nr > r) continue;
            const bool nlUp = lUp || nl > l, nrDown = rDown || nr < r;
            const bool nc = covered || (y + 1 == my && nl <= mx && mx <= nr);
            next[{nl, nr, nlUp, nrDown, nc}] += n;
          }
      }
      layer.swap(next);
    }
  }
  std::printf("%llu\n", total);
  return 0;
}
