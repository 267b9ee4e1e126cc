// bench_naive_bfs FILE [--rules adjacent|physical|row]
//
// The naive peer of `cairn verify` for bench/verify_vs_spin.sh: a plain breadth-first search
// over partial structures stored as uint64_t bit sets (at most 64 design cells), one global
// std::unordered_set<uint64_t> of every state seen and a FIFO queue. The rule sets and the three
// properties are re-implemented here from SPEC §3, cell by cell, without the project's
// verifier/ code, so that it is a true peer (and a third, independent count): it uses only
// geometry/ to read the shape file.
//
// Prints one JSON object on stdout: rules, cells, states, transitions, violations (states with
// a dead end / a blocked site / a trapped site, each counted per state), seconds, states_per_s,
// peak_rss_kb (getrusage: the whole process, shape reading included). Every state is explored
// (no early stop at a violation), like `cairn verify --explore-all`.

#include <sys/resource.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <string>
#include <unordered_set>
#include <vector>

#include "geometry/ShapeParser.h"

namespace {

using cairn::geometry::Cell;
using cairn::geometry::Direction;
using cairn::geometry::ShapeMap;

enum class Rules { Adjacent, Physical, Row };

struct Design {
  int n = 0;
  std::uint64_t all = 0;
  std::vector<std::array<int, 4>> nb;  // neighbour index per Direction, -1 outside S
  std::vector<std::vector<int>> row;   // the run of S along x through the cell, itself excluded
  std::vector<std::vector<int>> column;
  // The bounding box padded by one cell, for the trapped flood fill.
  int w = 0, h = 0;
  std::vector<int> gridIndex;  // design index or -1, per padded-box site
  std::vector<int> siteOf;     // padded-box site of each design cell
};

Design prepare(const ShapeMap& s) {
  Design d;
  d.n = static_cast<int>(s.size());
  d.all = d.n == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << d.n) - 1;
  const auto& b = s.bounds();
  d.w = b.width() + 2;
  d.h = b.height() + 2;
  d.gridIndex.assign(static_cast<std::size_t>(d.w * d.h), -1);
  for (int i = 0; i < d.n; ++i) {
    const Cell c = s.cells()[static_cast<std::size_t>(i)];
    std::array<int, 4> nb{};
    for (Direction dir : cairn::geometry::kDirections)
      nb[static_cast<int>(dir)] = s.indexOf(cairn::geometry::neighbour(c, dir));
    d.nb.push_back(nb);
    std::vector<int> row, column;
    for (int dx : {-1, 1})
      for (Cell e{c.x + dx, c.y}; s.contains(e); e.x += dx) row.push_back(s.indexOf(e));
    for (int dy : {-1, 1})
      for (Cell e{c.x, c.y + dy}; s.contains(e); e.y += dy) column.push_back(s.indexOf(e));
    d.row.push_back(row);
    d.column.push_back(column);
    const int site = (c.y - b.minY + 1) * d.w + (c.x - b.minX + 1);
    d.gridIndex[static_cast<std::size_t>(site)] = i;
    d.siteOf.push_back(site);
  }
  return d;
}

bool has(std::uint64_t p, int i) { return i >= 0 && ((p >> i) & 1u); }

bool blockedAt(const Design& d, std::uint64_t p, int i) {
  const auto& nb = d.nb[static_cast<std::size_t>(i)];
  return (has(p, nb[0]) && has(p, nb[2])) || (has(p, nb[1]) && has(p, nb[3]));
}

bool anyBlock(std::uint64_t p, const std::vector<int>& cells) {
  for (int j : cells)
    if (has(p, j)) return true;
  return false;
}

bool attachable(const Design& d, Rules rules, std::uint64_t p, int i) {
  if (has(p, i)) return false;
  const auto& nb = d.nb[static_cast<std::size_t>(i)];
  const bool east = has(p, nb[0]), north = has(p, nb[1]), west = has(p, nb[2]),
             south = has(p, nb[3]);
  if (!(east || north || west || south)) return false;
  if (rules == Rules::Adjacent) return true;
  if (blockedAt(d, p, i)) return false;
  if (rules == Rules::Physical) return true;
  // row: a block across a north/south face agrees when the row holds no block or a block is
  // at c±(1,0); across an east/west face likewise with the column and c±(0,1).
  if ((north || south) && !(east || west) && anyBlock(p, d.row[static_cast<std::size_t>(i)]))
    return false;
  if ((east || west) && !(north || south) && anyBlock(p, d.column[static_cast<std::size_t>(i)]))
    return false;
  return true;
}

bool trapped(const Design& d, std::uint64_t p, std::vector<char>& seen, std::vector<int>& stack) {
  std::fill(seen.begin(), seen.end(), 0);
  stack.clear();
  auto blockAt = [&](int site) {
    const int i = d.gridIndex[static_cast<std::size_t>(site)];
    return i >= 0 && has(p, i);
  };
  for (int x = 0; x < d.w; ++x)
    for (int y : {0, d.h - 1}) stack.push_back(y * d.w + x);
  for (int y = 1; y < d.h - 1; ++y)
    for (int x : {0, d.w - 1}) stack.push_back(y * d.w + x);
  for (int s : stack) seen[static_cast<std::size_t>(s)] = 1;
  while (!stack.empty()) {
    const int s = stack.back();
    stack.pop_back();
    const int x = s % d.w, y = s / d.w;
    const int next[4] = {x + 1 < d.w ? s + 1 : -1, x > 0 ? s - 1 : -1, y + 1 < d.h ? s + d.w : -1,
                         y > 0 ? s - d.w : -1};
    for (int t : next)
      if (t >= 0 && !seen[static_cast<std::size_t>(t)] && !blockAt(t)) {
        seen[static_cast<std::size_t>(t)] = 1;
        stack.push_back(t);
      }
  }
  for (int i = 0; i < d.n; ++i)
    if (!has(p, i) && !seen[static_cast<std::size_t>(d.siteOf[static_cast<std::size_t>(i)])])
      return true;
  return false;
}

long peakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, ruleName = "row";
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--rules") && a + 1 < argc)
      ruleName = argv[++a];
    else if (file.empty() && argv[a][0] != '-')
      file = argv[a];
    else {
      std::fprintf(stderr, "usage: bench_naive_bfs FILE [--rules adjacent|physical|row]\n");
      return 2;
    }
  }
  const Rules rules = ruleName == "adjacent"   ? Rules::Adjacent
                      : ruleName == "physical" ? Rules::Physical
                                               : Rules::Row;
  if (file.empty() || (ruleName != "adjacent" && ruleName != "physical" && ruleName != "row")) {
    std::fprintf(stderr, "usage: bench_naive_bfs FILE [--rules adjacent|physical|row]\n");
    return 2;
  }
  ShapeMap shape;
  try {
    shape = cairn::geometry::readShapeFile(file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_naive_bfs: %s\n", e.what());
    return 2;
  }
  if (shape.size() > 64 || shape.empty()) {
    std::fprintf(stderr, "bench_naive_bfs: %zu cells; this peer handles 1 to 64\n", shape.size());
    return 2;
  }
  const Design d = prepare(shape);

  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t initial = std::uint64_t{1} << shape.indexOf({0, 0});
  std::unordered_set<std::uint64_t> seen{initial};
  std::deque<std::uint64_t> queue{initial};
  std::uint64_t transitions = 0, deadEnds = 0, blocked = 0, trappedStates = 0;
  std::vector<char> fillSeen(static_cast<std::size_t>(d.w * d.h));
  std::vector<int> fillStack;
  while (!queue.empty()) {
    const std::uint64_t p = queue.front();
    queue.pop_front();
    bool any = false, isBlocked = false;
    for (int i = 0; i < d.n; ++i) {
      if (!has(p, i) && blockedAt(d, p, i)) isBlocked = true;
      if (!attachable(d, rules, p, i)) continue;
      any = true;
      ++transitions;
      const std::uint64_t q = p | (std::uint64_t{1} << i);
      if (seen.insert(q).second) queue.push_back(q);
    }
    if (!any && p != d.all) ++deadEnds;
    if (isBlocked) ++blocked;
    if (trapped(d, p, fillSeen, fillStack)) ++trappedStates;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "{\"rules\": \"%s\", \"cells\": %d, \"states\": %zu, \"transitions\": %llu, "
      "\"violations\": {\"dead_end\": %llu, \"blocked\": %llu, \"trapped\": %llu}, "
      "\"seconds\": %.3f, \"states_per_s\": %.0f, \"peak_rss_kb\": %ld}\n",
      ruleName.c_str(), d.n, seen.size(), static_cast<unsigned long long>(transitions),
      static_cast<unsigned long long>(deadEnds), static_cast<unsigned long long>(blocked),
      static_cast<unsigned long long>(trappedStates), seconds,
      seconds > 0 ? static_cast<double>(seen.size()) / seconds : 0.0, peakRssKb());
  return 0;
}
