#include "verifier/rules/Alg1.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "verifier/Alg1Step.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/SiteKernel.h"
#include "verifier/rules/Alg1Circuit.h"

namespace cairn::verifier {

using geometry::Cell;
using geometry::Pose;

bool alg1StartOutsideEveryStructure(const geometry::ShapeMap& design, Cell site) {
  geometry::Box box = design.bounds();
  box = {box.minX - 1, box.minY - 1, box.maxX + 1, box.maxY + 1};
  if (!box.contains(site)) return true;
  const int w = box.width(), h = box.height();
  std::vector<char> seen(static_cast<std::size_t>(w) * h, 0);
  const auto at = [&](Cell c) -> char& {
    return seen[static_cast<std::size_t>(c.y - box.minY) * w + (c.x - box.minX)];
  };
  std::vector<Cell> stack{{box.minX, box.minY}};
  at(stack.back()) = 1;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    if (c == site) return true;
    for (geometry::Direction d : geometry::kDirections) {
      const Cell n = geometry::neighbour(c, d);
      if (!box.contains(n) || at(n) || design.contains(n)) continue;
      at(n) = 1;
      stack.push_back(n);
    }
  }
  return false;
}

namespace {

// The 1B/1C union of Alg1Rules::anyStart, found with word operations on cell sets instead of a
// walk, for designs the explicit search takes (at most kMaxVerifierCells cells).
//
// Why masks suffice. Take a contour pose r = (s, h) on a design site s that is an end of row
// (E, see anyStart), and walk back from it over poses that are no event (neither E nor an inner
// corner on a design site). The perimeter step's inverse looks at the two cells behind a pose:
// with the cell behind it occupied the pose before is a right turn on the same site; with that
// cell empty and the one behind-left occupied it is a straight step from behind; with both empty
// it rounds a corner (an E). A straight step onto a site is an E when that site is off the
// design, and a right turn off the design is no event, but every way onto such a site is an E.
// So the look back ends at an inner corner on a design site exactly when the cells behind s
// along -h are empty design sites with a block on their left, up to one whose cell behind
// holds a block. In a row of such sites along h (a "run": empty design sites with a block on
// their left, each the h-neighbour of the one before), only the last can be an event: it is an
// inner corner when the site beyond it holds a block, else an end of row. The first site of a
// run is a "seed" when the cell behind it holds a block. Hence, for each heading h:
//   sites_h = { last site f of a run : the site beyond f holds a block, or the run has no seed }.
// The poses on a site of the unbounded empty region with a block on their left are exactly the
// outer contour (one orbit of the perimeter step, docs/rules-alg1-alg2.md), so the union is the
// union of sites_h over the four headings, less the trapped sites (DesignMasks::unreachable).
//
// Each heading is computed as "east with its block to the north" in the design rotated so that
// h points east: there a run is a stretch of consecutive bits (cells are row-major), and the
// runs with a seed are filled from their seeds by one carry-propagating addition. The rotations
// keep orientation, so the left side stays the north. Each thread keeps P in the three turned
// numberings and flips only the cells that differ from the P it held (states come in key order).
class SiteMasks {
 public:
  explicit SiteMasks(const geometry::ShapeMap& design)
      : masks_(design), cells_(design.size()), words_(paddedWordsFor(design.size())) {
    for (std::size_t i = 0; i < cells_; ++i) all_[i >> 6] |= Word{1} << (i & 63);
    const std::array<geometry::Direction, 4> headings = {
        geometry::Direction::East, geometry::Direction::North, geometry::Direction::West,
        geometry::Direction::South};
    for (std::size_t r = 0; r < 4; ++r) buildSpace(design, headings[r], spaces_[r]);
    turned_.resize(cells_);
    for (std::size_t i = 0; i < cells_; ++i)
      turned_[i] = {spaces_[1].to[i], spaces_[2].to[i], spaces_[3].to[i]};
  }

  std::size_t words() const { return words_; }

  // The sites of the union for P = `p` (its first words() words; the rest are zero).
  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p, std::uint64_t owner) const {
    struct Scratch {
      std::uint64_t owner = 0;
      std::array<Word, kMaxWords> held{};
      std::array<std::array<Word, kMaxWords>, 3> turned{};
    };
    thread_local Scratch scratch;
    if (scratch.owner != owner) scratch = Scratch{owner};
    for (std::size_t w = 0; w < K; ++w) {
      for (Word d = p.w[w] ^ scratch.held[w]; d != 0; d &= d - 1) {
        const std::array<std::uint16_t, 3>& t =
            turned_[w * 64 + static_cast<std::size_t>(std::countr_zero(d))];
        for (std::size_t r = 0; r < 3; ++r)
          scratch.turned[r][t[r] >> 6] ^= Word{1} << (t[r] & 63);
      }
      scratch.held[w] = p.w[w];
    }
    const CellBits<K> all = load<K>(all_);
    CellBits<K> out = eastSites(spaces_[0], all, p);
    for (std::size_t r = 1; r < 4; ++r) {
      const std::vector<std::uint16_t>& from = spaces_[r].from;
      eastSites(spaces_[r], all, load<K>(scratch.turned[r - 1]))
          .forEach([&](std::size_t j) { out.set(from[j]); });
    }
    // Sites not reached from outside are on contours of their own, which no robot enters.
    if (andNot(out, masks_.exteriorSeeds<K>()).any())
      out = andNot(out, masks_.unreachableAmong(p, out));
    return out;
  }

 private:
  using Mask = DesignMasks::Mask;
  struct Group {
    Mask mask{};
    std::uint32_t shift = 0;
  };
  // The design turned so that `heading` points east: the index there of each design cell (`to`)
  // and back (`from`), the cells with a neighbour east and west there, and the north neighbours
  // as (index offset, cells) groups, as DesignMasks stores them.
  struct Space {
    std::vector<std::uint16_t> to, from;
    Mask east{}, west{};
    std::vector<Group> north;
  };

  void buildSpace(const geometry::ShapeMap& design, geometry::Direction heading, Space& s) {
    const auto turn = [heading](Cell c) -> Cell {
      switch (heading) {
        case geometry::Direction::East: return c;
        case geometry::Direction::North: return {c.y, -c.x};
        case geometry::Direction::West: return {-c.x, -c.y};
        case geometry::Direction::South: return {-c.y, c.x};
      }
      return c;
    };
    const auto& cells = design.cells();
    std::vector<std::uint16_t> order(cells_);
    for (std::size_t i = 0; i < cells_; ++i) order[i] = static_cast<std::uint16_t>(i);
    std::sort(order.begin(), order.end(), [&](std::uint16_t a, std::uint16_t b) {
      return geometry::rowMajorLess(turn(cells[a]), turn(cells[b]));
    });
    s.from = order;
    s.to.assign(cells_, 0);
    for (std::size_t j = 0; j < cells_; ++j) s.to[order[j]] = static_cast<std::uint16_t>(j);
    // East there is `heading` here, north there is its left here.
    const geometry::Direction left = geometry::leftOf(heading);
    for (std::size_t j = 0; j < cells_; ++j) {
      const Cell c = cells[order[j]];
      if (design.contains(geometry::neighbour(c, heading))) setBit(s.east, j);
      if (design.contains(geometry::neighbour(c, geometry::opposite(heading)))) setBit(s.west, j);
      const int n = design.indexOf(geometry::neighbour(c, left));
      if (n < 0) continue;
      const std::uint32_t shift = s.to[static_cast<std::size_t>(n)] - static_cast<std::uint32_t>(j);
      auto g = std::find_if(s.north.begin(), s.north.end(),
                            [shift](const Group& x) { return x.shift == shift; });
      if (g == s.north.end()) g = s.north.insert(s.north.end(), Group{{}, shift});
      setBit(g->mask, j);
    }
  }

  static void setBit(Mask& m, std::size_t i) { m[i >> 6] |= Word{1} << (i & 63); }

  template <std::size_t K>
  static CellBits<K> load(const Mask& m) {
    CellBits<K> b;
    for (std::size_t i = 0; i < K; ++i) b.w[i] = m[i];
    return b;
  }

  // sites_h of the class comment for the heading that points east in `s`, with P = p there.
  template <std::size_t K>
  static CellBits<K> eastSites(const Space& s, const CellBits<K>& all, const CellBits<K>& p) {
    CellBits<K> wallNorth;  // sites whose north neighbour holds a block
    for (const Group& g : s.north) {
      // Rows of fewer than 64 cells give shifts within a word: straight-line code, where the
      // general shift tests its word and bit offsets word by word.
      CellBits<K> d;
      if (g.shift < 64) {
        for (std::size_t i = 0; i + 1 < K; ++i)
          d.w[i] = (p.w[i] >> g.shift) | (p.w[i + 1] << (64 - g.shift));
        d.w[K - 1] = p.w[K - 1] >> g.shift;
      } else {
        d = p.shiftedDown(g.shift);
      }
      for (std::size_t i = 0; i < K; ++i) wallNorth.w[i] |= d.w[i] & g.mask[i];
    }
    const CellBits<K> east = load<K>(s.east), west = load<K>(s.west);
    const CellBits<K> run = andNot(all, p) & wallNorth;        // sites of runs
    const CellBits<K> links = run & run.shiftedDown(1) & east;  // the run goes on east
    const CellBits<K> last = andNot(run, links);
    const CellBits<K> seeds = run & p.shiftedUp(1) & west;      // a block behind (west)
    const CellBits<K> beyond = p.shiftedDown(1) & east;         // a block ahead (east)
    // Adding a seed's bit to `links` carries through its run's links to the run's last site;
    // runs hold at most one seed (their first site), so the carries never meet.
    CellBits<K> seeded;
    Word carry = 0;
    for (std::size_t i = 0; i < K; ++i) {
      const Word a = links.w[i] + seeds.w[i];
      const Word b = a + carry;
      carry = static_cast<Word>(a < links.w[i]) | static_cast<Word>(b < a);
      seeded.w[i] = b ^ links.w[i];
    }
    return andNot(last, andNot(seeded, beyond));
  }

  DesignMasks masks_;
  std::size_t cells_, words_;
  Mask all_{};
  std::array<Space, 4> spaces_;
  std::vector<std::array<std::uint16_t, 3>> turned_;  // each cell's index in spaces 1-3
};

// The 1B/1C union of Alg1Rules::anyStart, kept from one call to the next instead of found anew:
// the explorer asks for states in key order, and consecutive ones differ in a few blocks.
//
// What is reused, and why that is exact. SiteMasks' argument (its class comment) makes the union
// local along lines: for a heading h, whether a site s is chosen through a pose facing h depends
// only on the line of sites along h through s (which are empty design sites, which hold blocks)
// and on the line beside it to the left of h (which hold blocks); the union is then the union of
// the four headings' sites less the trapped ones. So the sites one line gives for one heading are
// a function of two lines of P, and a line whose two lines of P are the same as in the previous
// call keeps the previous call's sites. Each call flips, one at a time, the blocks that differ
// from the P held, and marks the lines each flip can change as the other blocks stand at that
// moment: for each heading the block's own line, and the line to its right (whose left line it
// is) when the site there is an empty design site, since a line reads its left line only where
// its own site is one. A flip leaves the sites of every line it does not mark as they were, so
// after the last flip the marked lines are the only ones whose sites can differ from the previous
// call's. Only those are recomputed: one word each, with the run/seed/addition of
// SiteMasks::eastSites on a row or column of the bounding box, which is why the box, with a margin
// site each side, must fit a word (fits()). Each heading's sites are kept as a cell set, its bits
// flipped where a line's sites change; the union is the four sets' OR.
//
// Trapped sites. The lines also choose sites on the contours of empty regions that P encloses,
// which no robot enters. Such a region exists exactly when P has a hole: for a 4-connected P (the
// explorer's structures: every attachment borders P) the Euler characteristic of P's cells as
// closed squares, V - E + F, is 1 - (number of holes), and a hole of that union is a 4-connected
// region of empty sites cut off from the outside. The characteristic is kept by the same flips
// (each block changes it by what its eight neighbours say), and only when it is not 1 are the
// trapped sites removed, by DesignMasks' flood. \pre P is 4-connected and holds the marker (for a
// P of several pieces the walk follows the contour of one piece only, these lines every piece's).
class LineSites {
 public:
  // The lines hold DesignMasks (for the trapped flood), which take the explicit search's designs
  // only; larger designs (the symbolic engines', the simulator's) keep the walk.
  static bool fits(const geometry::ShapeMap& design) {
    const geometry::Box box = design.bounds();
    return box.width() + 2 <= 64 && box.height() + 2 <= 64 && design.size() <= kMaxVerifierCells;
  }

  // \pre fits(design)
  explicit LineSites(const geometry::ShapeMap& design)
      : masks_(design),
        cells_(design.size()),
        words_(wordsFor(design.size())),
        paddedWords_(paddedWordsFor(design.size())) {
    const geometry::Box box = design.bounds();
    const int width = box.width(), height = box.height();
    cellAt_.assign(64 * 64, -1);
    at_.resize(cells_);
    flips_.resize(cells_);
    for (std::size_t i = 0; i < cells_; ++i) {
      const Cell c = design.cells()[i];
      const unsigned x = static_cast<unsigned>(c.x - box.minX + 1);
      const unsigned y = static_cast<unsigned>(c.y - box.minY + 1);
      at_[i] = {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y)};
      flips_[i] = {Word{1} << x, Word{1} << (63 - x), Word{1} << y, Word{1} << (63 - y)};
      cellAt_[y * 64 + x] = static_cast<std::int16_t>(i);
      design_[kEast][y] |= Word{1} << x;
      design_[kWest][y] |= Word{1} << (63 - x);
      design_[kNorth][x] |= Word{1} << y;
      design_[kSouth][x] |= Word{1} << (63 - y);
    }
    const Word rows = ((Word{1} << height) - 1) << 1, columns = ((Word{1} << width) - 1) << 1;
    real_ = {rows, rows, columns, columns};
  }

  std::size_t words() const { return paddedWords_; }

  // The union for P = `p`, K words wide. `owner` names the rule set, for the per-thread state.
  // \pre as the class comment says
  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p, std::uint64_t owner) const {
    CellBits<K> out;
    if (chosen(p.w.data(), out.w.data(), std::min(K, words_), owner) == 1) return out;
    // P has a hole: drop the sites on its enclosed contours.
    return andNot(out, masks_.unreachableAmong(p, out));
  }

 private:
  // The four headings' union for the `words` words at `p` (the rest zero) into as many at
  // `out`; returns P's Euler characteristic. \pre words <= words_
  int chosen(const Word* p, Word* out, std::size_t words, std::uint64_t owner) const {
    struct Scratch {
      std::uint64_t owner = 0;
      std::array<std::array<Word, 64>, 4> lines{}, chosen{};
      std::array<Word, kMaxWords> held{};
      std::array<std::array<Word, kMaxWords>, 4> sites{};  // each heading's chosen sites
      int euler = 0;  // V - E + F of the held P (0 for no block)
    };
    thread_local Scratch tls;
    Scratch& s = tls;
    if (s.owner != owner) {
      s = Scratch{};
      s.owner = owner;
    }
    Word* const east = s.lines[kEast].data();
    Word* const west = s.lines[kWest].data();
    Word* const north = s.lines[kNorth].data();
    Word* const south = s.lines[kSouth].data();
    const Word* const rows = design_[kEast].data();
    Word dirtyEast = 0, dirtyWest = 0, dirtyNorth = 0, dirtySouth = 0;
    int euler = s.euler;
    for (std::size_t w = 0; w < words; ++w) {
      const Word now = p[w];
      for (Word d = now ^ s.held[w]; d != 0; d &= d - 1) {
        const std::size_t i = w * 64 + static_cast<std::size_t>(std::countr_zero(d));
        const auto [x, y] = at_[i];
        const Flip& f = flips_[i];
        // The rows below, through and above the block (it is left out where it would count).
        const Word below = east[y - 1], row = east[y], above = east[y + 1];
        const unsigned around = static_cast<unsigned>((below >> (x - 1)) & 7) |
                                static_cast<unsigned>((row >> (x - 1)) & 5) << 3 |
                                static_cast<unsigned>((above >> (x - 1)) & 7) << 6;
        const int change = kEuler[around];
        euler += (now & d & (Word{0} - d)) != 0 ? change : -change;  // adding or removing
        east[y] = row ^ f.x;
        west[y] ^= f.reversedX;
        north[x] ^= f.y;
        south[x] ^= f.reversedY;
        // The lines this flip can change, as the other blocks stand now (a flip that changes
        // no line's sites at the time it is made leaves them as they were, whatever follows):
        // its own line in each space, and the line on its right where the site there is an
        // empty design site (a line reads the line on its left only through `run`).
        const Word openBelow = rows[y - 1] & ~below, openRow = rows[y] & ~row,
                   openAbove = rows[y + 1] & ~above;
        const auto when = [](Word open) { return Word{0} - static_cast<Word>(open != 0); };
        dirtyEast |= f.y | ((f.y >> 1) & when(openBelow & f.x));
        dirtyWest |= f.y | ((f.y << 1) & when(openAbove & f.x));
        dirtyNorth |= f.x | ((f.x << 1) & when(openRow & (f.x << 1)));
        dirtySouth |= f.x | ((f.x >> 1) & when(openRow & (f.x >> 1)));
      }
      s.held[w] = now;
    }
    s.euler = euler;
    // Each heading's lines in code of its own, so that its offsets are constants.
    const auto recompute = [&]<std::size_t k>(std::integral_constant<std::size_t, k>, Word dirty) {
      const Word* const lines = s.lines[k].data();
      const Word* const design = design_[k].data();
      Word* const chosen = s.chosen[k].data();
      Word* const sites = s.sites[k].data();
      for (Word d = dirty & real_[k]; d != 0; d &= d - 1) {
        const std::size_t j = static_cast<std::size_t>(std::countr_zero(d));
        const Word now = lineSites(lines[j], lines[j + kLeft[k]], design[j]);
        Word change = now ^ chosen[j];
        if (change == 0) continue;
        chosen[j] = now;
        do {
          const std::size_t i = static_cast<std::size_t>(
              cellAt(k, j, static_cast<unsigned>(std::countr_zero(change))));
          sites[i >> 6] ^= Word{1} << (i & 63);
          change &= change - 1;
        } while (change != 0);
      }
    };
    recompute(std::integral_constant<std::size_t, kEast>{}, dirtyEast);
    recompute(std::integral_constant<std::size_t, kWest>{}, dirtyWest);
    recompute(std::integral_constant<std::size_t, kNorth>{}, dirtyNorth);
    recompute(std::integral_constant<std::size_t, kSouth>{}, dirtySouth);
    for (std::size_t w = 0; w < words; ++w)
      out[w] = s.sites[kEast][w] | s.sites[kWest][w] | s.sites[kNorth][w] | s.sites[kSouth][w];
    return euler;
  }

  // The four headings' spaces: east and west along the rows (west with the bits reversed, so that
  // the heading runs towards higher bits in each), north and south along the columns.
  static constexpr std::size_t kEast = 0, kWest = 1, kNorth = 2, kSouth = 3;
  // The line on each heading's left: north of a row, south of it, west of a column, east of it.
  static constexpr std::array<std::ptrdiff_t, 4> kLeft = {1, -1, -1, 1};

  // SiteMasks::eastSites on one line: bits run along the heading, `left` is the line of P on its
  // left, `design` the line's design cells; the margin bits are zero in all three.
  static Word lineSites(Word line, Word left, Word design) {
    const Word run = design & ~line & left;  // empty design sites with a block on the left
    const Word links = run & (run >> 1);     // the run goes on ahead
    const Word seeds = run & (line << 1);    // a block behind
    const Word seeded = (links + seeds) ^ links;
    return run & ~links & ((line >> 1) | ~seeded);  // last sites: a block beyond, or no seed
  }

  int cellAt(std::size_t k, std::size_t line, unsigned bit) const {  // inlined, k a constant
    switch (k) {
      case kEast:
        return cellAt_[line * 64 + bit];
      case kWest:
        return cellAt_[line * 64 + (63 - bit)];
      case kNorth:
        return cellAt_[bit * 64 + line];
      default:
        return cellAt_[(63 - bit) * 64 + line];
    }
  }

  // What adding a block changes V - E + F by, given its eight neighbours: bits 0-2 the row below
  // (west to east), 3 and 5 west and east (4, the block itself, is ignored), 6-8 the row above. It
  // adds one face, the edges not shared with a block beside it, and the corners no neighbour
  // already has.
  static constexpr std::array<std::int8_t, 512> kEuler = [] {
    std::array<std::int8_t, 512> t{};
    for (unsigned n = 0; n < 512; ++n) {
      const auto has = [n](unsigned b) { return (n >> b & 1u) != 0; };
      const int sides = has(1) + has(3) + has(5) + has(7);
      const int corners = !(has(0) || has(1) || has(3)) + !(has(1) || has(2) || has(5)) +
                          !(has(3) || has(6) || has(7)) + !(has(5) || has(7) || has(8));
      t[n] = static_cast<std::int8_t>(corners - (4 - sides) + 1);
    }
    return t;
  }();

  DesignMasks masks_;
  std::size_t cells_, words_, paddedWords_;
  std::array<std::array<Word, 64>, 4> design_{};
  std::array<Word, 4> real_{};  // the lines of each space that hold design cells
  struct At {
    std::uint8_t x, y;  // a design cell's bit in its row and in its column (box + 1)
  };
  std::vector<At> at_;
  struct Flip {
    Word x, reversedX, y, reversedY;  // a design cell's bit in its row and column, each way
  };
  std::vector<Flip> flips_;
  std::vector<std::int16_t> cellAt_;  // design index at (y * 64 + x), -1 off the design
};

// Also a SiteKernel at the explorer's widths, though the sites are not made from the neighbour
// masks: through it the model takes its mask rule sets' checks, whose trapped test floods only
// when P's Euler characteristic allows an enclosed region (P is 4-connected: every site the
// robots attach at has a block on its left), where the plain check floods every state.
class Alg1Rules final : public RuleSet,
                        public SiteKernel<1>,
                        public SiteKernel<2>,
                        public SiteKernel<3>,
                        public SiteKernel<4>,
                        public SiteKernel<8> {
 public:
  // `start` is set for 1A only.
  Alg1Rules(const geometry::ShapeMap& design, std::optional<Pose> start,
            Alg1Union method = Alg1Union::BySize)
      : design_(design), start_(start) {
    const geometry::Box box = design_.bounds();
    crossStretches_ = method == Alg1Union::WalkCrossing ||
                      (method == Alg1Union::BySize &&
                       std::max(box.width(), box.height()) >= kLongSide);
    if (start_) startAlwaysOutside_ = alg1StartOutsideEveryStructure(design_, start_->site);
    if (!start_ && method == Alg1Union::Lines && !LineSites::fits(design_))
      throw std::invalid_argument(
          "alg1: the union by lines needs a bounding box of at most 62 x 62 sites and at most " +
          std::to_string(kMaxVerifierCells) + " cells");
    if (!start_ && (method == Alg1Union::Masks ||
                    (method == Alg1Union::BySize && design_.size() <= kMasksUpTo)))
      siteMasks_ = std::make_unique<SiteMasks>(design_);
    else if (!start_ && (method == Alg1Union::Lines ||
                         (method == Alg1Union::BySize && LineSites::fits(design_))))
      lineSites_ = std::make_unique<LineSites>(design_);
    else
      buildGrid();
  }

  void attachable(CellSetView p, std::span<const std::uint8_t>, CellSetRef out) const override {
    out.clear();
    if (siteMasks_ || lineSites_) return unionAttachable(p, out);
    if (!start_) return crossStretches_ ? anyStart<true>(p, out) : anyStart<false>(p, out);
    const DesignWorld world{design_, p};
    const auto occupied = [&world](Cell c) { return world.occupied(c); };
    const Pose anchor = geometry::outerPoseBelow(design_.cells()[lowestBlock(p)]);
    if (!startAlwaysOutside_ && !onContour(*start_, anchor, occupied)) return;
    const Alg1Run run = runAlg1(Alg1Robot{*start_, false}, world);
    if (run.attachedAt) out.set(static_cast<std::size_t>(design_.indexOf(run.attachedAt->site)));
  }

  CellBits<1> kernelSites(const CellBits<1>& p, const Neighbours<1>&) const override {
    return sitesAt<1>(p);
  }
  CellBits<2> kernelSites(const CellBits<2>& p, const Neighbours<2>&) const override {
    return sitesAt<2>(p);
  }
  CellBits<3> kernelSites(const CellBits<3>& p, const Neighbours<3>&) const override {
    return sitesAt<3>(p);
  }
  CellBits<4> kernelSites(const CellBits<4>& p, const Neighbours<4>&) const override {
    return sitesAt<4>(p);
  }
  CellBits<8> kernelSites(const CellBits<8>& p, const Neighbours<8>&) const override {
    return sitesAt<8>(p);
  }

  // Cold path (replay): recomputes the robots' choice and names it.
  std::string refusal(CellSetView p, std::span<const std::uint8_t> protocol,
                      std::size_t site) const override {
    std::vector<Word> words(p.words.size(), 0);
    const CellSetRef chosen{words};
    attachable(p, protocol, chosen);
    std::string sites;
    for (std::size_t i = 0; i < design_.size(); ++i)
      if (CellSetView(chosen).test(i))
        sites += (sites.empty() ? "" : ", ") + geometry::toString(design_.cells()[i]);
    const std::string head =
        "no robot running Alg 1 attaches at " + geometry::toString(design_.cells()[site]) + ": ";
    if (start_)
      return head + (sites.empty()
                         ? "a robot entering at the marker's distinct edge circles "
                           "the structure without finding a site"
                         : "a robot entering at the marker's distinct edge attaches at " + sites);
    return head + (sites.empty()
                       ? "robots starting anywhere on the perimeter find no site"
                       : "robots starting anywhere on the perimeter attach only at " + sites);
  }

 private:
  // The union by SiteMasks or by lines, whichever the rule set holds, at its own width. Out of
  // line: inlined, its five instantiations made attachable() too large for the compiler to
  // inline the walk into it, which cost the walk's designs about a tenth of their CPU.
  [[gnu::noinline]] void unionAttachable(CellSetView p, CellSetRef out) const {
    switch (siteMasks_ ? siteMasks_->words() : lineSites_->words()) {
      case 1: return unionAt<1>(p, out);
      case 2: return unionAt<2>(p, out);
      case 3: return unionAt<3>(p, out);
      case 4: return unionAt<4>(p, out);
      default: return unionAt<8>(p, out);
    }
  }
  // `p` and `out` may have fewer words than K (bits beyond them are zero), not more than the
  // design's cells need.
  template <std::size_t K>
  void unionAt(CellSetView p, CellSetRef out) const {
    CellBits<K> bits;
    const std::size_t in = std::min(K, p.words.size()), back = std::min(K, out.words.size());
    for (std::size_t i = 0; i < in; ++i) bits.w[i] = p.words[i];
    const CellBits<K> sites = sitesAt<K>(bits);
    for (std::size_t i = 0; i < back; ++i) out.words[i] = sites.w[i];
  }

  // What attachable() writes for p, at width K, without the copies through views.
  template <std::size_t K>
  CellBits<K> sitesAt(const CellBits<K>& p) const {
    if (siteMasks_ && siteMasks_->words() == K) {
      if (p.none())
        throw std::logic_error("alg1: empty partial structure (the marker is always in P)");
      return siteMasks_->sites(p, id_);
    }
    if (lineSites_ && lineSites_->words() == K) return lineSites_->sites(p, id_);
    CellBits<K> out;
    attachable(CellSetView{std::span<const Word>(p.w.data(), K)}, {},
               CellSetRef{std::span<Word>(out.w.data(), K)});
    return out;
  }

  static std::size_t lowestBlock(CellSetView p) {
    // Cells are row-major from the south, so the first block is a southmost one.
    for (std::size_t w = 0; w < p.words.size(); ++w)
      if (p.words[w]) return w * 64 + static_cast<std::size_t>(std::countr_zero(p.words[w]));
    throw std::logic_error("alg1: empty partial structure (the marker is always in P)");
  }

  template <class Occupied>
  static bool onContour(Pose pose, Pose anchor, const Occupied& occupied) {
    Pose q = anchor;
    do {
      if (q == pose) return true;
      q = geometry::nextPose(q, occupied);
    } while (q != anchor);
    return false;
  }

  // The union, over every start pose q of the outer contour, of the site where a robot started
  // at (q, seen-row-start = false) attaches. Running each start separately costs O(N²) steps on
  // a contour of N poses. With the step's three tests at a pose q (alg1Step):
  //   I(q): the site ahead is occupied (an inner corner),
  //   E(q): end of row (an outer corner next, or the site ahead is not in the design),
  //   D(q): q's site is in the design,
  // a robot started at q attaches at q when D and I; otherwise it moves on with the flag still
  // false (it is then a robot started at the next pose, which the union covers anyway), or with
  // the flag just set when E (I and E exclude each other: an occupied site is in the design), and
  // then attaches at the first pose r after q with D(r) and (I(r) or E(r)). So the union is
  //   {q : D(q) and I(q)} ∪ {r : D(r), E(r), and the nearest pose before r (cyclically, r itself
  //                              after a full round) that has E, or D and I, has E}.
  // That needs one round of the contour: each end-of-row pose on a design site looks back to the
  // last event seen, and the first event of the round looks back to the last one.
  //
  // The walk reads a padded byte grid of the design's bounding box (bit 0: a design cell, bit 1:
  // occupied in P), one load per test and no coordinate arithmetic. Straight stretches where no
  // pose can add a site are crossed eight poses at a time (straightRun) when `Cross`: along rows
  // in the grid, along columns in a transposed copy of it. That pays only where such stretches
  // are long; on short ones the attempt costs more than the steps it saves. \pre p holds the
  // marker.
  template <bool Cross>
  void anyStart(CellSetView p, CellSetRef out) const {
    // One grid per thread (the rule set is shared by the explorer's threads), with the structure
    // it holds now. `p` is the structure the grid's occupied bits show: a grid taken over from
    // another rule set (or made new) starts from this design's empty grid and an empty `p`.
    struct Scratch {
      std::uint64_t owner = 0;
      std::vector<std::uint8_t> grid, columns;
      std::vector<Word> p;
    };
    thread_local Scratch scratch;
    const std::size_t words = (design_.size() + 63) / 64;  // p's words beyond these are zero
    if (scratch.owner != id_) {
      scratch.grid = grid_;
      scratch.columns = columns_;
      scratch.p.assign(words, 0);
      scratch.owner = id_;
    }
    std::uint8_t* const g = scratch.grid.data() + kPad;
    std::uint8_t* const t = scratch.columns.data() + kPad;
    const Word* const pw = p.words.data();
    Word* const held = scratch.p.data();
    std::size_t lowest = kNone;
    for (std::size_t w = 0; w < words; ++w)
      if (pw[w] != 0) {
        lowest = w * 64 + static_cast<std::size_t>(std::countr_zero(pw[w]));
        break;
      }
    if (lowest == kNone)
      throw std::logic_error("alg1: empty partial structure (the marker is always in P)");
    // The grid is brought from the structure it holds to P. The explorer asks for states in
    // key order, so the previous structure is often P with a few blocks moved: then only the
    // blocks that differ are flipped. Otherwise every design site's byte is rewritten from P,
    // eight at a time: a run of consecutive design cells in a row has consecutive indices in P
    // and consecutive bytes in the grid. A chunk's store may run past its run's end into sites
    // off the design (written 0, as they are) or into the next run's first sites, which that
    // run's own store, later, writes again. Either way the grid shows exactly P afterwards.
    std::size_t differing = 0;
    for (std::size_t w = 0; w < words; ++w)
      differing += static_cast<std::size_t>(std::popcount(pw[w] ^ held[w]));
    if (differing <= flipLimit_) {
      for (std::size_t w = 0; w < words; ++w)
        for (Word d = pw[w] ^ held[w]; d != 0; d &= d - 1) {
          const std::size_t i = w * 64 + static_cast<std::size_t>(std::countr_zero(d));
          g[gridIndex_[i]] ^= kOccupied;
          if constexpr (Cross) t[columnIndex_[i]] ^= kOccupied;
        }
    } else {
      for (const Run& r : runs_) {
        const std::size_t wi = r.cell >> 6, b = r.cell & 63;
        Word v = pw[wi] >> b;
        if (b + r.length > 64) v |= pw[wi + 1] << (64 - b);
        for (std::uint32_t j = 0; j < r.length; j += 8) {
          const std::uint32_t n = std::min<std::uint32_t>(8, r.length - j);
          const std::uint64_t bytes =
              kSpread[(v >> j) & ((1u << n) - 1)] | (kDesignBytes >> (8 * (8 - n)));
          std::memcpy(g + r.grid + j, &bytes, 8);
        }
      }
      if constexpr (Cross)
        for (std::size_t i = 0; i < design_.size(); ++i)
          t[columnIndex_[i]] = static_cast<std::uint8_t>(
              kInDesign | ((pw[i >> 6] >> (i & 63) & 1u) ? kOccupied : 0));
    }
    std::copy(pw, pw + words, held);

    const std::ptrdiff_t north = stride_;
    // The anchor: below the southmost (then westmost) block, facing east (outerPoseBelow).
    const std::ptrdiff_t anchor = static_cast<std::ptrdiff_t>(gridIndex_[lowest]) - north;
    const auto set = [&](std::ptrdiff_t at) {
      out.set(static_cast<std::size_t>(cellAt_[static_cast<std::size_t>(at)]));
    };
    enum class Event : std::uint8_t { None, EndOfRow, InnerCorner };
    Event last = Event::None;
    std::ptrdiff_t firstLooksBack = -1;  // an end-of-row design site met before any event
    std::ptrdiff_t at = anchor;
    // One pose's tests and move, for a heading whose step is `ahead` and whose left is `left`
    // (grid offsets). Returns how the heading changes.
    enum class Turn : std::uint8_t { Right, None, Left };
    // Always inlined: each heading's block must see its offsets as constants. Left to itself the
    // compiler stopped inlining it once this file grew, which cost the 171-cell L a tenth of its CPU.
    const auto step = [&](std::ptrdiff_t ahead, std::ptrdiff_t left) __attribute__((always_inline)) {
      const std::uint8_t a = g[at + ahead];
      if (a & kOccupied) {  // inner corner: turn right on the spot
        if (g[at] & kInDesign) {
          set(at);
          last = Event::InnerCorner;
        }
        return Turn::Right;
      }
      const bool corner = !(g[at + ahead + left] & kOccupied);
      if (corner || !(a & kInDesign)) {  // end of row
        if (g[at] & kInDesign) {
          if (last == Event::EndOfRow)
            set(at);
          else if (last == Event::None)
            firstLooksBack = at;
        }
        last = Event::EndOfRow;
      }
      at += corner ? ahead + left : ahead;
      return corner ? Turn::Left : Turn::None;
    };
    // Crosses the straight stretch ahead (straightRun) in the rows or the columns: each pose
    // crossed moves the robot one step of `ahead`.
    const auto run = [&](auto forward, const std::uint8_t* grid, std::ptrdiff_t from,
                         std::ptrdiff_t left, std::ptrdiff_t ahead,
                         std::ptrdiff_t limit = PTRDIFF_MAX) {
      // An end of row crossed finds `last` set already, as far as the tests show (the robot
      // leaves the design only at an end of row); it is still recorded, so that the crossing
      // does exactly what the steps it replaces do.
      bool endOfRow = false;
      at += straightRun<decltype(forward)::value>(grid, from, left, limit, endOfRow) * ahead;
      if (endOfRow) last = Event::EndOfRow;
    };
    constexpr std::true_type kForward{};
    constexpr std::false_type kBack{};
    const std::ptrdiff_t across = columnStride_;  // one column east in the transposed grid
    // The heading is the position in this code, not a variable: each heading's block has its
    // offsets as constants of the loop and jumps straight to the next heading's block, so the
    // only data the next pose waits for is the two grid bytes. The walk ends when it is back at
    // the anchor facing east, which it can reach from east (straight on), north (turning right)
    // and south (rounding a corner).
    //
    // With `Cross`, after a straight step the stretch beyond is crossed at once. Facing east it
    // stops at the anchor, where the walk ends (crossing it would walk a second round).
  east:
    switch (step(1, north)) {
      case Turn::Right: goto south;
      case Turn::Left: goto north;
      case Turn::None: break;
    }
    if (at == anchor) goto done;
    if constexpr (Cross) {
      run(kForward, g, at, north, 1, anchor > at ? anchor - at : PTRDIFF_MAX);
      if (at == anchor) goto done;
    }
    goto east;
  north:
    switch (step(north, -1)) {
      case Turn::Right:
        if (at == anchor) goto done;
        goto east;
      case Turn::Left: goto west;
      case Turn::None:
        if constexpr (Cross)
          run(kForward, t, columnAt_[static_cast<std::size_t>(at)], -across, north);
        goto north;
    }
  west:
    switch (step(-1, -north)) {
      case Turn::Right: goto north;
      case Turn::Left: goto south;
      case Turn::None:
        if constexpr (Cross) run(kBack, g, at, -north, -1);
        goto west;
    }
  south:
    switch (step(-north, 1)) {
      case Turn::Right: goto west;
      case Turn::Left:
        if (at == anchor) goto done;
        goto east;
      case Turn::None:
        if constexpr (Cross)
          run(kBack, t, columnAt_[static_cast<std::size_t>(at)], across, -north);
        goto south;
    }
  done:
    if (firstLooksBack >= 0 && last == Event::EndOfRow) set(firstLooksBack);
  }

  static constexpr std::uint8_t kInDesign = 1, kOccupied = 2;
  // Eight cells' bits spread to eight grid bytes (kOccupied where set), and eight design bytes.
  static constexpr std::uint64_t kDesignBytes = 0x0101010101010101ull * kInDesign;
  static constexpr std::array<std::uint64_t, 256> kSpread = [] {
    std::array<std::uint64_t, 256> t{};
    for (unsigned v = 0; v < 256; ++v)
      for (unsigned k = 0; k < 8; ++k)
        if (v >> k & 1u) t[v] |= std::uint64_t{kOccupied} << (8 * k);
    return t;
  }();
  static constexpr std::size_t kNone = ~std::size_t{0};

  // The number of poses, from the one at `from` on, that a robot facing along the grid's index
  // (Forward) or against it passes straight by without adding a site, with its left at offset
  // `left`: each has the site ahead empty and the site ahead-left occupied (no turn), and its own
  // site off the design or the site ahead in the design (so no event but a possible end of row
  // off the design, which sets seen-row-start and adds nothing). `endOfRow` is set when one of
  // them is an end of row (the site ahead off the design). At most `limit` poses are passed.
  // Reads eight poses a load; the margin of the grid has no block, so a stretch ends before a
  // load can leave the padded buffer.
  template <bool Forward>
  static std::ptrdiff_t straightRun(const std::uint8_t* grid, std::ptrdiff_t from,
                                    std::ptrdiff_t left, std::ptrdiff_t limit, bool& endOfRow) {
    constexpr std::uint64_t kLow = 0x0101010101010101ull;
    static_assert(kInDesign == 1 && kOccupied == 2);
    std::ptrdiff_t n = 0;
    for (;;) {
      // Byte j holds pose from + j (Forward) or from - 7 + j; `a` is the site ahead, `l`
      // ahead-left.
      std::uint64_t a, l, c;
      const std::ptrdiff_t base = Forward ? from + n : from - n - 7;
      const std::ptrdiff_t ahead = Forward ? 1 : -1;
      std::memcpy(&a, grid + base + ahead, 8);
      std::memcpy(&l, grid + base + ahead + left, 8);
      std::memcpy(&c, grid + base, 8);
      const std::uint64_t passes = (~a >> 1) & (l >> 1) & (~c | a) & kLow;
      const std::uint64_t stops = ~passes & kLow;
      // Poses passed, in load order: the low bytes going forward, the high ones going back.
      int k = stops == 0 ? 8 : (Forward ? std::countr_zero(stops) : std::countl_zero(stops)) >> 3;
      const bool capped = limit - n <= k;
      if (capped) k = static_cast<int>(limit - n);
      const std::uint64_t within =
          k == 8 ? ~std::uint64_t{0}
                 : k == 0 ? 0
                          : (Forward ? (std::uint64_t{1} << (8 * k)) - 1
                                     : ~std::uint64_t{0} << (64 - 8 * k));
      if (~a & passes & within) endOfRow = true;
      n += k;
      if (k < 8 || capped) return n;
    }
  }

  // The byte grid of anyStart: the design's bounding box with a margin of two sites, so that
  // every site a contour pose stands on or looks at (at most one step outside the box) is inside;
  // and kPad bytes more at each end, where the last run's store and straightRun's loads may
  // reach. The same sites column by column (x major) for straightRun along columns.
  void buildGrid() {
    const geometry::Box box = design_.bounds();
    const int minX = box.minX - 2, minY = box.minY - 2;
    stride_ = box.width() + 4;
    columnStride_ = box.height() + 4;
    const std::size_t sites =
        static_cast<std::size_t>(stride_) * static_cast<std::size_t>(columnStride_);
    grid_.assign(sites + 2 * kPad, 0);
    columns_.assign(sites + 2 * kPad, 0);
    cellAt_.assign(sites, -1);
    columnAt_.resize(sites);
    for (std::size_t at = 0; at < sites; ++at)
      columnAt_[at] = static_cast<std::int32_t>(
          (at % static_cast<std::size_t>(stride_)) * static_cast<std::size_t>(columnStride_) +
          at / static_cast<std::size_t>(stride_));
    gridIndex_.resize(design_.size());
    columnIndex_.resize(design_.size());
    for (std::size_t i = 0; i < design_.size(); ++i) {
      const Cell c = design_.cells()[i];
      const std::size_t at =
          static_cast<std::size_t>(c.y - minY) * static_cast<std::size_t>(stride_) +
          static_cast<std::size_t>(c.x - minX);
      grid_[kPad + at] = kInDesign;
      columns_[kPad + static_cast<std::size_t>(columnAt_[at])] = kInDesign;
      cellAt_[at] = static_cast<std::int32_t>(i);
      gridIndex_[i] = static_cast<std::uint32_t>(at);
      columnIndex_[i] = static_cast<std::uint32_t>(columnAt_[at]);
      // Cells are row-major from the south: a cell just east of the previous one extends its run,
      // up to 64 cells, the most one window of P's bits (attachable's `v`) holds.
      if (i > 0 && design_.cells()[i - 1] == Cell{c.x - 1, c.y} && runs_.back().length < 64)
        ++runs_.back().length;
      else
        runs_.push_back({static_cast<std::uint32_t>(i), 1, static_cast<std::uint32_t>(at)});
    }
    flipLimit_ = 3 * runs_.size();
  }

  static std::uint64_t nextId() {
    static std::atomic<std::uint64_t> next{1};
    return next.fetch_add(1, std::memory_order_relaxed);
  }

  geometry::ShapeMap design_;
  std::optional<Pose> start_;
  bool startAlwaysOutside_ = true;
  // anyStart's tables: the grid (kInDesign where the design has a cell), the design index of
  // each grid site (-1 elsewhere), the grid site of each design cell, and a row's length.
  // The grid's sites are at kPad + index in grid_, the columns' in columns_; columnAt_ maps a
  // grid site to its place in the columns, columnIndex_ a design cell to it.
  static constexpr std::size_t kPad = 16;
  std::vector<std::uint8_t> grid_, columns_;
  std::vector<std::int32_t> cellAt_, columnAt_;
  std::vector<std::uint32_t> gridIndex_, columnIndex_;
  std::ptrdiff_t stride_ = 0, columnStride_ = 0;
  // The runs of consecutive design cells in a row: the first cell's index, the run's length,
  // the first cell's grid site.
  struct Run {
    std::uint32_t cell, length, grid;
  };
  std::vector<Run> runs_;
  // Up to this many blocks differing from the structure a thread's grid holds, anyStart flips
  // them one by one rather than rewriting every run (a flip costs about a third of a run's store).
  std::size_t flipLimit_ = 0;
  // Whether anyStart crosses straight stretches at once: by default for designs whose longer
  // side has at least kLongSide sites (measured: a loss on the 7 x 7 square, a gain on the Ls
  // with arms 23 and 30 long).
  static constexpr int kLongSide = 16;
  // By default the union by masks for designs of one word of P: measured back to back on the
  // explicit search's states in key order, a quarter of the walk's CPU on the 7 x 7 square, but
  // more than the walk crossing stretches on the 129- and 171-cell Ls (three words: four
  // headings' masks cost more there than the walk's few dozen poses).
  static constexpr std::size_t kMasksUpTo = 64;
  bool crossStretches_ = false;
  // The union by masks or by lines instead of the walk (then the walk's tables are not built).
  // By default by lines for designs of more than one word whose box fits a word with a margin:
  // measured on the explicit search's states in key order, where the lines that change are few.
  std::unique_ptr<SiteMasks> siteMasks_;
  std::unique_ptr<LineSites> lineSites_;
  // Tells the per-thread grids of different rule sets apart (an address could be reused).
  std::uint64_t id_ = nextId();
};

}  // namespace

std::unique_ptr<RuleSet> makeAlg1AnyStart(const geometry::ShapeMap& design, Alg1Union method) {
  return std::make_unique<Alg1Rules>(design, std::nullopt, method);
}

namespace {

std::unique_ptr<RuleSet> makeAlg1(const geometry::ShapeMap& design, std::string_view variant) {
  if (variant == "1B" || variant == "1C" || variant.empty())
    return std::make_unique<Alg1Rules>(design, std::nullopt);
  if (variant != "1A")
    throw std::invalid_argument("alg1: unknown variant '" + std::string(variant) +
                                "'; expected 1A, 1B or 1C");
  const auto edge = design.markerEdge();
  if (!edge)
    throw std::invalid_argument(
        "alg1 variant 1A needs the design's `marker-edge` header: robots establish their "
        "position at the marker's distinct face");
  const Cell site = geometry::neighbour({0, 0}, *edge);
  if (design.contains(site))
    throw std::invalid_argument(
        "alg1 variant 1A: the site beyond the marker's " + std::string(geometry::toString(*edge)) +
        " face, " + geometry::toString(site) +
        ", is a design cell, so the distinct edge is not on the boundary of the final shape "
        "(SPEC §2 marker-edge); give a marker-edge that faces out of the design");
  // Standing beyond the face with the marker on the left: left(heading) points back at it.
  const Pose start{site, geometry::rightOf(geometry::opposite(*edge))};
  return std::make_unique<Alg1Rules>(design, start);
}

}  // namespace

RuleSetInfo alg1RuleSet() {
  return {.name = "alg1",
          .description = "where a robot running Alg 1 (lines 5-13) attaches; variant 1A enters at "
                         "the marker's distinct edge, 1B/1C anywhere on the perimeter",
          .source = "Section IV-A to IV-C, Alg. 1",
          .make = &makeAlg1,
          .variants = {{"1A", /*needsMarkerEdge=*/true}, {"1B"}, {"1C"}},
          .defaultVariant = "1B",
          .baseline = false,
          .encodeAttachable = &encodeAlg1Attachable,
          .circuitObstacle = &alg1CircuitObstacle,
          .circuitGatesPerCell = 18,
          // The four rotations only: the robot follows the perimeter counterclockwise, which a
          // reflection makes clockwise.
          .symmetries = rotationSymmetries()};
}

}  // namespace cairn::verifier
