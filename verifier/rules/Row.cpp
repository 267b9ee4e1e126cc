#include "verifier/rules/Row.h"

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "verifier/InlinedSearch.h"
#include "verifier/PromelaGuards.h"
#include "verifier/rules/MaskRuleSet.h"
#include "verifier/symbolic/SiteEncoding.h"

namespace cairn::verifier {
namespace {

using geometry::Cell;
using geometry::Direction;

// Row carries its own one-word search (verifier/InlinedSearch.h): its kernel, a few word
// operations on one-word rectangles, costs less than the virtual call and the neighbour masks'
// trip through memory that the generic model's call adds to every state.
class Row final : public MaskRuleSet<Row>, public InlinedSearchOf<Row> {
 public:
  explicit Row(const geometry::ShapeMap& design) : MaskRuleSet(design) {
    if (masks().words() == 1 && !fitRectangle()) buildRunTable();
  }

  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p) const {
    return sites<K>(p, masks().neighbours(p));
  }
  // \pre n == masks().neighbours(p)
  template <std::size_t K>
  CellBits<K> sites(const CellBits<K>& p, const Neighbours<K>& n) const {
    const DesignMasks& m = masks();
    const CellBits<K> vertical = n.vertical(), horizontal = n.horizontal();
    const CellBits<K> open = andNot(vertical | horizontal, p | n.opposite());
    // Only vertical neighbours: each of them needs the row empty; only horizontal ones: the
    // column. A site with both has c±(1,0) and c±(0,1) in P, so every neighbour agrees.
    const CellBits<K> needRow = andNot(vertical, horizontal);
    const CellBits<K> needColumn = andNot(horizontal, vertical);
    if constexpr (K == 1) {
      if (rectangleWidth_ != 0 || !runTable_.empty()) {
        const RunsHit hit = rectangleWidth_ != 0 ? rectangleHit(p.w[0]) : runsHit(p.w[0]);
        CellBits<1> refused;
        refused.w[0] = (needRow.w[0] & hit.rows) | (needColumn.w[0] & hit.columns);
        return andNot(open, refused);
      }
    }
    return andNot(open, (needRow & m.rowsHit(p)) | (needColumn & m.columnsHit(p)));
  }

  std::string ruleRefusal(const CellBits<kMaxWords>& p, std::size_t site) const {
    if (auto reason = blockedReason(p, site); !reason.empty()) return reason;
    const Cell c = design().cells()[site];
    auto has = [&](Cell n) {
      const int i = design().indexOf(n);
      return i >= 0 && p.test(static_cast<std::size_t>(i));
    };
    const bool horizontal =
        has(neighbour(c, Direction::East)) || has(neighbour(c, Direction::West));
    const bool vertical =
        has(neighbour(c, Direction::North)) || has(neighbour(c, Direction::South));
    // The refusing neighbour and the line (row or column) it protects.
    const bool rowCase = vertical && !horizontal;
    const Direction face =
        rowCase ? (has(neighbour(c, Direction::North)) ? Direction::North : Direction::South)
                : (has(neighbour(c, Direction::East)) ? Direction::East : Direction::West);
    const CellSetView line = rowCase ? masks().rowOf(site) : masks().columnOf(site);
    // The block of that line nearest to the site names the separation.
    std::size_t nearest = site;
    int best = -1;
    for (std::size_t i = 0; i < design().size(); ++i) {
      if (!line.test(i) || !p.test(i)) continue;
      const Cell o = design().cells()[i];
      const int d = std::abs(o.x - c.x) + std::abs(o.y - c.y);
      if (best < 0 || d < best) best = d, nearest = i;
    }
    if (best < 0) return {};  // not refused by this rule (cannot happen for a refused site)
    const Cell n = neighbour(c, face);
    const std::string sides = rowCase
                                  ? geometry::toString(neighbour(c, Direction::West)) + " nor " +
                                        geometry::toString(neighbour(c, Direction::East))
                                  : geometry::toString(neighbour(c, Direction::South)) + " nor " +
                                        geometry::toString(neighbour(c, Direction::North));
    return "the block at " + geometry::toString(n) + " (" + std::string(geometry::toString(face)) +
           " of " + geometry::toString(c) + ") disagrees: the " + (rowCase ? "row" : "column") +
           " of " + geometry::toString(c) + " already holds a block at " + cellName(nearest) +
           " and neither " + sides +
           " holds one, so the new block would be separated from it (Fig. 2B)";
  }

 private:
  // DesignMasks::rowsHit and columnsHit of a one-word P, looked up per chunk of kChunkBits cells
  // instead of tested run by run: the union over P's chunks of the runs their blocks lie in.
  // The run-by-run test costs a load, a test and a mask per row and per column of the design
  // for every state; this, one load per chunk (9 on a 7 x 7 square) from a table of at most
  // 11 x 64 entries of 16 bytes (11 KB).
  static constexpr unsigned kChunkBits = 6;
  struct alignas(16) RunsHit {
    Word rows = 0, columns = 0;
  };
  RunsHit runsHit(Word p) const {
    RunsHit r;
    const RunsHit* t = runTable_.data();
    for (std::size_t c = 0; c < runChunks_;
         ++c, p >>= kChunkBits, t += std::size_t{1} << kChunkBits) {
      const RunsHit& e = t[p & ((Word{1} << kChunkBits) - 1)];
      r.rows |= e.rows;
      r.columns |= e.columns;
    }
    return r;
  }
  void buildRunTable() {
    const std::size_t cells = design().size();
    runChunks_ = (cells + kChunkBits - 1) / kChunkBits;
    runTable_.assign(runChunks_ << kChunkBits, RunsHit{});
    for (std::size_t c = 0; c < runChunks_; ++c)
      for (std::size_t v = 0; v < (std::size_t{1} << kChunkBits); ++v) {
        RunsHit& e = runTable_[(c << kChunkBits) + v];
        for (std::size_t b = 0; b < kChunkBits; ++b) {
          const std::size_t i = c * kChunkBits + b;
          if (i >= cells || ((v >> b) & 1) == 0) continue;
          e.rows |= masks().rowOf(i).words[0];
          e.columns |= masks().columnOf(i).words[0];
        }
      }
  }

  // The same for a one-word design that fills its bounding box: the rows are then the
  // consecutive fields of `width` bits and the columns the same bit of every field, so both
  // follow from word arithmetic on P, without the table's chunk loop. A row holds a block iff
  // its low bits carry into its top bit when all-ones is added to them, or the top bit is set
  // (no carry leaves a field: two numbers below 2^(width-1) sum below 2^width); the top bits
  // found are then spread down their fields by a subtraction that borrows within each field.
  // The columns: the fields ORed onto the first, which a multiplication copies to every field
  // (the copies do not overlap, the first field being below 2^width).
  bool fitRectangle() {
    const geometry::Box box = design().bounds();
    const std::size_t cells = design().size();
    const auto width = static_cast<std::size_t>(box.width());
    if (cells != width * static_cast<std::size_t>(box.height()) || cells > 64) return false;
    rectangleWidth_ = static_cast<unsigned>(width);
    for (std::size_t start = 0; start < cells; start += width) {
      rowStarts_ |= Word{1} << start;
      rowTops_ |= Word{1} << (start + width - 1);
      rowLows_ |= ((Word{1} << (width - 1)) - 1) << start;
    }
    firstRow_ = width == 64 ? ~Word{0} : (Word{1} << width) - 1;
    for (std::size_t shift = width; shift < cells; shift <<= 1)
      foldShifts_[foldCount_++] = static_cast<std::uint8_t>(shift);
    return true;
  }
  RunsHit rectangleHit(Word p) const {
    RunsHit r;
    const Word tops = (((p & rowLows_) + rowLows_) | p) & rowTops_;
    r.rows = tops | (tops - (tops >> (rectangleWidth_ - 1)));
    // The first kFixedFolds shifts written out (those past the fold count are 0, which changes
    // nothing): every design of up to 8 rows needs no more, and the loop's own counter, bound
    // and branch cost as much as its shifts.
    Word folded = p;
    for (std::size_t i = 0; i < kFixedFolds; ++i) folded |= folded >> foldShifts_[i];
    if (foldCount_ > kFixedFolds) [[unlikely]]
      for (std::size_t i = kFixedFolds; i < foldCount_; ++i) folded |= folded >> foldShifts_[i];
    r.columns = (folded & firstRow_) * rowStarts_;
    return r;
  }

  std::vector<RunsHit> runTable_;  // [chunk][the chunk's bits of P]; empty unless P is one word
  std::size_t runChunks_ = 0;
  unsigned rectangleWidth_ = 0;  // 0 unless the design is a one-word rectangle
  Word rowStarts_ = 0, rowTops_ = 0, rowLows_ = 0, firstRow_ = 0;
  // width, 2 width, 4 width, ... below the cell count (at most 6 of them, for width 1), then 0.
  static constexpr std::size_t kFixedFolds = 3;
  std::array<std::uint8_t, 6> foldShifts_{};
  std::size_t foldCount_ = 0;
};

// The circuit (verifier/symbolic/SiteEncoding.h), exact: physical, and a site with blocks only
// above or below (only beside) is refused when its row (column) holds a block anywhere; that
// block cannot be a neighbour on the run, as the site has none, so it is a separated one.
class RowEncoder {
 public:
  explicit RowEncoder(symbolic::SiteEncoding& e) : e_(e) {}

  void run() {
    e_.attachable.assign(e_.design.size(), symbolic::kFalse);
    for (std::size_t i = 0; i < e_.design.size(); ++i) {
      e_.poll(i);
      if (i != e_.marker) e_.attachable[i] = attachable(i);
    }
  }

 private:
  using Lit = symbolic::Lit;

  Lit attachable(std::size_t i) {
    symbolic::Aig& g = e_.aig;
    const symbolic::AdjacentTest a = symbolic::adjacentTest(e_, i);
    const Lit physical = symbolic::physicalTest(e_, i, a);
    const Lit needRow = g.andOf(a.vertical, symbolic::negate(a.horizontal));
    const Lit needColumn = g.andOf(a.horizontal, symbolic::negate(a.vertical));
    const Lit refused =
        g.orOf(g.andOf(needRow, runHit(true, i)), g.andOf(needColumn, runHit(false, i)));
    return g.andOf(physical, symbolic::negate(refused));
  }

  // Some block in the maximal run (row or column) of design cells through i; memoised per run,
  // which is identified by its first cell.
  Lit runHit(bool row, std::size_t i) {
    const Direction back = row ? Direction::West : Direction::South;
    const Direction fwd = geometry::opposite(back);
    std::size_t start = i;
    while (e_.inDesign(start, back)) start = e_.at(start, back);
    auto& memo = row ? rowHit_ : columnHit_;
    if (auto it = memo.find(start); it != memo.end()) return it->second;
    std::vector<Lit> cells;
    for (std::size_t j = start;; j = e_.at(j, fwd)) {
      cells.push_back(e_.block[j]);
      if (!e_.inDesign(j, fwd)) break;
    }
    return memo[start] = e_.aig.orAll(cells);
  }

  symbolic::SiteEncoding& e_;
  std::unordered_map<std::size_t, Lit> rowHit_, columnHit_;
};

// The Promela guard (verifier/PromelaGuards.h), from SPEC §3's wording: physical, and each
// neighbouring block must agree. Across a north/south face: no block in the row of c, or a block
// at c±(1,0) ("c±(1,0) holds one": either of the two cells). Across an east/west face: likewise
// with the column, c±(0,1).
std::string promelaRow(const PromelaGuards& g, int i) {
  std::vector<PromelaExpr> terms = g.adjacentTerms(i);
  terms.push_back(notOf(g.blockedAt(i)));
  const PromelaExpr rowAgrees =
      anyOf({notOf(g.lineHoldsBlockBeyondNeighbours(i, Direction::East)),
             g.neighbourOf(i, Direction::West), g.neighbourOf(i, Direction::East)});
  const PromelaExpr columnAgrees =
      anyOf({notOf(g.lineHoldsBlockBeyondNeighbours(i, Direction::North)),
             g.neighbourOf(i, Direction::South), g.neighbourOf(i, Direction::North)});
  for (Direction d : geometry::kDirections)
    terms.push_back(
        anyOf({notOf(g.neighbourOf(i, d)), geometry::isHorizontal(d) ? columnAgrees : rowAgrees}));
  return allOf(terms).text;
}

}  // namespace

RuleSetInfo rowRuleSet() {
  return {.name = "row",
          .description =
              "physical, and no second separated block in a row or column (whole-row knowledge)",
          .source = "Section IV, the gap rule of Fig. 2B as Alg 2 states it (criteria 1 and 2)",
          .make = [](const geometry::ShapeMap& design,
                     std::string_view) -> std::unique_ptr<RuleSet> {
            return std::make_unique<Row>(design);
          },
          .encodeAttachable = [](symbolic::SiteEncoding& e) { RowEncoder(e).run(); },
          .circuitGatesPerCell = 15,
          .promelaAttachable = &promelaRow,
          // Rows and columns alike, and both ends of a run alike.
          .symmetries = allSymmetries()};
}

}  // namespace cairn::verifier
