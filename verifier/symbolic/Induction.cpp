#include "verifier/symbolic/Induction.h"

#include <map>
#include <new>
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

void addFaceCandidates(Invariant& inv, const Circuit& circuit, const geometry::ShapeMap& design,
                       Deadline& budget) {
  if (!circuit.protocol) return;
  using geometry::Direction;
  const auto index = [&](Cell c) { return design.indexOf(c); };
  for (std::size_t q = 0; q < design.size(); ++q)
    for (Direction f : geometry::kDirections) {
      if (f == Direction::East && (q & 0x3f) == 0) budget.poll();
      const int si = index(geometry::neighbour(design.cells()[q], f));
      if (si < 0) continue;
      const auto s = static_cast<std::size_t>(si);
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
      std::vector<Term> sides, run;
      for (Direction side : {geometry::leftOf(f), geometry::rightOf(f)}) {
        const int t = index(geometry::neighbour(design.cells()[s], side));
        if (t >= 0) sides.push_back(inv.cell(static_cast<std::size_t>(t)));
      }
      const Cell back = geometry::neighbour({0, 0}, geometry::leftOf(f));
      Cell start = design.cells()[s];
      while (index({start.x + back.x, start.y + back.y}) >= 0) start = {start.x + back.x, start.y + back.y};
      for (Cell c = start; index(c) >= 0; c = {c.x - back.x, c.y - back.y})
        run.push_back(inv.cell(static_cast<std::size_t>(index(c))));
      const Term runAny = run.size() == 1 ? run[0] : inv.define(false, run);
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
    }
}

namespace {

// The limit that stopped a SAT call or a poll (a solve() that returns 0 was stopped by the
// deadline, its terminator).
Limit limitOf(const Deadline& deadline) {
  if (deadline.limit() != Limit::None) return deadline.limit();
  return interruptRequested() ? Limit::Interrupted : Limit::Time;
}

// proveByInduction's work, which may throw LimitReached from a poll of the deadline while it
// builds; `result` holds what was counted so far.
InductionResult houdini(const Circuit& circuit, const geometry::ShapeMap& design,
                        Deadline& deadline,
                        const std::function<void(const std::string&)>& progress,
                        InductionResult& result) {
  Invariant all = candidateInvariant(design, &deadline);
  addFaceCandidates(all, circuit, design, deadline);
  addSupportCandidates(all, circuit, design, deadline);
  result.candidates = all.clauses.size();
  const std::size_t n = design.size();
  const auto stopped = [&]() {
    result.status = InductionResult::Status::Limit;
    result.limit = limitOf(deadline);
    return result;
  };

  // Candidates false in the initial state go first.
  const std::vector<bool> init = initialState(circuit, all);
  const std::vector<bool> initDefs = evaluateDefinitions(all, init);
  std::vector<bool> active(all.clauses.size(), false);
  for (std::size_t j = 0; j < all.clauses.size(); ++j)
    for (Term t : all.clauses[j]) active[j] = active[j] || termValue(all, init, initDefs, t);

  const Disposable<CaDiCaL::Solver> solverOwner = makeDisposable<CaDiCaL::Solver>();
  CaDiCaL::Solver& solver = *solverOwner;
  solver.connect_terminator(&deadline);
  Cnf cnf(solver, &deadline);
  // Every variable this proof will use, at once (Cnf::reserve): the step, both copies of the
  // definitions, and per candidate a guard (one per round, and a round drops one at least) or
  // the batched driver's three literals.
  const std::size_t candidates = all.clauses.size();
  cnf.reserve(circuit.aig.inputCount() + circuit.aig.latchCount() + circuit.aig.gateCount() +
              2 * all.defs.size() + (circuit.protocol ? 3 * candidates : candidates) + 1024);
  const StepEncoding step = encodeStep(cnf, circuit, all);
  // Named references, not a structured binding: clang 14 cannot capture those in a lambda.
  const auto& map = step.map;
  const auto& cur = step.cur;
  const auto& nxt = step.nxt;
  const auto& curDefs = step.curDefs;
  const auto& nxtDefs = step.nxtDefs;
  const auto holdsNext = [&](std::size_t j) {
    for (Term t : all.clauses[j])
      if (Cnf::isTrue(solver, termLit(all, nxt, nxtDefs, t))) return true;
    return false;
  };

  // Two drivers of the same fixpoint. Without face candidates few candidates drop and one small
  // SAT call per candidate is cheapest (bench/RESULTS.md: 3x less CPU for row on square-10 than
  // the batched driver); the protocol rule sets' thousands of face candidates drop in bulk, where
  // one call per counterexample step is (2x on alg2, square-06).
  const bool batched = circuit.protocol;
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
  for (;;) {
    ++result.rounds;
    const int guard = cnf.fresh();
    for (std::size_t j = 0; j < all.clauses.size(); ++j) {
      if ((j & 0xfff) == 0) deadline.poll();
      if (!active[j]) continue;
      solver.add(-guard);
      for (Term t : all.clauses[j]) solver.add(termLit(all, cur, curDefs, t));
      solver.add(0);
    }
    std::size_t dropped = 0, standing = 0;
    for (std::size_t j = 0; j < all.clauses.size(); ++j) standing += active[j];
    for (std::size_t j = 0; j < all.clauses.size(); ++j) {
      if (!active[j]) continue;
      if (deadline.expired()) return stopped();
      solver.assume(guard);
      for (Term t : all.clauses[j]) solver.assume(-termLit(all, nxt, nxtDefs, t));
      ++result.satCalls;
      const int res = solver.solve();
      if (res == 0) return stopped();
      if (res == 20) continue;
      for (std::size_t k = 0; k < all.clauses.size(); ++k)
        if (active[k] && !holdsNext(k)) active[k] = false, ++dropped;
    }
    solver.add(-guard);
    solver.add(0);
    if (progress)
      progress("induction round " + std::to_string(result.rounds) + ": " +
               std::to_string(standing) + " candidates, " + std::to_string(dropped) + " dropped");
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

  // Inv ⇒ ¬bad.
  if (batched) {
    assumeActive();
    solver.assume(-anyFails);
  } else {
    const int guard = cnf.fresh();
    for (const auto& c : survivors.clauses) {
      solver.add(-guard);
      for (Term t : c) solver.add(termLit(all, cur, curDefs, t));
      solver.add(0);
    }
    solver.assume(guard);
  }
  solver.assume(Cnf::lit(map, circuit.bad));
  ++result.satCalls;
  const int res = solver.solve();
  if (res == 0) return stopped();
  if (res == 20) {
    result.status = InductionResult::Status::Proved;
  } else {
    const char* kind = Cnf::isTrue(solver, Cnf::lit(map, circuit.blocked))   ? "a blocked site"
                       : Cnf::isTrue(solver, Cnf::lit(map, circuit.trapped)) ? "a trapped site"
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
    return houdini(circuit, design, deadline, progress, result);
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
