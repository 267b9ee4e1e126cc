#pragma once
// Per-design tables that turn the lattice questions of SPEC §3 into a few word operations on
// CellBits: "which sites have a block to their north", "which rows already hold a block", "which
// empty sites can reach the outside". Built once per design and marker, then immutable, so rule
// sets and the explorer share them across threads without locking.
//
// Index geometry: cells are numbered row-major (ShapeMap::cells()), so the east neighbour of cell i
// is always i + 1, and the north neighbour is i + d where d depends on the cells between them.
// North and south are stored as short lists of (shift, mask) groups, one per distinct d: a
// rectangle needs one group each, an irregular outline a few more.
//
// Every mask is stored with kMaxWords words (zero beyond words()), so any width K from words() up
// to kMaxWords can read it; the templates take K from the caller.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/CellBits.h"

namespace cairn::verifier {

// Largest design the exhaustive verifier accepts, in cells (8 words of P).
inline constexpr std::size_t kMaxVerifierCells = 512;
inline constexpr std::size_t kMaxWords = kMaxVerifierCells / 64;

// The width the explorer and the built-in rule sets use for a design of `cells` cells: 1, 2, 3, 4
// or 8 words (three, not four, for 129-192 cells: the explicit search then moves and sorts
// 24-byte keys instead of 32-byte ones). Throws std::length_error beyond kMaxVerifierCells.
std::size_t paddedWordsFor(std::size_t cells);

// For each site, whether the block beyond each face is in P.
template <std::size_t K>
struct Neighbours {
  CellBits<K> north, south, east, west;
  CellBits<K> vertical() const { return north | south; }
  CellBits<K> horizontal() const { return east | west; }
  CellBits<K> any() const { return vertical() | horizontal(); }
  // Sites with blocks on two opposite sides (before removing P itself).
  CellBits<K> opposite() const { return (north & south) | (east & west); }
};

class DesignMasks {
 public:
  using Mask = std::array<Word, kMaxWords>;

  // \pre the design is non-empty. Throws std::length_error beyond kMaxVerifierCells.
  explicit DesignMasks(const geometry::ShapeMap& design);

  std::size_t cells() const { return cells_; }
  // Words per cell set: paddedWordsFor(cells()).
  std::size_t words() const { return words_; }
  std::size_t markerIndex() const { return marker_; }

  // Every design cell.
  template <std::size_t K>
  CellBits<K> all() const {
    return load<K>(all_);
  }
  // Design cells from which a robot steps straight to the outside: on the bounding box's edge, or
  // next to an empty cell that is 4-connected through empty cells to the outside of the box.
  template <std::size_t K>
  CellBits<K> exteriorSeeds() const {
    return load<K>(seeds_);
  }

  // The design cells c whose neighbour c + step(d) is a design cell in `p`.
  template <std::size_t K>
  CellBits<K> towards(geometry::Direction d, const CellBits<K>& p) const {
    switch (d) {
      case geometry::Direction::East:
        return p.shiftedDown(1) & load<K>(east_);
      case geometry::Direction::West:
        return p.shiftedUp(1) & load<K>(west_);
      case geometry::Direction::North:
        return vertical<K, true>(north_, oneWord_.north, p);
      case geometry::Direction::South:
        return vertical<K, false>(south_, oneWord_.south, p);
    }
    return {};
  }
  template <std::size_t K>
  Neighbours<K> neighbours(const CellBits<K>& p) const {
    return {vertical<K, true>(north_, oneWord_.north, p),
            vertical<K, false>(south_, oneWord_.south, p), p.shiftedDown(1) & load<K>(east_),
            p.shiftedUp(1) & load<K>(west_)};
  }
  // Design cells with at least one neighbour in `p`.
  template <std::size_t K>
  CellBits<K> adjacentTo(const CellBits<K>& p) const {
    return neighbours(p).any();
  }

  // Sites of S \ p with blocks of `p` on two opposite sides (SPEC §3 `blocked`, Fig. 2A).
  template <std::size_t K>
  CellBits<K> blockedSites(const CellBits<K>& p) const {
    return andNot(neighbours(p).opposite(), p);
  }

  // The union of the rows (maximal runs of design cells along x, SPEC §3 `row`) that contain a
  // cell of `p`; likewise for columns (runs along y).
  template <std::size_t K>
  CellBits<K> rowsHit(const CellBits<K>& p) const {
    return runsHit<K>(rowRuns_, p);
  }
  template <std::size_t K>
  CellBits<K> columnsHit(const CellBits<K>& p) const {
    return runsHit<K>(columnRuns_, p);
  }

  // The sites of the design outside `p` that are not 4-connected, through cells outside `p`, to
  // the outside of the bounding box (SPEC §3 `trapped`). Empty cells of the design's holes count
  // as passable, so this is exact for invalid designs too.
  template <std::size_t K>
  CellBits<K> unreachable(const CellBits<K>& p) const {
    return unreachableAmong(p, andNot(all<K>(), p));
  }
  // unreachable(p) & targets, which stops spreading from the outside once every target is
  // reached. \pre targets ⊆ all() \ p
  template <std::size_t K>
  CellBits<K> unreachableAmong(const CellBits<K>& p, const CellBits<K>& targets) const {
    const CellBits<K> free = andNot(all<K>(), p);
    CellBits<K> reached = exteriorSeeds<K>() & free;
    while (andNot(targets, reached).any()) {
      CellBits<K> next = reached | (adjacentTo(reached) & free);
      for (const Mask& h : holeBorders_) {
        const CellBits<K> border = load<K>(h);
        if (next.intersects(border)) next |= border & free;
      }
      if (next == reached) return andNot(targets, reached);
      reached = next;
    }
    return {};
  }

  // V - E + F of `p`'s cells taken as closed unit squares, so that two cells touch when they
  // share an edge or only a corner: the number of 8-connected pieces of p less the number of
  // bounded 4-connected regions of the plane outside p (the (8, 4) Euler number of digital
  // topology). \pre n == neighbours(p)
  //
  // As a sum over cells, pairs and 2 x 2 windows (inclusion and exclusion over the corners, each
  // corner being shared by the four cells of one window):
  //   |p| - (pairs beside each other) - (pairs above each other) - (diagonal pairs)
  //       + (windows holding three cells of p) + 3 (windows holding four).
  // A window holds three cells of p only if it holds three design cells: such windows are found
  // by their south-west cell when all four are design cells, and otherwise (an inner corner of
  // the outline or of a design hole) by the corner cell of the three.
  template <std::size_t K>
  int eulerCharacteristic(const CellBits<K>& p, const Neighbours<K>& n) const {
    const CellBits<K> ne = vertical<K, true>(northEast_, oneWord_.northEast, p);
    const CellBits<K> nw = vertical<K, true>(northWest_, oneWord_.northWest, p);
    const CellBits<K> full = load<K>(fullWindows_);
    // The window above and to the right of cell a: a, a + E, a + N and a + NE in p.
    const CellBits<K> a = p & full, b = n.east & full, c = n.north & full, d = ne & full;
    const CellBits<K> odd = a ^ b ^ c ^ d;
    const CellBits<K> twoOrMore = (a & b) | (c & d) | ((a ^ b) & (c ^ d));
    int chi = count(p) - count(p & n.east) - count(p & n.north) - count(p & ne) - count(p & nw) +
              count(odd & twoOrMore) + 3 * count(a & b & c & d);
    if (hasInnerCorners_) {
      chi += count(p & n.east & n.north & load<K>(innerCorners_[0])) +
             count(p & n.west & n.north & load<K>(innerCorners_[1])) +
             count(p & n.east & n.south & load<K>(innerCorners_[2])) +
             count(p & n.west & n.south & load<K>(innerCorners_[3]));
    }
    return chi;
  }

  // unreachable(p).any(), for a 4-connected `p` (every structure the explorer reaches from the
  // marker: each attached block borders P). \pre n == neighbours(p); p is 4-connected
  //
  // Why the shortcut is exact. The flood of unreachable() spreads through the design sites
  // outside p, through the design's holes (a hole is a 4-connected region of empty cells, never
  // in p, joining every design cell beside it) and starts at the design cells beside the outside
  // (the box's edge, or an empty region joined to it): so a site it does not reach has no
  // 4-connected path outside p to beyond the bounding box (the first cell of such a path that
  // is outside the design and joined to the outside has a design cell before it, which is a
  // seed; the flood follows the path back from there). A 4-connected p is one 8-connected piece,
  // so eulerCharacteristic(p) == 1 - (bounded 4-connected regions outside p); when it is 1, the
  // plane outside p is one 4-connected region, reaching beyond the box, and every site of S \ p
  // lies in it: none is unreachable. This holds for every design (holes, one-cell gaps, concave
  // outlines, any width), as nothing above depends on the outline. A characteristic other than
  // 1 proves nothing either way (the region p encloses may hold only cells of a design hole), so
  // the flood decides then.
  template <std::size_t K>
  bool anyUnreachableConnected(const CellBits<K>& p, const Neighbours<K>& n) const {
    if (!mayTrap(p, n)) return false;
    if (eulerCharacteristic(p, n) == 1) return false;
    return unreachable(p).any();
  }

  // false only when unreachable(p) is empty; for any p. \pre n == neighbours(p)
  //
  // A design without holes: every cell outside it is joined to the outside of the box through
  // cells outside the design, so a region of sites that cannot reach the outside is a bounded
  // 4-connected region C of design cells outside p, none of them a seed. Each face of C's cells
  // borders C or p. C's topmost row's westmost cell has p to its north and west (its neighbours
  // there are outside C, so in p, so design cells), and likewise the other three corners of C:
  // some free non-seed site has blocks north and west of it, some north and east, some south
  // and west, some south and east (one site may be all four). Most structures lack one of them,
  // and the test is a few word operations on the neighbour masks the caller holds, where the
  // Euler characteristic counts a dozen sets. With design holes, C may hold hole cells (its
  // corners among them): only the flood's own first test is made then, that some free site is
  // not a seed.
  template <std::size_t K>
  bool mayTrap(const CellBits<K>& p, const Neighbours<K>& n) const {
    const CellBits<K> inner = andNot(andNot(all<K>(), p), exteriorSeeds<K>());
    if (hasHoles_) return inner.any();
    const CellBits<K> north = inner & n.north, south = inner & n.south;
    const bool nw = (north & n.west).any(), ne = (north & n.east).any();
    const bool sw = (south & n.west).any(), se = (south & n.east).any();
    // Combined without branches: each test alone holds for a large share of states, in no order
    // a branch predictor could learn.
    return nw & ne & sw & se;
  }

  // The row (column) of design cell i as a cell set of words() words, for explanations.
  CellSetView rowOf(std::size_t i) const { return {{rowRuns_[rowOf_[i]].data(), words_}}; }
  CellSetView columnOf(std::size_t i) const { return {{columnRuns_[columnOf_[i]].data(), words_}}; }
  std::size_t rowCount() const { return rowRuns_.size(); }
  std::size_t columnCount() const { return columnRuns_.size(); }

 private:
  struct Group {
    Mask mask{};
    std::uint32_t shift = 0;
  };
  // One group of a one-word design (oneWord_).
  struct OneWordGroup {
    Word mask = 0;  // 0 when the direction has no group: no cell has that neighbour
    std::uint32_t shift = 0;
  };

  template <std::size_t K>
  static CellBits<K> load(const Mask& m) {
    static_assert(K <= kMaxWords);
    CellBits<K> b;
    for (std::size_t i = 0; i < K; ++i) b.w[i] = m[i];
    return b;
  }
  // North: the neighbour of cell i is i + shift; south: i - shift. `one` is the same groups as
  // oneWord_ holds them, read instead when it is valid.
  template <std::size_t K, bool North>
  CellBits<K> vertical(const std::vector<Group>& groups, const OneWordGroup& one,
                       const CellBits<K>& p) const {
    if constexpr (K == 1) {
      if (oneWord_.valid)
        return CellBits<1>{{(North ? p.w[0] >> one.shift : p.w[0] << one.shift) & one.mask}};
    }
    CellBits<K> r;
    for (const Group& g : groups)
      r |= (North ? p.shiftedDown(g.shift) : p.shiftedUp(g.shift)) & load<K>(g.mask);
    return r;
  }
  template <std::size_t K>
  static int count(const CellBits<K>& b) {
    return static_cast<int>(b.count());
  }
  template <std::size_t K>
  static CellBits<K> runsHit(const std::vector<Mask>& runs, const CellBits<K>& p) {
    CellBits<K> r;
    for (const Mask& run : runs) {
      const CellBits<K> m = load<K>(run);
      const Word hit = Word{0} - static_cast<Word>(p.intersects(m));
      for (std::size_t i = 0; i < K; ++i) r.w[i] |= m.w[i] & hit;
    }
    return r;
  }

  std::size_t cells_ = 0;
  std::size_t words_ = 0;
  std::size_t marker_ = 0;
  Mask all_{}, seeds_{}, east_{}, west_{};
  std::vector<Group> north_, south_;
  std::vector<Group> northEast_, northWest_;  // diagonal neighbours, as north_
  // The groups of a one-word design that needs at most one per direction (every
  // rectangle, among others): one shift and one mask each, read without the loop over groups,
  // its bounds and its test for shifts of a whole word. The explorer computes the neighbour
  // masks and the Euler characteristic of every state from them. Only for one word: on wider
  // keys a branch of this kind cost more than the loop (tried on a 171-cell L).
  struct {
    bool valid = false;
    OneWordGroup north, south, northEast, northWest;
  } oneWord_;
  // Cells a with a + E, a + N and a + NE in the design (the 2 x 2 windows of four design cells).
  Mask fullWindows_{};
  // Design cells o with o + x and o + y in the design but not o + x + y, for (x, y) = (E, N),
  // (W, N), (E, S), (W, S): the windows of exactly three design cells, by their corner cell.
  std::array<Mask, 4> innerCorners_{};
  bool hasInnerCorners_ = false;
  std::vector<Mask> rowRuns_, columnRuns_;
  std::vector<std::size_t> rowOf_, columnOf_;  // run index of each cell
  std::vector<Mask> holeBorders_;              // design cells next to each enclosed empty region
  // !holeBorders_.empty(), kept as a flag because mayTrap() reads it for every state: one load
  // where empty() is two and a compare (about 5 instructions a state, 0.8 % of a `row` search).
  bool hasHoles_ = false;
};

}  // namespace cairn::verifier
