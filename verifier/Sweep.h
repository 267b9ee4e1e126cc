#pragma once
// Whole-class verification (`cairn sweep`): a rule set checked on every free polyomino
// of M..N cells (geometry/Polyominoes.h) with the marker at every cell, each marker position
// counted once per orbit of the design's own symmetry group.
//
// Symmetry. A rule set is *invariant* under a symmetry g of the square when verifying g(S) with
// marker g(m) gives what verifying S with marker m gives (same states, verdict, counterexample up
// to g). `adjacent`, `physical`, `row`, `alg2` and `alg2-fixed` are invariant under all eight
// symmetries; `alg1` only under the four rotations, because its robots follow the perimeter
// counterclockwise and a reflection turns that into clockwise (tests/test_sweep.cpp checks both
// claims on every design and marker of up to 7 cells, and that alg1 really differs on mirror
// images). So a free polyomino S stands for the configurations (g(S), g(m)[, g(e)]) for every
// symmetry g, marker m and (1A only) marker edge e, and two configurations need one verification
// when a symmetry under which the rule set is invariant maps one onto the other. For the fully
// invariant rule sets these classes are the orbits of the markers under the stabilizer of S; for
// alg1 a chiral S is checked in both mirror images. `markers` counts the classes verified,
// `markers_raw` the configurations they stand for (|S| per design, twice that for a chiral design
// under alg1, and one per free face of the marker for 1A).
//
// alg1 1A needs the marker's distinct edge (SPEC §2 `marker-edge`): the sweep tries every free
// face of the marker (every face whose neighbouring cell is not a design cell) as that edge, a
// marker without a free face is not a position for 1A. 1B and 1C are one rule set in the verifier
// (verifier/rules/Alg1.h); both names are accepted.
//
// Each class is verified with verifier::exploreCompact (verifier/CompactSearch.h), which is
// explore() without its set-up; designs are independent and shared among threads; results are
// folded in the enumeration order, so every count and every listed failure is the same whatever
// the number of threads, and a sweep stopped after the first k designs of a size can be continued
// from design k with the same outcome.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/Polyominoes.h"
#include "geometry/SquareSymmetry.h"
#include "verifier/Explorer.h"
#include "verifier/Property.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchTypes.h"

namespace cairn::verifier {

// One rule set of a sweep.
struct SweepRules {
  const RuleSetInfo* info = nullptr;
  std::string variant;  // one of info->variants by name (alg1: "1A", "1B" or "1C"); otherwise ""
  // "row", "alg1:1A": the name a sweep document's `rules` carries.
  std::string label() const;
  // The variant reads the marker edge: every free face of the marker is tried as that edge.
  bool perEdge() const {
    const RuleSetVariant* v = variant.empty() ? nullptr : info->findVariant(variant);
    return v != nullptr && v->needsMarkerEdge;
  }
};

// Parses "row", "alg1:1A" (or "alg1" with `defaultVariant`). Throws std::invalid_argument naming
// the known rule sets and variants.
SweepRules parseSweepRules(std::string_view token, std::string_view defaultVariant = {});

// The symmetries under which a rule set is invariant (see above), identity first.
std::vector<geometry::Symmetry> invariantSymmetries(const SweepRules& rules);

// One class of configurations, by a representative: the enumerated design (normalized canonical
// cells) turned by `orientation`, with the marker at the image of its cell `markerIndex` and, for
// 1A, the marker edge the image of face `edge` of that cell.
struct SweepCase {
  geometry::Symmetry orientation;
  std::uint32_t markerIndex = 0;  // into the enumerated design's cells
  std::optional<geometry::Direction> edge;
  std::uint32_t weight = 1;  // configurations this class stands for
};

struct SweepCases {
  std::vector<SweepCase> cases;    // one per class, in a fixed order
  std::uint32_t orientations = 1;  // orientations of the design the rule set tells apart
  std::uint32_t raw = 0;           // configurations: the sum of the weights
};

// A failing class: enough to write the design, the marker and the shortest counterexample.
struct SweepFailure {
  SweepCase where;
  Property kind = Property::DeadEnd;
  std::vector<geometry::Cell> trace;  // marker-relative
  std::vector<geometry::Cell> cells;  // the cells the violation names, marker-relative
};

// The outcome of one design under one rule set.
struct DesignOutcome {
  std::uint64_t classes = 0, raw = 0, orientations = 0;
  std::uint64_t states = 0, maxStates = 0, transitions = 0;
  // `incomplete` stays 0: a class an interruption stopped is no verdict (stoppedBy below); the
  // field is kept for the documents that carry it.
  std::uint64_t correct = 0, incomplete = 0;
  std::array<std::uint64_t, 3> counterexamples{};  // classes failing, by primary Property
  std::uint64_t counterexamplesRaw = 0;            // configurations they stand for
  double seconds = 0;                              // CPU time verifying them
  // Every failing class, in case order; empty when the design is correct everywhere.
  std::vector<SweepFailure> failures;
  // Not None when a limit (an interruption) cut a class's search short: the outcome is then no
  // result of the design, and a sweep must neither fold nor record it, but verify the design
  // again when it continues. The classes after that one are not verified at all.
  Limit stoppedBy = Limit::None;
  // The failure with the shortest counterexample (ties: the first), when any.
  const SweepFailure* shortest() const;
};

// Every class of configurations of `design` (normalized canonical cells, as enumerated) under a
// rule set invariant under `invariant`.
// \pre invariant is a subgroup of the square's symmetries containing the identity
SweepCases sweepCases(const std::vector<geometry::Cell>& design,
                      const std::vector<geometry::Symmetry>& invariant, bool perEdge);

// The design in the case's orientation, normalized (least x and y are 0), row-major.
std::vector<geometry::Cell> orientedCells(const std::vector<geometry::Cell>& design,
                                          const SweepCase& c);
// The case's marker in the frame of orientedCells().
geometry::Cell orientedMarker(const std::vector<geometry::Cell>& design, const SweepCase& c);

// The ShapeMap of a case: orientedCells() with the marker at orientedMarker(), `marker-edge` set
// for 1A, named `name`.
geometry::ShapeMap caseShape(const std::vector<geometry::Cell>& design, const SweepCase& c,
                             const std::string& name = {});

// Verifies every class of one design under one rule set. An interruption (verifier/Interrupt.h)
// that reaches a class's search ends it early with stoppedBy set.
DesignOutcome sweepDesign(const std::vector<geometry::Cell>& design, const SweepRules& rules);

// Whether the design passes SPEC §2 for robot width 1 (hole-free, connected, no concavity too
// narrow for two robots side by side).
bool robotBuildable(const std::vector<geometry::Cell>& design);

// Per rule set and size: the figures `cairn sweep` reports.
struct SweepRow {
  int cells = 0;
  std::uint64_t designsTotal = 0;  // free polyominoes of this size and class
  std::uint64_t designs = 0;       // of them, checked so far
  std::uint64_t buildable = 0;     // checked designs that pass robotBuildable
  std::uint64_t orientations = 0;  // checked designs counted per orientation the rule set tells apart
  std::uint64_t markers = 0;       // classes verified
  std::uint64_t markersRaw = 0;    // configurations they stand for
  std::uint64_t states = 0, maxStates = 0, transitions = 0;
  std::uint64_t correct = 0, incomplete = 0;
  std::array<std::uint64_t, 3> counterexamples{};  // classes, by primary Property
  std::uint64_t counterexamplesRaw = 0;            // configurations they stand for
  std::uint64_t failingDesigns = 0;
  std::uint64_t buildableFailingDesigns = 0;
  std::uint64_t buildableCounterexamples = 0;  // failing classes of buildable designs
  double cpuSeconds = 0;   // CPU time verifying (thread CPU clocks), summed over threads
  double wallSeconds = 0;  // this size, start to end (over every run when resumed)
  // The first failing design in enumeration order and its shortest counterexample.
  std::optional<std::uint64_t> firstFailingDesign;
  std::optional<SweepFailure> firstFailure;
  std::vector<geometry::Cell> firstFailingCells;  // normalized canonical cells

  std::uint64_t counterexampleTotal() const {
    return counterexamples[0] + counterexamples[1] + counterexamples[2];
  }
  bool complete() const { return designs == designsTotal; }
  void add(const DesignOutcome& o, bool buildable);
};

// Throws std::invalid_argument naming the first figure of `row` that no sweep can have written
// (counts that do not add up, more of a kind than designs, a first failure outside its design),
// so that a sweep state read back is checked before it is continued. The number of designs of
// the size is checked by runSweep, which enumerates them.
void checkSweepRow(const SweepRow& row);

// Where a sweep stands: finished rows, and the size under way (designs [0, designs) done).
struct SweepState {
  std::vector<std::vector<SweepRow>> rows;  // per rule set, ascending cells
};

struct SweepProgress {
  int cells = 0;
  std::uint64_t done = 0, total = 0;  // designs of this size
  std::uint64_t markers = 0;          // classes verified in this run so far
  double seconds = 0;                 // this run so far
  double secondsLeftSize = 0;         // estimate for the rest of this size
  double secondsLeftAll = -1;         // estimate for the whole sweep; < 0 when unknown
};

// A failing design, as it is folded (in enumeration order).
struct SweepFailingDesign {
  std::size_t rules = 0;  // index into SweepOptions::rules
  int cells = 0;
  std::uint64_t index = 0;            // in the enumeration of its size
  std::vector<geometry::Cell> design;  // normalized canonical cells
  bool buildable = false;
  const DesignOutcome* outcome = nullptr;  // valid during the call only
};

class Communicator;

struct SweepOptions {
  int minCells = 1, maxCells = 1;
  geometry::HoleClass holes = geometry::HoleClass::HoleFree;
  std::vector<SweepRules> rules;
  unsigned threads = 2;
  double timeLimitSeconds = 0;  // 0: none; checked between designs
  // Called on the folding thread, in enumeration order.
  std::function<void(const SweepFailingDesign&)> onFailure;
  // Called on the folding thread every checkpointInterval seconds, when a size is finished, and
  // when the sweep stops; the state covers exactly the designs folded so far.
  std::function<void(const SweepState&)> onCheckpoint;
  double checkpointInterval = 5;
  // Called on the folding thread at most every progressInterval seconds after progressDelay.
  std::function<void(const SweepProgress&)> progress;
  double progressDelay = 1, progressInterval = 1;
  // The ranks to spread the sweep over (verifier/SweepDistribution.h); null: this process alone.
  // Every rank calls runSweep with the same options but `resume` and the callbacks, which rank 0
  // alone uses (it alone folds); `threads` is per rank.
  Communicator* comm = nullptr;
};

// How a sweep spread over ranks shared its work.
struct SweepDistribution {
  int ranks = 1;
  std::vector<std::uint64_t> designsByRank;  // designs folded, by the rank that verified them
  std::uint64_t bytesSent = 0;               // over all ranks, to other ranks
  std::uint64_t messages = 0;                // requests of the other ranks rank 0 answered
};

struct SweepResult {
  SweepState state;
  Limit limit = Limit::None;  // Time or Interrupted when stopped early
  // Where it stopped: the size under way and the designs of it done (all rows up to it complete).
  int stoppedAtCells = 0;
  std::uint64_t stoppedAfterDesigns = 0;
  double seconds = 0;  // this run
  SweepDistribution distribution;
};

// Runs the sweep, continuing from `resume` when given (rows it holds for sizes in range are taken
// as done up to their `designs`; they must come from a sweep with the same rules, hole class and
// enumeration). Stops early, with limit set, when the time limit passes or verifier/Interrupt.h
// is requested; the state then covers whole designs only. With options.comm every rank returns
// the result rank 0 folded (seconds excepted), the same whatever the number of ranks; a rank
// other than 0 throws PeerFailure (verifier/DistributedSearch.h) when rank 0 failed.
SweepResult runSweep(const SweepOptions& options, const SweepState* resume = nullptr);

// Whether a sweep state has every row of every size from minCells to maxCells complete.
bool sweepComplete(const SweepState& state, int minCells, int maxCells);

}  // namespace cairn::verifier
