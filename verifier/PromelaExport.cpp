#include "verifier/PromelaExport.h"

// The model, and why SPIN's stored states equal cairn's `states` exactly (kPromelaStateOffset 0):
//
//   bit c0, c1 = 1, ...;            one bit per design cell (ShapeMap index); the marker's is 1
//   active proctype construct() {
//     do
//     :: atomic {
//          d_step { check the properties of the current P }
//          if
//          :: attachable<i> -> c<i> = 1        one option per design cell
//          :: else -> assert(full)             no site attachable: a dead end unless P = S
//          fi }
//     od }
//
// SPIN stores a state only where control can leave an atomic sequence, and the only such point
// is the loop head. A global state there is the cell bits plus constants (the process's pc and
// type; the flood-fill scratch is `hidden`, so not part of the state vector). Hence one stored
// state per reachable partial structure and no others:
// - there is no state "before the marker": the marker's bit is set by its initialiser, so the
//   initial state already is the marker-only P;
// - there is no end state: a state without an attachable site takes the `else` branch and
//   returns to itself (the assertion fails there unless P = S), so the process never
//   terminates and never deadlocks;
// - the property checks and the attachment run inside one atomic sequence, so their
//   intermediate states are never stored.
// SPIN's "transitions" (stored + matched) is therefore 1 (the initial state) + cairn's
// `transitions` + the number of states without an attachable site (the `else` self-loops).
//
// Every reachable state is checked exactly once: the d_step runs once when SPIN expands the
// state, before the `if` branches. With `pan -c0` the errors count is thus the number of
// (state, property) pairs that fail. The marker-only state cannot be blocked (that needs two
// blocks) or trapped (enclosing a site needs at least four), and it is checked anyway.
//
// The guards are generated from SPEC §3's wording, cell by cell, as boolean expressions over
// the cell bits: adjacency, the blocked test, and for `row` one agreement term per neighbouring
// block. The trapped test is a flood fill over the bounding box padded by one cell: each line
// of it (a row; a column when the box is wider than kMaxPromelaLane) is an int bit mask, and
// masks grow by one cell along and across lines per sweep until nothing changes.
//
// SPEC §3 reading for `row`: "c±(1,0) holds one" means either of the two cells holds a block.

#include <sstream>
#include <stdexcept>
#include <utility>

#include "geometry/Cell.h"

namespace cairn::verifier {
namespace {

using geometry::Cell;
using geometry::Direction;
using geometry::ShapeMap;

enum class Rules { Adjacent, Physical, Row };

// A boolean Promela expression; "1" and "0" are the constants, which the combinators fold
// away so that the guards stay readable (a site with no western cell gets no western term).
struct Expr {
  std::string text;
  bool isTrue() const { return text == "1"; }
  bool isFalse() const { return text == "0"; }
};

const Expr kTrue{"1"};
const Expr kFalse{"0"};

Expr anyOf(const std::vector<Expr>& terms) {
  std::vector<const Expr*> kept;
  for (const Expr& t : terms) {
    if (t.isTrue()) return kTrue;
    if (!t.isFalse()) kept.push_back(&t);
  }
  if (kept.empty()) return kFalse;
  if (kept.size() == 1) return *kept[0];
  std::string s = "(";
  for (std::size_t i = 0; i < kept.size(); ++i) s += (i ? " || " : "") + kept[i]->text;
  return {s + ")"};
}

Expr allOf(const std::vector<Expr>& terms) {
  std::vector<const Expr*> kept;
  for (const Expr& t : terms) {
    if (t.isFalse()) return kFalse;
    if (!t.isTrue()) kept.push_back(&t);
  }
  if (kept.empty()) return kTrue;
  if (kept.size() == 1) return *kept[0];
  std::string s = "(";
  for (std::size_t i = 0; i < kept.size(); ++i) s += (i ? " && " : "") + kept[i]->text;
  return {s + ")"};
}

// Operands are atoms (c12) or parenthesised, so a prefix `!` binds correctly.
Expr notOf(const Expr& e) {
  if (e.isTrue()) return kFalse;
  if (e.isFalse()) return kTrue;
  return {"!" + e.text};
}

std::string var(int index) { return "c" + std::to_string(index); }

class ModelWriter {
 public:
  ModelWriter(const ShapeMap& design, Rules rules, std::string ruleName)
      : s_(design), rules_(rules), ruleName_(std::move(ruleName)) {
    const geometry::Box& b = s_.bounds();
    lanesAreRows_ = b.width() <= kMaxPromelaLane;
    if (!lanesAreRows_ && b.height() > kMaxPromelaLane)
      throw std::invalid_argument("export-promela: the design's bounding box is " +
                                  std::to_string(b.width()) + " x " + std::to_string(b.height()) +
                                  "; the Promela trapped check needs one side of at most " +
                                  std::to_string(kMaxPromelaLane) + " cells");
    lanes_ = lanesAreRows_ ? b.height() : b.width();
    paddedWidth_ = (lanesAreRows_ ? b.width() : b.height()) + 2;
    byLane_.resize(static_cast<std::size_t>(lanes_));
    for (std::size_t i = 0; i < s_.size(); ++i)
      byLane_[static_cast<std::size_t>(lane(s_.cells()[i]))].push_back(static_cast<int>(i));
  }

  std::string write() const {
    std::ostringstream o;
    writeHeader(o);
    writeCells(o);
    writeGuards(o);
    writeProperties(o);
    writeProcess(o);
    return o.str();
  }

 private:
  // "c holds a block": its bit, or kFalse outside the design (P is a subset of S).
  Expr cellAt(Cell c) const {
    const int j = s_.indexOf(c);
    return j < 0 ? kFalse : Expr{var(j)};
  }
  // "The cell next to cell i in direction d holds a block".
  Expr neighbourOf(int i, Direction d) const {
    return cellAt(geometry::neighbour(s_.cells()[i], d));
  }

  // Some block of P lies in the maximal run of design cells through cell i along `along`
  // (East: its row, North: its column), beyond i's two neighbours on the run. i itself is
  // empty (the guard requires it), and the neighbours can be left out because every use is
  // "no block in the run, or a block at a neighbour on the run": a block at a neighbour
  // satisfies it either way.
  Expr lineHoldsBlockBeyondNeighbours(int i, Direction along) const {
    std::vector<Expr> terms;
    for (Direction d : {along, geometry::opposite(along)}) {
      const Cell next = geometry::neighbour(s_.cells()[i], d);
      if (!s_.contains(next)) continue;
      for (Cell c = geometry::neighbour(next, d); s_.contains(c); c = geometry::neighbour(c, d))
        terms.push_back(cellAt(c));
    }
    return anyOf(terms);
  }

  // SPEC §3, `physical`: c has blocks on two opposite sides.
  Expr blockedAt(int i) const {
    using enum Direction;
    return anyOf({allOf({neighbourOf(i, West), neighbourOf(i, East)}),
                  allOf({neighbourOf(i, South), neighbourOf(i, North)})});
  }

  Expr attachable(int i) const {
    using enum Direction;
    std::vector<Expr> terms{notOf({var(i)})};
    terms.push_back(anyOf({neighbourOf(i, East), neighbourOf(i, North), neighbourOf(i, West),
                           neighbourOf(i, South)}));
    if (rules_ != Rules::Adjacent) terms.push_back(notOf(blockedAt(i)));
    if (rules_ == Rules::Row) {
      // Each neighbouring block must agree. Across a north/south face: no block in the row of
      // c, or a block at c±(1,0). Across an east/west face: likewise with the column, c±(0,1).
      const Expr rowAgrees = anyOf({notOf(lineHoldsBlockBeyondNeighbours(i, East)),
                                    neighbourOf(i, West), neighbourOf(i, East)});
      const Expr columnAgrees = anyOf({notOf(lineHoldsBlockBeyondNeighbours(i, North)),
                                       neighbourOf(i, South), neighbourOf(i, North)});
      for (Direction d : geometry::kDirections)
        terms.push_back(anyOf(
            {notOf(neighbourOf(i, d)), geometry::isHorizontal(d) ? columnAgrees : rowAgrees}));
    }
    return allOf(terms);
  }

  void writeHeader(std::ostringstream& o) const {
    // The name sits inside a one-line comment: a line break or "*/" in it would end the comment
    // and let the rest of the name become Promela code.
    std::string name;
    for (char c : s_.name().empty() ? std::string("(unnamed)") : s_.name()) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7F)
        name += ' ';
      else if (c == '/' && !name.empty() && name.back() == '*')
        name += " /";
      else
        name += c;
    }
    o << "/*\n"
      << " * Generated by `cairn export-promela`: design " << name << ", rules " << ruleName_
      << ", " << s_.size() << " cells.\n"
      << " * The state space of SPEC section 3: every order in which blocks can be attached.\n"
      << " * One stored state per reachable partial structure: SPIN's \"states, stored\" equals\n"
      << " * cairn's `states` (no state before the marker, no end state; checks and attachment\n"
      << " * are one atomic sequence). Run exhaustively and count every error, e.g.\n"
      << " *   spin -a model.pml && cc -O2 -DNOREDUCE -DSAFETY -o pan pan.c && ./pan -c0 -m100000\n"
      << " * errors = number of (reachable state, violated property) pairs: dead end (the\n"
      << " * assert(full)), blocked, trapped.\n"
      << " */\n\n";
  }

  void writeCells(std::ostringstream& o) const {
    o << "/* c<i> is 1 when design cell i holds a block; (x, y) relative to the marker. */\n";
    const int marker = s_.indexOf({0, 0});
    for (std::size_t i = 0; i < s_.size(); ++i) {
      const bool isMarker = static_cast<int>(i) == marker;
      o << "bit " << var(static_cast<int>(i)) << (isMarker ? " = 1" : "") << ";  /* "
        << geometry::toString(s_.cells()[i]) << (isMarker ? ", the marker" : "") << " */\n";
    }
    std::vector<Expr> all;
    for (std::size_t i = 0; i < s_.size(); ++i) all.push_back({var(static_cast<int>(i))});
    o << "\n#define full " << allOf(all).text << "\n\n";
  }

  void writeGuards(std::ostringstream& o) const {
    o << "/* attachable<i>: a block may be attached at cell i next, under `" << ruleName_
      << "` (SPEC section 3). */\n";
    for (std::size_t i = 0; i < s_.size(); ++i)
      o << "#define attachable" << i << " " << attachable(static_cast<int>(i)).text << "\n";
    o << "\n";
  }

  // Position of a design cell in its line's mask (0 and paddedWidth_ - 1 are the padding).
  int lane(Cell c) const {
    const geometry::Box& b = s_.bounds();
    return lanesAreRows_ ? c.y - b.minY : c.x - b.minX;
  }
  int position(Cell c) const {
    const geometry::Box& b = s_.bounds();
    return (lanesAreRows_ ? c.x - b.minX : c.y - b.minY) + 1;
  }
  std::string reach(int k) const {
    return k < 0 || k >= lanes_ ? std::string(kAll) : "cairnReach[" + std::to_string(k) + "]";
  }

  void writeProperties(std::ostringstream& o) const {
    std::vector<Expr> blocked;
    for (std::size_t i = 0; i < s_.size(); ++i)
      blocked.push_back(allOf({notOf({var(static_cast<int>(i))}), blockedAt(static_cast<int>(i))}));
    o << "/* blocked: some empty design site has blocks on two opposite sides. */\n"
      << "#define blocked " << anyOf(blocked).text << "\n\n";

    o << "/* trapped: flood fill from the padding around the bounding box through the cells\n"
      << " * without a block; bit p of line k is position p of "
      << (lanesAreRows_ ? "row" : "column") << " k, position 0 and " << paddedWidth_ - 1
      << " are padding. */\n"
      << "#define " << kAll << " " << ((1u << paddedWidth_) - 1) << "\n"
      << "#define cairnEdge " << (1u | (1u << (paddedWidth_ - 1))) << "\n"
      << "hidden int cairnFree[" << lanes_ << "];\n"
      << "hidden int cairnReach[" << lanes_ << "];\n"
      << "hidden int cairnNext;\n"
      << "hidden byte cairnGrew;\n";
    std::vector<Expr> trapped;
    for (int k = 0; k < lanes_; ++k) {
      unsigned designMask = 0;
      for (int i : byLane_[static_cast<std::size_t>(k)])
        designMask |= 1u << position(s_.cells()[static_cast<std::size_t>(i)]);
      if (designMask)
        trapped.push_back({"(((cairnFree[" + std::to_string(k) + "] & ~cairnReach[" +
                           std::to_string(k) + "]) & " + std::to_string(designMask) + ") != 0)"});
    }
    o << "#define trapped " << anyOf(trapped).text << "\n\n";
  }

  void writeFloodFill(std::ostringstream& o) const {
    const std::string in = "         ";
    for (int k = 0; k < lanes_; ++k) {
      o << in << "cairnFree[" << k << "] = " << kAll;
      const auto& cells = byLane_[static_cast<std::size_t>(k)];
      if (!cells.empty()) {
        o << " - (";
        for (std::size_t j = 0; j < cells.size(); ++j)
          o << (j ? " + " : "") << "(" << var(cells[j]) << " << "
            << position(s_.cells()[static_cast<std::size_t>(cells[j])]) << ")";
        o << ")";
      }
      o << ";\n" << in << "cairnReach[" << k << "] = cairnFree[" << k << "] & cairnEdge;\n";
    }
    o << in << "do\n" << in << ":: cairnGrew = 0;\n";
    // South to north, then back: a region that winds needs fewer sweeps.
    std::vector<int> order;
    for (int k = 0; k < lanes_; ++k) order.push_back(k);
    for (int k = lanes_ - 2; k >= 1; --k) order.push_back(k);
    for (int k : order) {
      const std::string r = reach(k);
      o << in << "   cairnNext = cairnFree[" << k << "] & (" << r << " | (" << r << " << 1) | ("
        << r << " >> 1) | " << reach(k - 1) << " | " << reach(k + 1) << ");\n"
        << in << "   cairnGrew = cairnGrew | (cairnNext != " << r << ");\n"
        << in << "   " << r << " = cairnNext;\n";
    }
    o << in << "   if\n"
      << in << "   :: cairnGrew -> skip\n"
      << in << "   :: else -> break\n"
      << in << "   fi\n"
      << in << "od;\n";
  }

  void writeProcess(std::ostringstream& o) const {
    o << "active proctype construct() {\n"
      << "  do\n"
      << "  :: atomic {\n"
      << "       d_step {\n";
    writeFloodFill(o);
    o << "         assert(!blocked);\n"
      << "         assert(!trapped)\n"
      << "       };\n"
      << "       if\n";
    for (std::size_t i = 0; i < s_.size(); ++i)
      o << "       :: attachable" << i << " -> " << var(static_cast<int>(i)) << " = 1\n";
    o << "       :: else -> assert(full)  /* no site attachable: a dead end unless P = S */\n"
      << "       fi\n"
      << "     }\n"
      << "  od\n"
      << "}\n";
  }

  static constexpr const char* kAll = "cairnAll";

  const ShapeMap& s_;
  Rules rules_;
  std::string ruleName_;
  bool lanesAreRows_ = true;
  int lanes_ = 0;                         // lines of the bounding box, without padding
  int paddedWidth_ = 0;                   // cells per line, with the padding cell at each end
  std::vector<std::vector<int>> byLane_;  // the design cells of each line
};

}  // namespace

const std::vector<std::string>& promelaRuleNames() {
  static const std::vector<std::string> names{"adjacent", "physical", "row"};
  return names;
}

std::string exportPromela(const ShapeMap& design, std::string_view rules) {
  static const std::pair<std::string_view, Rules> kRules[] = {
      {"adjacent", Rules::Adjacent}, {"physical", Rules::Physical}, {"row", Rules::Row}};
  const Rules* chosen = nullptr;
  for (const auto& [name, r] : kRules)
    if (name == rules) chosen = &r;
  if (!chosen)
    throw std::invalid_argument("export-promela: unknown rule set '" + std::string(rules) +
                                "'; the Promela export knows adjacent, physical, row");
  if (design.empty()) throw std::invalid_argument("export-promela: the design has no cells");
  if (!design.contains({0, 0}))
    throw std::invalid_argument("export-promela: the design has no marker at (0, 0)");
  return ModelWriter(design, *chosen, std::string(rules)).write();
}

}  // namespace cairn::verifier
