#include "verifier/symbolic/Induction.h"

#include <cadical.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstdint>
#include <map>
#include <new>
#include <random>
#include <stdexcept>

#include "verifier/Interrupt.h"
#include "verifier/symbolic/Disposal.h"

namespace cairn::verifier::symbolic {

using geometry::Cell;

namespace {

// Clauses saying that the terms of `seq` that are true form an interval (see Induction.h).
void addIntervalClauses(Invariant& inv, const std::vector<Term>& seq) {
  const std::size_t L = seq.size();
  if (L < 3) return;
  std::vector<Term> before(L), after(L);
  before[1] = seq[0];
  for (std::size_t b = 2; b + 1 < L; ++b) before[b] = inv.define(false, {before[b - 1], seq[b - 1]});
  after[L - 2] = seq[L - 1];
  for (std::size_t b = L - 2; b-- > 1;) after[b] = inv.define(false, {seq[b + 1], after[b + 1]});
  for (std::size_t b = 1; b + 1 < L; ++b) {
    Term nb = before[b], na = after[b];
    nb.negated = !nb.negated, na.negated = !na.negated;
    inv.clauses.push_back({nb, seq[b], na});
  }
}

Term orOf(Invariant& inv, const std::vector<Term>& ts) {
  if (ts.size() == 1) return ts[0];
  return inv.define(false, ts);
}

}  // namespace

Invariant candidateInvariant(const geometry::ShapeMap& design, Deadline* budget) {
  const auto tick = [budget](std::size_t step) {
    if (budget != nullptr && (step & 0x3ff) == 0) budget->poll();
  };
  Invariant inv;
  inv.cells = design.size();
  const auto index = [&](Cell c) { return design.indexOf(c); };
  const geometry::Box box = design.bounds();
  // Run intervals, rows then columns.
  for (bool rows : {true, false}) {
    const Cell step = rows ? Cell{1, 0} : Cell{0, 1};
    for (std::size_t i = 0; i < design.size(); ++i) {
      tick(i);
      const Cell c = design.cells()[i];
      if (design.contains({c.x - step.x, c.y - step.y})) continue;
      std::vector<Term> run;
      for (Cell d = c; index(d) >= 0; d = {d.x + step.x, d.y + step.y})
        run.push_back(inv.cell(static_cast<std::size_t>(index(d))));
      addIntervalClauses(inv, run);
    }
  }
  // Run overlaps: when two runs of consecutive lines that share a column (row runs) or a row
  // (column runs) both hold blocks, some cell of one has its neighbour in the other holding a
  // block too. The line overlaps below say this of whole lines, which a line crossing several
  // corridors satisfies elsewhere; a spiral's corridors need it run by run.
  for (bool rows : {true, false}) {
    const Cell along = rows ? Cell{1, 0} : Cell{0, 1}, across = rows ? Cell{0, 1} : Cell{1, 0};
    std::map<std::size_t, Term> runOr;  // by the run's first cell
    const auto startOf = [&](Cell c) {
      while (index({c.x - along.x, c.y - along.y}) >= 0) c = {c.x - along.x, c.y - along.y};
      return c;
    };
    const auto anyOf = [&](Cell start) {
      const auto key = static_cast<std::size_t>(index(start));
      if (auto it = runOr.find(key); it != runOr.end()) return it->second;
      std::vector<Term> run;
      for (Cell d = start; index(d) >= 0; d = {d.x + along.x, d.y + along.y})
        run.push_back(inv.cell(static_cast<std::size_t>(index(d))));
      return runOr[key] = orOf(inv, run);
    };
    // Runs per line (keyed by the coordinate across): where two consecutive lines have one run
    // each, the run overlap is the line overlap below, clause for clause, and is left out (on a
    // square that is every pair, 2 n (n - 1) definitions and 2 (n - 1) candidates fewer).
    std::map<int, std::size_t> runsIn;
    const auto lineOf = [&](Cell c) { return rows ? c.y : c.x; };
    for (const Cell c : design.cells())
      if (!design.contains({c.x - along.x, c.y - along.y})) ++runsIn[lineOf(c)];
    const auto runsOf = [&](int line) {
      const auto it = runsIn.find(line);
      return it == runsIn.end() ? std::size_t{0} : it->second;
    };
    for (std::size_t i = 0; i < design.size(); ++i) {
      tick(i);
      const Cell c = design.cells()[i];
      if (design.contains({c.x - along.x, c.y - along.y})) continue;
      if (runsOf(lineOf(c)) == 1 && runsOf(lineOf(c) + 1) == 1) continue;
      // The run starting at c, and each run of the next line that it touches, in order.
      std::map<std::size_t, std::vector<Term>> pairs;  // by the other run's first cell
      for (Cell d = c; index(d) >= 0; d = {d.x + along.x, d.y + along.y}) {
        const Cell e{d.x + across.x, d.y + across.y};
        if (index(e) < 0) continue;
        pairs[static_cast<std::size_t>(index(startOf(e)))].push_back(
            inv.define(true, {inv.cell(static_cast<std::size_t>(index(d))),
                              inv.cell(static_cast<std::size_t>(index(e)))}));
      }
      for (auto& [other, both] : pairs) {
        Term a = anyOf(c), b = anyOf(design.cells()[other]);
        a.negated = !a.negated, b.negated = !b.negated;
        std::vector<Term> clause{a, b};
        clause.insert(clause.end(), both.begin(), both.end());
        inv.clauses.push_back(std::move(clause));
      }
    }
  }
  // Run trees: the runs of one axis, two of them adjacent where a cell of one has its
  // neighbour in the other, form a tree on a hole-free design; the runs of a connected
  // structure then form a subtree: for each run b and any two of its neighbours, not both
  // subtrees beyond them hold blocks unless b does. Per b, over its neighbours' subtrees in
  // order, "some earlier one holds a block" and the next one exclude each other unless b does:
  // one clause per neighbour. True of every connected structure and preserved by every
  // attachment next to a block, so inductive on its own; a spiral needs it, since no clause on
  // whole lines or on two runs at a time sees that its corridor is built from one end.
  for (bool rows : {true, false}) {
    tick(0);
    const Cell along = rows ? Cell{1, 0} : Cell{0, 1}, across = rows ? Cell{0, 1} : Cell{1, 0};
    std::vector<int> runOf(design.size(), -1);
    std::vector<std::vector<std::size_t>> members;
    for (std::size_t i = 0; i < design.size(); ++i) {
      const Cell c = design.cells()[i];
      if (design.contains({c.x - along.x, c.y - along.y})) continue;
      members.emplace_back();
      for (Cell d = c; index(d) >= 0; d = {d.x + along.x, d.y + along.y}) {
        runOf[static_cast<std::size_t>(index(d))] = static_cast<int>(members.size() - 1);
        members.back().push_back(static_cast<std::size_t>(index(d)));
      }
    }
    const std::size_t runs = members.size();
    std::vector<std::vector<std::size_t>> adj(runs);
    std::size_t edges = 0;
    for (std::size_t i = 0; i < design.size(); ++i) {
      const Cell c = design.cells()[i];
      const int j = index({c.x + across.x, c.y + across.y});
      if (j < 0) continue;
      const auto a = static_cast<std::size_t>(runOf[i]), b = static_cast<std::size_t>(runOf[static_cast<std::size_t>(j)]);
      if (std::find(adj[a].begin(), adj[a].end(), b) != adj[a].end()) continue;
      adj[a].push_back(b), adj[b].push_back(a), ++edges;
    }
    // A tree: connected with E = V - 1 (a design may be disconnected, or have holes).
    if (runs < 3 || edges + 1 != runs) continue;
    std::vector<bool> reached(runs, false);
    std::vector<std::size_t> todo{0};
    reached[0] = true;
    std::size_t count = 1;
    while (!todo.empty()) {
      const std::size_t r = todo.back();
      todo.pop_back();
      for (const std::size_t m : adj[r])
        if (!reached[m]) reached[m] = true, ++count, todo.push_back(m);
    }
    if (count != runs) continue;
    std::vector<Term> any(runs);
    for (std::size_t r = 0; r < runs; ++r) {
      std::vector<Term> cells;
      for (const std::size_t i : members[r]) cells.push_back(inv.cell(i));
      any[r] = orOf(inv, cells);
    }
    // beyond(b -> n): some run in n's subtree, away from b, holds a block. Built leaves first
    // (an explicit post-order, so no recursion depth grows with the design).
    std::map<std::pair<std::size_t, std::size_t>, Term> beyond;
    const std::function<Term(std::size_t, std::size_t)> subtree = [&](std::size_t from,
                                                                      std::size_t root) {
      std::vector<std::pair<std::size_t, std::size_t>> order, stack{{from, root}};
      while (!stack.empty()) {
        const auto e = stack.back();
        stack.pop_back();
        if (beyond.count(e)) continue;
        order.push_back(e);
        for (const std::size_t m : adj[e.second])
          if (m != e.first) stack.push_back({e.second, m});
      }
      for (std::size_t k = order.size(); k-- > 0;) {
        const auto [b, n] = order[k];
        if (beyond.count({b, n})) continue;
        std::vector<Term> args{any[n]};
        for (const std::size_t m : adj[n])
          if (m != b) args.push_back(beyond.at({n, m}));
        beyond.emplace(std::pair{b, n}, orOf(inv, args));
      }
      return beyond.at({from, root});
    };
    for (std::size_t b = 0; b < runs; ++b) {
      tick(b);
      if (adj[b].size() < 2) continue;
      Term earlier = subtree(b, adj[b][0]);
      for (std::size_t k = 1; k < adj[b].size(); ++k) {
        const Term next = subtree(b, adj[b][k]);
        inv.clauses.push_back({{earlier.ref, !earlier.negated}, any[b], {next.ref, !next.negated}});
        if (k + 1 < adj[b].size()) earlier = inv.define(false, {earlier, next});
      }
    }
  }
  // Line intervals and overlaps, for y lines then x lines.
  for (bool rows : {true, false}) {
    const int lo = rows ? box.minY : box.minX, hi = rows ? box.maxY : box.maxX;
    const int olo = rows ? box.minX : box.minY, ohi = rows ? box.maxX : box.maxY;
    const auto at = [&](int line, int o) { return rows ? Cell{o, line} : Cell{line, o}; };
    std::vector<Term> lines;
    std::vector<int> lineOf;
    for (int l = lo; l <= hi; ++l) {
      tick(static_cast<std::size_t>(l - lo) << 4);
      std::vector<Term> cells;
      for (int o = olo; o <= ohi; ++o)
        if (index(at(l, o)) >= 0) cells.push_back(inv.cell(static_cast<std::size_t>(index(at(l, o)))));
      if (cells.empty()) continue;  // cannot happen for a connected design; harmless otherwise
      lines.push_back(orOf(inv, cells));
      lineOf.push_back(l);
    }
    addIntervalClauses(inv, lines);
    for (std::size_t k = 0; k + 1 < lines.size(); ++k) {
      if (lineOf[k + 1] != lineOf[k] + 1) continue;
      Term a = lines[k], b = lines[k + 1];
      a.negated = !a.negated, b.negated = !b.negated;
      std::vector<Term> clause{a, b};
      for (int o = olo; o <= ohi; ++o) {
        const int i = index(at(lineOf[k], o)), j = index(at(lineOf[k + 1], o));
        if (i >= 0 && j >= 0)
          clause.push_back(inv.define(true, {inv.cell(static_cast<std::size_t>(i)),
                                             inv.cell(static_cast<std::size_t>(j))}));
      }
      inv.clauses.push_back(std::move(clause));
    }
  }
  return inv;
}

void addSupportCandidates(Invariant& inv, const Circuit& circuit, const geometry::ShapeMap& design,
                          Deadline& budget) {
  if (!circuit.overApproximate) return;
  // Distances from the marker through design cells (breadth first).
  const std::size_t n = design.size(), none = static_cast<std::size_t>(-1);
  std::vector<std::size_t> dist(n, none);
  std::vector<std::size_t> queue{static_cast<std::size_t>(design.indexOf({0, 0}))};
  dist[queue[0]] = 0;
  for (std::size_t k = 0; k < queue.size(); ++k)
    for (geometry::Direction d : geometry::kDirections) {
      const int j = design.indexOf(geometry::neighbour(design.cells()[queue[k]], d));
      if (j >= 0 && dist[static_cast<std::size_t>(j)] == none) {
        dist[static_cast<std::size_t>(j)] = dist[queue[k]] + 1;
        queue.push_back(static_cast<std::size_t>(j));
      }
    }
  for (std::size_t i = 0; i < n; ++i) {
    if ((i & 0x3ff) == 0) budget.poll();
    if (dist[i] == 0 || dist[i] == none) continue;
    std::vector<Term> clause{inv.cell(i, true)};
    for (geometry::Direction d : geometry::kDirections) {
      const int j = design.indexOf(geometry::neighbour(design.cells()[i], d));
      if (j >= 0 && dist[static_cast<std::size_t>(j)] < dist[i])
        clause.push_back(inv.cell(static_cast<std::size_t>(j)));
    }
    inv.clauses.push_back(std::move(clause));
  }
}

// Calls fn(q, f, s) for every design cell q and face f whose neighbour s across f is a design
// cell (the faces that carry latches), polling the budget every 64 cells.
template <class Fn>
void forEachLatchedFace(const geometry::ShapeMap& design, Deadline& budget, Fn&& fn) {
  for (std::size_t q = 0; q < design.size(); ++q)
    for (geometry::Direction f : geometry::kDirections) {
      if (f == geometry::Direction::East && (q & 0x3f) == 0) budget.poll();
      const int s = design.indexOf(geometry::neighbour(design.cells()[q], f));
      if (s >= 0) fn(q, f, static_cast<std::size_t>(s));
    }
}

// The design cells beside s to the left and to the right of f: the row criterion's side
// neighbours of the site across face f.
static std::vector<Term> sideTerms(const Invariant& inv, const geometry::ShapeMap& design,
                                   std::size_t s, geometry::Direction f) {
  std::vector<Term> sides;
  for (geometry::Direction side : {geometry::leftOf(f), geometry::rightOf(f)}) {
    const int t = design.indexOf(geometry::neighbour(design.cells()[s], side));
    if (t >= 0) sides.push_back(inv.cell(static_cast<std::size_t>(t)));
  }
  return sides;
}

// The first cell of s's run across f (the run runs from there towards rightOf(f)).
static Cell runStart(const geometry::ShapeMap& design, std::size_t s, geometry::Direction f) {
  const Cell back = geometry::neighbour({0, 0}, geometry::leftOf(f));
  Cell start = design.cells()[s];
  while (design.indexOf({start.x + back.x, start.y + back.y}) >= 0)
    start = {start.x + back.x, start.y + back.y};
  return start;
}

// "The run from `start` across f holds a block": the cell itself for a one-cell run, else the
// disjunction of its cells, defined in `inv`.
static Term runHolds(Invariant& inv, const geometry::ShapeMap& design, Cell start,
                     geometry::Direction f) {
  const Cell fwd = geometry::neighbour({0, 0}, geometry::rightOf(f));
  std::vector<Term> run;
  for (Cell c = start; design.indexOf(c) >= 0; c = {c.x + fwd.x, c.y + fwd.y})
    run.push_back(inv.cell(static_cast<std::size_t>(design.indexOf(c))));
  return run.size() == 1 ? run[0] : inv.define(false, run);
}

// The face state as a function of the structure: what the row criterion says of the site s
// across the face (done when s holds a block, open when s's run across the face holds none,
// corner when a side neighbour of s holds one, closed otherwise; 00 when q holds no block), as
// two equivalences per face bit. Where the protocol keeps its faces faithful to `row` these are
// inductive together with the cell templates, and they replace the face latches by the cells
// for the solver: one definition per bit instead of a clause per cube and value.
void addFaceFunctionCandidates(Invariant& inv, const Circuit& circuit,
                               const geometry::ShapeMap& design, Deadline& budget) {
  if (!circuit.protocol) return;
  // One definition per run, identified by its first cell and its axis.
  std::map<std::pair<std::size_t, int>, Term> runMemo;
  forEachLatchedFace(design, budget, [&](std::size_t q, geometry::Direction f, std::size_t s) {
    const Term pq = inv.cell(q), ps = inv.cell(s);
    std::vector<Term> sideOrBlock{ps};
    for (const Term t : sideTerms(inv, design, s, f)) sideOrBlock.push_back(t);
    const Cell start = runStart(design, s, f);
    const bool horizontal = geometry::neighbour({0, 0}, geometry::leftOf(f)).x != 0;
    const std::pair<std::size_t, int> key{static_cast<std::size_t>(design.indexOf(start)),
                                          horizontal ? 0 : 1};
    auto it = runMemo.find(key);
    if (it == runMemo.end()) it = runMemo.emplace(key, runHolds(inv, design, start, f)).first;
    const Term runEmpty{it->second.ref, !it->second.negated};
    const Term e0 = inv.define(true, {pq, inv.define(false, {ps, runEmpty})});
    const Term e1 = inv.define(true, {pq, inv.define(false, sideOrBlock)});
    for (int bit = 0; bit < 2; ++bit) {
      const Term b = inv.faceBit(q, f, bit), e = bit == 0 ? e0 : e1;
      inv.clauses.push_back({{b.ref, true}, e});
      inv.clauses.push_back({b, {e.ref, true}});
    }
  });
}

void addFaceCandidates(Invariant& inv, const Circuit& circuit, const geometry::ShapeMap& design,
                       Deadline& budget) {
  if (!circuit.protocol) return;
  forEachLatchedFace(design, budget, [&](std::size_t q, geometry::Direction f, std::size_t s) {
    const Term b0 = inv.faceBit(q, f, 0), b1 = inv.faceBit(q, f, 1);
    const Term nb0{b0.ref, true}, nb1{b1.ref, true};
    const Term pq = inv.cell(q), npq = inv.cell(q, true);
    const Term ps = inv.cell(s), nps = inv.cell(s, true);
    // No block: the byte is 0. Block beside block: done.
    inv.clauses.push_back({pq, nb0});
    inv.clauses.push_back({pq, nb1});
    inv.clauses.push_back({npq, nps, b0});
    inv.clauses.push_back({npq, nps, b1});
    // Beside an empty site s: the value as a function of s's side neighbours and its run
    // across f (the row criterion's inputs), one clause per value excluded per cube.
    const std::vector<Term> sides = sideTerms(inv, design, s, f);
    const Term runAny = runHolds(inv, design, runStart(design, s, f), f);
    const std::size_t cubes = std::size_t{1} << (sides.size() + 1);
    for (std::size_t cube = 0; cube < cubes; ++cube) {
      std::vector<Term> negCube{npq, ps};
      bool consistent = true;
      for (std::size_t k = 0; k < sides.size(); ++k) {
        const bool on = (cube >> k) & 1u;
        if (on && !((cube >> sides.size()) & 1u)) consistent = false;  // a side block is in the run
        negCube.push_back({sides[k].ref, on});
      }
      const bool runOn = (cube >> sides.size()) & 1u;
      negCube.push_back({runAny.ref, runOn});
      if (!consistent) continue;
      for (int v = 0; v < 4; ++v) {
        std::vector<Term> c = negCube;
        c.push_back({b0.ref, (v & 1) != 0});
        c.push_back({b1.ref, (v & 2) != 0});
        inv.clauses.push_back(std::move(c));
      }
    }
  });
}

namespace {

// Drops every active candidate that a reachable state falsifies, with no SAT call: random
// attachment orders, 64 at a time (one per bit of a word), simulated on the circuit itself, each
// step attaching a site drawn uniformly from the sites the circuit finds attachable. Such a
// clause is in no inductive invariant that holds initially, so Houdini reaches the same fixpoint;
// it only needs fewer steps (each a SAT call on the whole step encoding, and a step usually
// drops one or two candidates, where one simulated run drops thousands at once). Batches run
// until two in a row drop nothing, at most `maxBatches`, and not past `stopAt`. Deterministic:
// the seed is fixed. Returns the number of candidates dropped.
std::size_t simulateAndFilter(const Circuit& circuit, const Invariant& all,
                              std::vector<bool>& active, Deadline& deadline,
                              std::chrono::steady_clock::time_point stopAt,
                              std::size_t maxBatches) {
  using Word = std::uint64_t;
  constexpr Word kAll = ~Word{0};
  const Aig& g = circuit.aig;
  const std::size_t inputs = g.inputCount(), latches = g.latchCount();
  const std::size_t base = 1 + inputs + latches, n = circuit.block.size();
  std::vector<Word> v(g.maxVar() + 1, 0);
  const auto value = [&](Lit l) { return v[varOf(l)] ^ (isNegated(l) ? kAll : 0); };
  const auto evaluate = [&]() {
    for (std::size_t k = 0; k < g.gateCount(); ++k) {
      const Aig::Gate& gate = g.gateOf(static_cast<std::uint32_t>(base + k));
      v[base + k] = value(gate.a) & value(gate.b);
    }
  };
  // The invariant's state variables as circuit literals.
  std::vector<Lit> stateLit(all.vars(), kFalse);
  for (std::size_t i = 0; i < n; ++i) {
    stateLit[i] = circuit.block[i];
    if (circuit.face.empty()) continue;
    for (int d = 0; d < 4; ++d)
      for (int b = 0; b < 2; ++b) stateLit[all.cells + 8 * i + 2 * d + b] = circuit.face[i][d][b];
  }
  std::vector<Word> defs(all.defs.size());
  const auto termWord = [&](Term t) {
    const Word w = t.ref < all.vars() ? value(stateLit[t.ref]) : defs[t.ref - all.vars()];
    return t.negated ? ~w : w;
  };
  std::vector<std::size_t> standing;
  for (std::size_t j = 0; j < all.clauses.size(); ++j)
    if (active[j]) standing.push_back(j);
  std::size_t dropped = 0;
  const auto filter = [&]() {
    for (std::size_t d = 0; d < all.defs.size(); ++d) {
      const Definition& def = all.defs[d];
      Word w = def.conjunction ? kAll : 0;
      for (Term t : def.args) w = def.conjunction ? (w & termWord(t)) : (w | termWord(t));
      defs[d] = w;
    }
    std::size_t kept = 0;
    for (const std::size_t j : standing) {
      Word w = 0;
      for (Term t : all.clauses[j]) w |= termWord(t);
      if (w == kAll)
        standing[kept++] = j;
      else
        active[j] = false, ++dropped;
    }
    standing.resize(kept);
  };
  std::mt19937_64 random(0x9e3779b97f4a7c15ull);
  std::array<std::size_t, 64> chosen{}, seen{};
  std::size_t marker = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (circuit.cellLatch[i] < 0) marker = i;
  std::size_t quiet = 0;
  for (std::size_t batch = 0; batch < maxBatches && quiet < 2 && !standing.empty(); ++batch) {
    if (std::chrono::steady_clock::now() >= stopAt) break;
    const std::size_t before = dropped;
    std::fill(v.begin(), v.end(), 0);
    for (std::size_t l = 0; l < latches; ++l) v[1 + inputs + l] = g.latch(l).init ? kAll : 0;
    for (std::size_t step = 0;; ++step) {
      if ((step & 0xf) == 0) {
        deadline.poll();
        // A batch costs two evaluations of the circuit per step and one step per cell, so it
        // grows with the square of the design: on a large one the clock ends it part-way (the
        // states visited are reachable all the same).
        if (std::chrono::steady_clock::now() >= stopAt) break;
      }
      evaluate();
      filter();
      // Each run attaches a site drawn uniformly from its attachable ones (reservoir sampling);
      // a run with none (complete, or a dead end) names the marker, which no rule set attaches:
      // a stutter step, its state unchanged.
      chosen.fill(marker);
      seen.fill(0);
      Word any = 0;
      for (std::size_t i = 0; i < n; ++i) {
        Word w = value(circuit.attachable[i]);
        any |= w;
        while (w != 0) {
          const int lane = std::countr_zero(w);
          w &= w - 1;
          if (random() % ++seen[static_cast<std::size_t>(lane)] == 0)
            chosen[static_cast<std::size_t>(lane)] = i;
        }
      }
      if (any == 0 || standing.empty()) break;
      for (std::size_t b = 0; b < circuit.siteInputs.size(); ++b) {
        Word w = 0;
        for (std::size_t lane = 0; lane < 64; ++lane)
          if ((chosen[lane] >> b) & 1u) w |= Word{1} << lane;
        v[varOf(circuit.siteInputs[b])] = w;
      }
      evaluate();
      std::vector<Word> nextLatch(latches);
      for (std::size_t l = 0; l < latches; ++l) nextLatch[l] = value(g.latch(l).next);
      for (std::size_t l = 0; l < latches; ++l) v[1 + inputs + l] = nextLatch[l];
    }
    quiet = dropped == before ? quiet + 1 : 0;
  }
  return dropped;
}

// The limit that stopped a SAT call or a poll (a solve() that returns 0 was stopped by the
// deadline, its terminator).
Limit limitOf(const Deadline& deadline) {
  if (deadline.limit() != Limit::None) return deadline.limit();
  return interruptRequested() ? Limit::Interrupted : Limit::Time;
}

// proveByInduction's work, which may throw LimitReached from a poll of the deadline while it
// builds; `result` holds what was counted so far.
// With `cubes`, the protocols' face candidates include the cube clauses (addFaceCandidates).
InductionResult houdini(const Circuit& circuit, const geometry::ShapeMap& design,
                        Deadline& deadline,
                        const std::function<void(const std::string&)>& progress,
                        InductionResult& result, bool cubes) {
  Invariant all = candidateInvariant(design, &deadline);
  addFaceFunctionCandidates(all, circuit, design, deadline);
  if (cubes) addFaceCandidates(all, circuit, design, deadline);
  addSupportCandidates(all, circuit, design, deadline);
  result.candidates = all.clauses.size();
  const std::size_t n = design.size();
  const auto stopped = [&]() {
    result.status = InductionResult::Status::Limit;
    result.limit = limitOf(deadline);
    return result;
  };

  // Candidates false in the initial state go first.
  std::vector<bool> active = clausesInitiallyTrue(circuit, all);
  {
    // Simulation gets a tenth of the time left, at most 20 s (its batches stop by themselves
    // once two in a row drop nothing: well under a second each up to 1,600 cells).
    const double share = std::min(deadline.remaining() / 10, 20.0);
    const auto stopAt = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(share));
    const std::size_t before = result.candidates;
    const std::size_t simulated = simulateAndFilter(circuit, all, active, deadline, stopAt, 64);
    if (progress)
      progress("induction: simulation dropped " + std::to_string(simulated) + " of " +
               std::to_string(before) + " candidates");
  }

  const Disposable<CaDiCaL::Solver> solverOwner = makeDisposable<CaDiCaL::Solver>();
  CaDiCaL::Solver& solver = *solverOwner;
  solver.connect_terminator(&deadline.terminator());
  Cnf cnf(solver, &deadline);
  // Every variable this proof will use, at once (Cnf::reserve): the step, both copies of the
  // definitions, and per candidate a guard (one per round, and a round drops one at least) and
  // its literal f (the chunked driver), or the batched driver's three literals.
  const std::size_t candidates = all.clauses.size();
  cnf.reserve(circuit.aig.inputCount() + circuit.aig.latchCount() + circuit.aig.gateCount() +
              2 * all.defs.size() + (circuit.protocol ? 3 * candidates : 2 * candidates) + 1024);
  const StepEncoding step = encodeStep(cnf, circuit, all);
  // Named references, not a structured binding: clang 14 cannot capture those in a lambda.
  const auto& cur = step.cur;
  const auto& nxt = step.nxt;
  const auto& curDefs = step.curDefs;
  const auto& nxtDefs = step.nxtDefs;
  const auto holdsNext = [&](std::size_t j) {
    for (Term t : all.clauses[j])
      if (Cnf::isTrue(solver, termLit(all, nxt, nxtDefs, t))) return true;
    return false;
  };

  // Two drivers of the same fixpoint. Where few candidates drop (the cell templates, the face
  // functions, and whatever simulation left) one small SAT call per candidate is cheapest
  // (bench/RESULTS.md: 3x less CPU for row on square-10 than the batched driver; for alg2-fixed
  // on the 20 x 20 square 29 s against 125 s for one call asking for any failing candidate);
  // the face cube candidates drop in bulk, where one call per counterexample step is (2x on
  // alg2, square-06).
  const bool batched = cubes;
  std::vector<int> a, y, fails, groupGuard;
  std::size_t groupSize = 1;
  int anyFails = 0;
  const auto assumeActive = [&]() {
    for (const int g : groupGuard) solver.assume(g);
  };
  if (!batched) {
  // Houdini. Each round switches the clauses of the candidates still standing on with one guard
  // literal, checks every one of them against a step from their conjunction, and drops the
  // failures (with every other candidate the same counterexample step falsifies). A round that
  // drops nothing is the fixpoint: every remaining clause is preserved by a step from the
  // conjunction of the remaining ones.
  //
  // The candidates are asked in chunks: f[j] implies that candidate j is false after the step,
  // and one SAT call asks, through a constraint (a clause for that call alone), whether some
  // f[j] of the chunk holds. UNSAT keeps the whole chunk; a model drops every candidate it
  // falsifies and the rest of the chunk is asked again. The chunk doubles after each UNSAT
  // answer, up to kMaxChunk, and halves after a SAT one: where nearly every candidate holds
  // (the cell templates after the simulation) that is one call per few hundred candidates
  // instead of one each, and each call on a large step has a cost of its own (on the 100 x 100
  // square, 20,000 of them were most of the proof). The fixpoint is the same: Houdini's greatest
  // inductive subset does not depend on the order in which failures are found.
  constexpr std::size_t kMaxChunk = 256;
  std::vector<int> f(all.clauses.size(), 0);
  for (std::size_t j = 0; j < all.clauses.size(); ++j) {
    if ((j & 0xfff) == 0) deadline.poll();
    if (!active[j]) continue;
    f[j] = cnf.fresh();
    for (Term t : all.clauses[j]) cnf.clause({-f[j], -termLit(all, nxt, nxtDefs, t)});
  }
  std::size_t chunk = 16;
  for (;;) {
    ++result.rounds;
    const int guard = cnf.fresh();
    std::vector<std::size_t> standing;
    for (std::size_t j = 0; j < all.clauses.size(); ++j) {
      if ((j & 0xfff) == 0) deadline.poll();
      if (!active[j]) continue;
      standing.push_back(j);
      solver.add(-guard);
      for (Term t : all.clauses[j]) solver.add(termLit(all, cur, curDefs, t));
      solver.add(0);
    }
    std::size_t dropped = 0;
    for (std::size_t lo = 0; lo < standing.size();) {
      if (deadline.expired()) return stopped();
      const std::size_t hi = std::min(standing.size(), lo + chunk);
      bool asked = false;
      for (std::size_t k = lo; k < hi; ++k)
        if (active[standing[k]]) solver.constrain(f[standing[k]]), asked = true;
      if (!asked) {
        lo = hi;
        continue;
      }
      solver.constrain(0);
      solver.assume(guard);
      ++result.satCalls;
      const int res = solver.solve();
      if (res == 0) return stopped();
      if (res == 20) {
        lo = hi;
        chunk = std::min(2 * chunk, kMaxChunk);
        continue;
      }
      for (std::size_t k = 0; k < all.clauses.size(); ++k)
        if (active[k] && !holdsNext(k)) active[k] = false, ++dropped;
      chunk = std::max<std::size_t>(1, chunk / 2);
    }
    solver.add(-guard);
    solver.add(0);
    if (progress)
      progress("induction round " + std::to_string(result.rounds) + ": " +
               std::to_string(standing.size()) + " candidates, " + std::to_string(dropped) +
               " dropped");
    if (dropped == 0) break;
  }

  } else {
  // Houdini, one SAT call per counterexample step. Every candidate j has an activation literal
  // a[j] (its clause over the state before the step holds when a[j] does) and a literal y[j]
  // that is false only when the clause fails after the step; one permanent clause asks, under
  // the assumption `anyFails`, for some active candidate with y false. Each model is a step from
  // the conjunction of the active candidates that falsifies some of them: all it falsifies are
  // dropped (deactivated for good by the unit -a[j]). UNSAT is the fixpoint: every remaining
  // clause is preserved by a step from the conjunction of the remaining ones.
  //
  // The active candidates are switched on through groups of about sqrt(m): one guard literal
  // per group implies a[j] for its active members, and a group that loses a member gets a fresh
  // guard (the old one retired by a unit). Assuming every a[j] instead, each a decision level
  // of its own, has CaDiCaL run through conflict after conflict for minutes on a large design
  // (200,000 face candidates on the 50 × 50 square), a stretch in which it never asks its
  // terminator, so no time limit could end it; a few hundred guards do not.
  const std::size_t m = all.clauses.size();
  a.resize(m), y.resize(m);
  fails.resize(m);
  anyFails = cnf.fresh();
  for (std::size_t j = 0; j < m; ++j) a[j] = cnf.fresh(), y[j] = cnf.fresh(), fails[j] = cnf.fresh();
  solver.add(-anyFails);
  for (std::size_t j = 0; j < m; ++j) solver.add(fails[j]);
  solver.add(0);
  for (std::size_t j = 0; j < m; ++j) {
    if ((j & 0xfff) == 0) deadline.poll();
    solver.add(-a[j]);
    for (Term t : all.clauses[j]) solver.add(termLit(all, cur, curDefs, t));
    solver.add(0);
    for (Term t : all.clauses[j]) cnf.clause({y[j], -termLit(all, nxt, nxtDefs, t)});
    cnf.clause({-fails[j], -y[j]});
    cnf.clause({-fails[j], a[j]});
    if (!active[j]) cnf.clause({-a[j]});
  }
  while (groupSize * groupSize < m) ++groupSize;
  groupGuard.assign((m + groupSize - 1) / groupSize, 0);
  const auto guardGroup = [&](std::size_t g) {
    if (groupGuard[g] != 0) cnf.clause({-groupGuard[g]});
    groupGuard[g] = cnf.fresh();
    for (std::size_t j = g * groupSize; j < std::min(m, (g + 1) * groupSize); ++j)
      if (active[j]) cnf.clause({-groupGuard[g], a[j]});
  };
  for (std::size_t g = 0; g < groupGuard.size(); ++g) guardGroup(g);
  for (;;) {
    if (deadline.expired()) return stopped();
    ++result.rounds;
    assumeActive();
    solver.assume(anyFails);
    ++result.satCalls;
    const int res = solver.solve();
    if (res == 0) return stopped();
    if (res == 20) break;
    // Read the whole model before any clause is added (that ends it).
    std::vector<std::size_t> dropped;
    std::size_t standing = 0;
    for (std::size_t k = 0; k < m; ++k) {
      standing += active[k];
      if (active[k] && !holdsNext(k)) dropped.push_back(k);
    }
    if (progress)
      progress("induction step " + std::to_string(result.rounds) + ": " +
               std::to_string(standing) + " candidates, " + std::to_string(dropped.size()) +
               " dropped");
    if (dropped.empty()) throw std::logic_error("Houdini: a failing step dropped no candidate");
    std::size_t lastGroup = groupGuard.size();
    for (const std::size_t k : dropped) {
      active[k] = false;
      cnf.clause({-a[k]});
    }
    for (const std::size_t k : dropped)  // ascending, so each group once
      if (k / groupSize != lastGroup) guardGroup(lastGroup = k / groupSize);
  }

  }

  Invariant survivors;
  survivors.cells = n;
  survivors.defs = all.defs;
  for (std::size_t j = 0; j < all.clauses.size(); ++j)
    if (active[j]) survivors.clauses.push_back(all.clauses[j]);
  result.invariant = survivors.pruned();

  // Inv ⇒ ¬bad, in solvers of their own holding only the cone of each kind of bad state: three
  // narrow questions are far easier than their disjunction on the whole step (on the 40 x 40
  // square, row, 27 s of 41 went to that one query).
  ++result.satCalls;
  const std::optional<std::string> bad = badStateAllowed(circuit, design, result.invariant,
                                                         deadline);
  if (!bad) return stopped();
  if (bad->empty()) {
    result.status = InductionResult::Status::Proved;
  } else {
    const char* kind = *bad == "blocked"   ? "a blocked site"
                       : *bad == "trapped" ? "a trapped site"
                                           : "a dead end";
    result.reason = std::string("the ") + std::to_string(survivors.clauses.size()) +
                    " inductive template clauses allow a state with " + kind +
                    " (maybe unreachable)";
  }
  return result;
}

}  // namespace

InductionResult proveByInduction(const Circuit& circuit, const geometry::ShapeMap& design,
                                 Deadline& deadline,
                                 const std::function<void(const std::string&)>& progress) {
  InductionResult result;
  try {
    // The protocols first with the face functions alone (few candidates, each a definition of
    // the face by the cells); only where that proves nothing, again with the cube clauses too,
    // which Houdini thins from many more candidates (and which cover protocol states that are
    // not a function of the structure).
    houdini(circuit, design, deadline, progress, result, false);
    if (!circuit.protocol || result.status != InductionResult::Status::NotProved) return result;
    if (progress) progress("induction: again, with the face cube candidates");
    InductionResult again;
    again.rounds = result.rounds;
    again.satCalls = result.satCalls;
    result = again;
    return houdini(circuit, design, deadline, progress, result, true);
  } catch (const LimitReached& e) {
    result.limit = e.limit;
  } catch (const std::bad_alloc&) {
    // The system refused memory before the limit was reached (ulimit -v): still an answer.
    result.limit = Limit::Memory;
  }
  result.status = InductionResult::Status::Limit;
  return result;
}

}  // namespace cairn::verifier::symbolic
