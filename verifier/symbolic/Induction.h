#pragma once
// The induction engine: candidate invariant clauses from templates, the largest inductive subset
// by the Houdini fixpoint, and a proof when that subset excludes every bad state. It never claims
// a counterexample: a bad state allowed by the surviving clauses may be unreachable.
//
// Templates (each valid for some designs and rule sets, none assumed: Houdini keeps only what is
// inductive):
// - run intervals: every row run and column run of the design holds one interval of blocks. The
//   naive form is ¬P[a] ∨ P[b] ∨ ¬P[c] for all a < b < c of a run, cubic in its length (10^6
//   clauses on a 40 × 40). We group the triples by their middle b: their conjunction is
//   ¬B[b] ∨ P[b] ∨ ¬A[b] with B[b] = P[0] ∨ … ∨ P[b-1] and A[b] = P[b+1] ∨ … (definitions,
//   built as chains of two-input ors), so a run of length L costs L clauses and 2L definitions,
//   and the conjunction over b is exactly the conjunction of the triples. The grouping is coarser
//   for Houdini (it drops a whole middle at once), which only matters where some triples of a
//   middle are inductive and others are not.
// - line intervals: the y values that hold blocks form an interval, and so do the x values (true
//   of every connected structure, which every rule set keeps), with Y[y] the or of line y;
// - overlap: when lines y and y+1 both hold blocks, some column holds blocks in both (again true
//   of every connected structure; with one run per line it says consecutive intervals overlap);
//   likewise for consecutive columns.
// - run overlaps: when two runs of consecutive lines that touch both hold blocks, some cell of
//   one and its neighbour in the other both do (the line overlap, run by run; left out where
//   both lines have one run, since it is then the line overlap itself);
// - run trees: on a hole-free design the runs of one axis, adjacent where they touch, form a
//   tree, and the runs holding blocks of a connected structure form a subtree of it (for each
//   run b, at most one of the subtrees beyond b's neighbours holds blocks unless b does). This
//   is inductive on its own for every rule set (an attached site lies in a run that holds a
//   block or touches one that does);
// - face functions (alg2, alg2-fixed only): for a block q and a design site s across its face f,
//   each face bit is equivalent to its value under the row criterion: 00 when q is empty, done
//   when s holds a block, else open when s's run across f holds none, corner when a side
//   neighbour of s holds one, closed otherwise. Where these do not prove the design, Houdini runs
//   again with face cubes added: for each cube over s's two side neighbours and "s's run across
//   f holds a block", one clause per face value excluded (Houdini keeps what the cube allows).
// - support (over-approximating circuits only, alg1): a block other than the marker has a block
//   beside it that is nearer the marker, by the distance through design cells. Alg 1 grows the
//   structure outwards along the perimeter, and the clauses exclude the disconnected states
//   that the interval clauses allow on designs whose runs a gap splits (rooms, rings, spirals):
//   from such a state the abstraction can reach a blocked one.
// Before Houdini, random attachment orders simulated on the circuit drop every candidate that a
// reachable state falsifies (no such clause is in any inductive invariant holding initially), so
// Houdini's SAT calls are left mostly with clauses that hold, and it asks them in chunks (one
// call for up to 256 candidates, Induction.cpp) rather than one call each.
// On rectangles the cell clauses are satisfied exactly by the convex polyominoes containing the
// marker, which is what `row` reaches, and they are inductive for `row` there. On designs whose
// lines meet S in several runs (U, comb, spiral) the run interval clauses alone are inductive
// for `row` (a site with a neighbour in its run extends that run's interval; one without must
// find its run empty), they exclude a blocked site (two blocks of one run around an empty cell)
// and, on hole-free designs, a trapped one (an enclosed empty region is bounded within its row
// run by blocks on both sides); the dead end is excluded by the line, overlap and run-tree
// clauses together, which SAT checks per design: on a 3-wide spiral corridor the line clauses
// alone admit a dead end made of pieces in different turns of the corridor, which the run trees
// and run overlaps rule out. bench_induction_coverage finds no design of up to 8 cells (with or
// without holes) where explicit search proves row, physical, adjacent, alg2 or alg2-fixed and
// induction does not, and no library design for row, physical or adjacent (bench/RESULTS.md;
// added candidates never prove less: the greatest inductive subset of a larger set contains
// that of a smaller one).

#include <cstddef>
#include <functional>
#include <string>

#include "geometry/ShapeMap.h"
#include "verifier/SearchTypes.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Cnf.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::verifier::symbolic {

// Every template instance for the design, before Houdini. With a budget, polls it (it may throw
// LimitReached).
Invariant candidateInvariant(const geometry::ShapeMap& design, Deadline* budget = nullptr);

// The protocols' face-function candidates (see "face functions" above): for every face that
// carries latches, each bit equivalent to its value under the row criterion, two clauses per bit
// over a definition of the cells alone. Adds nothing for a circuit without face latches. Polls
// the budget (it may throw LimitReached).
void addFaceFunctionCandidates(Invariant& inv, const Circuit& circuit,
                               const geometry::ShapeMap& design, Deadline& budget);

struct InductionResult {
  enum class Status { Proved, NotProved, Limit } status = Status::NotProved;
  Limit limit = Limit::None;
  Invariant invariant;  // the surviving clauses (pruned), also when not proved
  std::size_t candidates = 0;
  std::size_t rounds = 0;
  std::size_t satCalls = 0;
  std::string reason;  // why not proved
};

// Every limit of `deadline` (time, memory, an interruption) is honoured while the candidates and
// the CNF are built as well as in each SAT call: then the status is Limit, with the limit.
InductionResult proveByInduction(const Circuit& circuit, const geometry::ShapeMap& design,
                                 Deadline& deadline,
                                 const std::function<void(const std::string&)>& progress = {});

}  // namespace cairn::verifier::symbolic
