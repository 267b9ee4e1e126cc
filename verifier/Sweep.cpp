#include "verifier/Sweep.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "geometry/ShapeMap.h"
#include "geometry/Validation.h"
#include "verifier/Communicator.h"
#include "verifier/CompactSearch.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/Interrupt.h"
#include "verifier/SweepDistribution.h"
#include "verifier/ThreadTeam.h"

namespace cairn::verifier {

using geometry::Cell;
using geometry::Direction;
using geometry::Symmetry;

std::string SweepRules::label() const {
  return variant.empty() ? info->name : info->name + ":" + variant;
}

SweepRules parseSweepRules(std::string_view token, std::string_view defaultVariant) {
  const std::size_t colon = token.find(':');
  const std::string_view name = token.substr(0, colon);
  std::string variant(colon == std::string_view::npos ? defaultVariant : token.substr(colon + 1));
  SweepRules r;
  r.info = &ruleSetNamed(name);  // throws, listing the rule sets
  if (r.info->variants.empty()) {
    if (colon != std::string_view::npos) {
      std::string takes;
      for (const RuleSetInfo* other : allRuleSets())
        if (!other->variants.empty()) {
          std::vector<std::string> spelled;
          for (const RuleSetVariant& v : other->variants) spelled.push_back(":" + v.name);
          takes += (takes.empty() ? "" : "; ") + other->name + " takes " + alternatives(spelled);
        }
      throw std::invalid_argument("rule set " + r.info->name + " has no variants; only " + takes);
    }
    return r;
  }
  if (variant.empty()) variant = r.info->defaultVariant;
  if (r.info->findVariant(variant) == nullptr)
    throw std::invalid_argument(r.info->name + " variant '" + variant + "': expected " +
                                alternatives(r.info->variants));
  r.variant = variant;
  return r;
}

std::vector<Symmetry> invariantSymmetries(const SweepRules& rules) {
  return invariantSymmetries(*rules.info, rules.variant);
}

// ---- classes of configurations -----------------------------------------------------------------

namespace {

// The image of `cells` under s, translated so that the least x and y are 0, cell by cell in the
// order of `cells` (not re-sorted).
std::vector<Cell> imageInOrder(const std::vector<Cell>& cells, Symmetry s) {
  std::vector<Cell> out;
  out.reserve(cells.size());
  int minX = 0, minY = 0;
  bool first = true;
  for (Cell c : cells) {
    const Cell i = s.apply(c);
    out.push_back(i);
    if (first || i.x < minX) minX = i.x;
    if (first || i.y < minY) minY = i.y;
    first = false;
  }
  for (Cell& c : out) c = {c.x - minX, c.y - minY};
  return out;
}

int indexIn(const std::vector<Cell>& sorted, Cell c) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), c, geometry::rowMajorLess);
  return it != sorted.end() && *it == c ? static_cast<int>(it - sorted.begin()) : -1;
}

bool inGroup(const std::vector<Symmetry>& group, Symmetry s) {
  return std::find(group.begin(), group.end(), s) != group.end();
}

struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::uint32_t> parent;
};

}  // namespace

SweepCases sweepCases(const std::vector<Cell>& design, const std::vector<Symmetry>& invariant,
                      bool perEdge) {
  const std::size_t n = design.size();
  // The design's own symmetries, each as a permutation of its cells.
  struct Own {
    Symmetry s;
    std::vector<std::uint32_t> perm;
  };
  std::vector<Own> own;
  for (Symmetry s : geometry::kSymmetries) {
    const std::vector<Cell> image = imageInOrder(design, s);
    Own o{s, std::vector<std::uint32_t>(n)};
    bool same = true;
    for (std::size_t i = 0; i < n && same; ++i) {
      const int j = indexIn(design, image[i]);
      if (j < 0) same = false;
      o.perm[i] = static_cast<std::uint32_t>(j);
    }
    if (same) own.push_back(std::move(o));
  }
  // Right cosets of the invariance group: orientations that no invariant symmetry relates.
  std::vector<Symmetry> cosets;
  for (Symmetry g : geometry::kSymmetries)
    if (std::none_of(cosets.begin(), cosets.end(),
                     [&](Symmetry c) { return inGroup(invariant, g * c.inverse()); }))
      cosets.push_back(g);
  const auto cosetOf = [&](Symmetry g) -> std::uint32_t {
    for (std::size_t i = 0; i < cosets.size(); ++i)
      if (inGroup(invariant, g * cosets[i].inverse())) return static_cast<std::uint32_t>(i);
    throw std::logic_error("sweepCases: the invariance group is not a group");
  };
  // Marker positions (with their free faces for 1A).
  struct Position {
    std::uint32_t cell;
    std::optional<Direction> edge;
  };
  std::vector<Position> positions;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!perEdge) {
      positions.push_back({i, std::nullopt});
      continue;
    }
    for (Direction d : geometry::kDirections)
      if (indexIn(design, geometry::neighbour(design[i], d)) < 0) positions.push_back({i, d});
  }
  const auto positionIndex = [&](std::uint32_t cell, std::optional<Direction> edge) {
    for (std::size_t i = 0; i < positions.size(); ++i)
      if (positions[i].cell == cell && positions[i].edge.has_value() == edge.has_value() &&
          (!edge || *positions[i].edge == *edge))
        return i;
    throw std::logic_error("sweepCases: a symmetry maps a free face onto a covered one");
  };
  // Node (c, x): orientation cosets[c] with position x. (c, x) is the configuration
  // (c s, s^-1 x) for every own symmetry s, and (c s) lies in the coset of some c'.
  const std::size_t m = positions.size();
  UnionFind classes(cosets.size() * m);
  UnionFind orientations(cosets.size());
  for (const Own& o : own) {
    const Symmetry inv = o.s.inverse();
    const auto invOwn = std::find_if(own.begin(), own.end(), [&](const Own& e) { return e.s == inv; });
    for (std::size_t c = 0; c < cosets.size(); ++c) {
      const std::uint32_t c2 = cosetOf(cosets[c] * o.s);
      orientations.unite(static_cast<std::uint32_t>(c), c2);
      for (std::size_t x = 0; x < m; ++x) {
        const Position& p = positions[x];
        const std::uint32_t cell = invOwn->perm[p.cell];
        const std::size_t y = p.edge ? positionIndex(cell, inv.apply(*p.edge))
                                     : positionIndex(cell, std::nullopt);
        classes.unite(static_cast<std::uint32_t>(c * m + x), static_cast<std::uint32_t>(c2 * m + y));
      }
    }
  }
  SweepCases out;
  out.orientations = 0;
  for (std::uint32_t c = 0; c < cosets.size(); ++c)
    if (orientations.find(c) == c) ++out.orientations;
  // An orientation class of k cosets holds each configuration k times (once per coset, the own
  // symmetries mapping one layer onto the next), so a class of nodes stands for size / k of them.
  const std::uint32_t perOrientation = static_cast<std::uint32_t>(cosets.size()) / out.orientations;
  out.raw = static_cast<std::uint32_t>(out.orientations * m);
  std::vector<std::uint32_t> slot(cosets.size() * m, ~0u), size;
  for (std::uint32_t node = 0; node < cosets.size() * m; ++node) {
    const std::uint32_t root = classes.find(node);  // the least node of its class
    if (root == node) {
      slot[node] = static_cast<std::uint32_t>(out.cases.size());
      const Position& p = positions[node % m];
      out.cases.push_back({cosets[node / m], p.cell, p.edge, 0});
      size.push_back(0);
    }
    ++size[slot[root]];
  }
  for (std::size_t i = 0; i < out.cases.size(); ++i) {
    if (size[i] % perOrientation != 0)
      throw std::logic_error("sweepCases: a class does not cover its orientations evenly");
    out.cases[i].weight = size[i] / perOrientation;
  }
  return out;
}

std::vector<Cell> orientedCells(const std::vector<Cell>& design, const SweepCase& c) {
  return geometry::transformed(design, c.orientation);
}

Cell orientedMarker(const std::vector<Cell>& design, const SweepCase& c) {
  return imageInOrder(design, c.orientation)[c.markerIndex];
}

geometry::ShapeMap caseShape(const std::vector<Cell>& design, const SweepCase& c,
                             const std::string& name) {
  std::vector<Cell> cells = imageInOrder(design, c.orientation);
  const Cell marker = cells[c.markerIndex];
  for (Cell& x : cells) x = x - marker;
  geometry::ShapeHeader header;
  header.name = name;
  if (c.edge) header.markerEdge = c.orientation.apply(*c.edge);
  return geometry::ShapeMap(std::move(cells), header);
}

namespace {

// CPU time of the calling thread: what a verification costs, whatever else runs on the cores.
double threadCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

// ---- one design ------------------------------------------------------------------------------

const SweepFailure* DesignOutcome::shortest() const {
  const SweepFailure* best = nullptr;
  for (const SweepFailure& f : failures)
    if (best == nullptr || f.trace.size() < best->trace.size()) best = &f;
  return best;
}

DesignOutcome sweepDesign(const std::vector<Cell>& design, const SweepRules& rules) {
  const SweepCases cases = sweepCases(design, invariantSymmetries(rules), rules.perEdge());
  DesignOutcome o;
  o.orientations = cases.orientations;
  o.raw = cases.raw;
  SearchOptions search;
  search.threads = 1;
  const std::string label = rules.label();
  const double t0 = threadCpuSeconds();
  for (const SweepCase& c : cases.cases) {
    const geometry::ShapeMap shape = caseShape(design, c);
    const std::unique_ptr<RuleSet> rs = rules.info->make(shape, rules.variant);
    const Verification v = exploreCompact(shape, *rs, label, search);
    ++o.classes;
    o.states += v.stats.states;
    o.maxStates = std::max(o.maxStates, v.stats.states);
    o.transitions += v.stats.transitions;
    switch (v.verdict) {
      case Verdict::Correct:
        ++o.correct;
        break;
      case Verdict::Incomplete:
        // The sweep sets no limit of its own on a class: only an interruption stops one, and
        // what it stopped is no verdict.
        o.stoppedBy = v.stats.limit == Limit::None ? Limit::Interrupted : v.stats.limit;
        o.seconds = threadCpuSeconds() - t0;
        return o;
      case Verdict::Counterexample: {
        const Counterexample& cx = *v.counterexample;
        ++o.counterexamples[static_cast<std::size_t>(cx.kind)];
        o.counterexamplesRaw += c.weight;
        o.failures.push_back({c, cx.kind, cx.trace, cx.cells()});
        break;
      }
    }
  }
  o.seconds = threadCpuSeconds() - t0;
  return o;
}

bool robotBuildable(const std::vector<Cell>& design) {
  std::vector<Cell> cells = design;
  const Cell origin = cells.front();
  for (Cell& c : cells) c = c - origin;
  geometry::ValidationOptions options;
  options.robotWidth = 1.0;
  return geometry::validate(geometry::ShapeMap(std::move(cells)), options).valid;
}

void SweepRow::add(const DesignOutcome& o, bool isBuildable) {
  ++designs;
  buildable += isBuildable;
  orientations += o.orientations;
  markers += o.classes;
  markersRaw += o.raw;
  states += o.states;
  maxStates = std::max(maxStates, o.maxStates);
  transitions += o.transitions;
  correct += o.correct;
  incomplete += o.incomplete;
  for (std::size_t k = 0; k < 3; ++k) counterexamples[k] += o.counterexamples[k];
  counterexamplesRaw += o.counterexamplesRaw;
  if (!o.failures.empty()) {
    ++failingDesigns;
    if (isBuildable) {
      ++buildableFailingDesigns;
      buildableCounterexamples += o.failures.size();
    }
  }
}

void checkSweepRow(const SweepRow& row) {
  const auto impossible = [&](const std::string& what) {
    return std::invalid_argument("the sweep state's row of " + std::to_string(row.cells) +
                                 " cells is impossible: " + what);
  };
  if (row.cells < 1 || row.cells > geometry::kMaxPolyominoCells)
    throw std::invalid_argument("the sweep state has a row of " + std::to_string(row.cells) +
                                " cells; sweeps have 1 to " +
                                std::to_string(geometry::kMaxPolyominoCells));
  if (row.designs > row.designsTotal) throw impossible("more designs done than there are");
  if (row.buildable > row.designs || row.failingDesigns > row.designs)
    throw impossible("more buildable or failing designs than designs");
  if (row.buildableFailingDesigns > std::min(row.buildable, row.failingDesigns))
    throw impossible("more buildable failing designs than buildable or failing ones");
  if (row.incomplete != 0)
    throw impossible("it holds incomplete markers, which a sweep verifies again rather than "
                     "records (a cairn before this one recorded the designs an interruption "
                     "stopped); remove the state to sweep again");
  const std::uint64_t failing = row.counterexampleTotal();
  if (row.correct + failing != row.markers)
    throw impossible("its verdicts do not add up to its markers");
  if (row.markers < row.designs || row.markersRaw < row.markers ||
      row.orientations < row.designs)
    throw impossible("fewer markers or orientations than designs");
  if (row.states < row.markers || row.maxStates > row.states)
    throw impossible("its state counts");
  if (row.counterexamplesRaw < failing || row.buildableCounterexamples > failing ||
      (row.failingDesigns == 0) != (failing == 0) || row.failingDesigns > failing)
    throw impossible("its counterexamples do not match its failing designs");
  if (!(row.cpuSeconds >= 0) || !(row.wallSeconds >= 0) || !std::isfinite(row.cpuSeconds) ||
      !std::isfinite(row.wallSeconds))
    throw impossible("its seconds");
  if (row.firstFailingDesign.has_value() != (row.failingDesigns != 0) ||
      row.firstFailure.has_value() != (row.failingDesigns != 0))
    throw impossible("a first failure without failing designs, or none with them");
  if (!row.firstFailure) return;
  if (*row.firstFailingDesign >= row.designs) throw impossible("its first failure is not done yet");
  // The first failure's design: row.cells distinct cells, normalized, 4-connected.
  std::vector<Cell> cells = row.firstFailingCells;
  std::sort(cells.begin(), cells.end(), geometry::rowMajorLess);
  const bool distinct = std::adjacent_find(cells.begin(), cells.end()) == cells.end();
  if (cells.size() != static_cast<std::size_t>(row.cells) || !distinct)
    throw impossible("its first failing design has not " + std::to_string(row.cells) +
                     " distinct cells");
  int minX = cells.front().x, minY = cells.front().y;
  for (Cell c : cells) minX = std::min(minX, c.x), minY = std::min(minY, c.y);
  if (minX != 0 || minY != 0) throw impossible("its first failing design is not normalized");
  std::vector<Cell> reached = {cells.front()};
  std::vector<bool> seen(cells.size(), false);
  seen[0] = true;
  for (std::size_t i = 0; i < reached.size(); ++i)
    for (Direction d : geometry::kDirections) {
      const int j = indexIn(cells, geometry::neighbour(reached[i], d));
      if (j >= 0 && !seen[static_cast<std::size_t>(j)]) {
        seen[static_cast<std::size_t>(j)] = true;
        reached.push_back(cells[static_cast<std::size_t>(j)]);
      }
    }
  if (reached.size() != cells.size()) throw impossible("its first failing design is disconnected");
  const SweepFailure& f = *row.firstFailure;
  if (f.where.markerIndex >= cells.size() || f.where.weight == 0)
    throw impossible("its first failure's marker");
  // The trace and the violation's cells lie in the design about its marker; the trace never
  // attaches at the marker or twice at one cell.
  const geometry::ShapeMap shape = caseShape(row.firstFailingCells, f.where);
  std::vector<Cell> trace = f.trace;
  std::sort(trace.begin(), trace.end(), geometry::rowMajorLess);
  if (trace.size() >= cells.size() || std::adjacent_find(trace.begin(), trace.end()) != trace.end())
    throw impossible("its first failure's trace repeats a cell or is too long");
  for (Cell c : f.trace)
    if (shape.indexOf(c) < 0 || c == Cell{0, 0})
      throw impossible("its first failure's trace leaves the design");
  for (Cell c : f.cells)
    if (shape.indexOf(c) < 0) throw impossible("its first failure's cells leave the design");
}

bool sweepComplete(const SweepState& state, int minCells, int maxCells) {
  for (const auto& rows : state.rows)
    for (int n = minCells; n <= maxCells; ++n) {
      const auto it =
          std::find_if(rows.begin(), rows.end(), [n](const SweepRow& r) { return r.cells == n; });
      if (it == rows.end() || !it->complete()) return false;
    }
  return !state.rows.empty();
}

// ---- the sweep -------------------------------------------------------------------------------

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using sweep::Chunk;
using sweep::DesignResult;
using sweep::kChunkDesigns;

}  // namespace

SweepResult runSweep(const SweepOptions& options, const SweepState* resume) {
  if (options.rules.empty()) throw std::invalid_argument("a sweep needs at least one rule set");
  if (options.minCells < 1 || options.maxCells < options.minCells)
    throw std::invalid_argument("a sweep needs 1 <= min-cells <= max-cells");
  LocalCommunicator alone;
  Communicator& comm = options.comm != nullptr ? *options.comm : alone;
  if (comm.rank() != 0) return sweep::serveSweep(options, comm);
  // Rank 0 (or the only process) folds. With other ranks its main thread serves them while its
  // own threads verify, from one counter of chunks (verifier/SweepDistribution.h).
  sweep::Coordinator coordinator(comm);
  const bool remote = coordinator.remote();
  const auto start = Clock::now();
  const std::size_t R = options.rules.size();
  SweepResult result;
  result.state.rows.assign(R, {});
  result.distribution.ranks = comm.size();
  result.distribution.designsByRank.assign(static_cast<std::size_t>(comm.size()), 0);
  const auto resumedRow = [&](std::size_t r, int n) -> const SweepRow* {
    if (resume == nullptr || r >= resume->rows.size()) return nullptr;
    for (const SweepRow& row : resume->rows[r])
      if (row.cells == n) return &row;
    return nullptr;
  };
  std::atomic<bool> stop{false};
  Limit stopLimit = Limit::None;
  std::mutex stopMutex;
  const auto requestStop = [&](Limit l) {
    std::lock_guard<std::mutex> lock(stopMutex);
    if (stopLimit == Limit::None) stopLimit = l;
    stop.store(true);
  };
  const unsigned threads = options.threads == 0 ? 1 : options.threads;
  ThreadTeam team(threads + (remote ? 1 : 0));
  double lastCheckpoint = 0, lastProgress = -1e9;
  std::uint64_t markersThisRun = 0;
  // Seconds per size measured in this run (for the estimate of what is left).
  std::vector<std::pair<int, double>> sizeCost;  // (cells, cpu seconds per design)
  std::vector<std::pair<int, double>> sizeCount;  // (cells, designs)

  try {
    for (int n = options.minCells; n <= options.maxCells && !stop.load(); ++n) {
      const auto sizeStart = Clock::now();
      std::vector<SweepRow> rows(R);
      bool allDone = true;
      std::uint64_t from = 0;
      for (std::size_t r = 0; r < R; ++r) {
        if (const SweepRow* prior = resumedRow(r, n)) {
          rows[r] = *prior;
          from = r == 0 ? prior->designs : std::min(from, prior->designs);
          allDone = allDone && prior->complete();
        } else {
          rows[r] = SweepRow{};
          rows[r].cells = n;
          from = 0;
          allDone = false;
        }
      }
      if (allDone) {
        // A finished size of a state read back is taken as it is, once its number of designs
        // is the enumeration's.
        const std::uint64_t count = geometry::FreePolyominoes(n, options.holes).size();
        for (std::size_t r = 0; r < R; ++r)
          if (rows[r].designsTotal != count)
            throw std::invalid_argument("the resumed state has " +
                                        std::to_string(rows[r].designsTotal) + " designs of " +
                                        std::to_string(n) + " cells, the enumeration " +
                                        std::to_string(count));
        for (std::size_t r = 0; r < R; ++r) result.state.rows[r].push_back(rows[r]);
        continue;
      }
      // Rows resumed at different points (not written by runSweep) restart the size.
      for (std::size_t r = 0; r < R; ++r)
        if (rows[r].designs != from) throw std::invalid_argument("resumed rows of one size disagree");
      const geometry::FreePolyominoes designs(n, options.holes);
      for (const SweepRow& row : rows)
        if (row.designs != 0 && row.designsTotal != designs.size())
          throw std::invalid_argument("the resumed state has " + std::to_string(row.designsTotal) +
                                      " designs of " + std::to_string(n) +
                                      " cells, the enumeration " + std::to_string(designs.size()));
      for (SweepRow& row : rows) row.designsTotal = designs.size();
      if (from > designs.size())
        throw std::invalid_argument("the resumed state has more designs than the enumeration");
      const std::uint64_t chunks = (designs.size() - from + kChunkDesigns - 1) / kChunkDesigns;
      std::vector<std::unique_ptr<Chunk>> slots(chunks);
      std::atomic<std::uint64_t> nextChunk{0};
      std::uint64_t folded = 0;  // chunks folded
      std::mutex foldMutex;
      const double wallBefore = rows.front().wallSeconds;
      double cpuThisSize = 0;
      std::uint64_t doneThisRun = 0;

      const auto snapshot = [&] {
        SweepState s = result.state;
        for (std::size_t r = 0; r < R; ++r) {
          SweepRow row = rows[r];
          row.wallSeconds = wallBefore + since(sizeStart);
          s.rows[r].push_back(row);
        }
        return s;
      };
      const auto estimateLeft = [&](double& size, double& all) {
        const std::uint64_t left = designs.size() - from - doneThisRun;
        all = size = -1;
        if (doneThisRun == 0) return;
        const double perDesign = since(sizeStart) / static_cast<double>(doneThisRun);
        size = perDesign * static_cast<double>(left);
        if (n == options.maxCells) {
          all = size;
        } else if (!sizeCost.empty() && sizeCost.back().first == n - 1) {
          // Later sizes: the growth from the last size to this one, per design and in count.
          const double costRatio = (cpuThisSize / doneThisRun) / std::max(1e-9, sizeCost.back().second);
          const double countRatio =
              static_cast<double>(designs.size()) / std::max(1.0, sizeCount.back().second);
          double t = size, sizeTime = perDesign * static_cast<double>(designs.size());
          for (int k = n + 1; k <= options.maxCells; ++k) t += (sizeTime *= costRatio * countRatio);
          all = t;
        }
      };

      // Folds the chunks finished so far, in order. \pre foldMutex is held
      const auto fold = [&] {
        while (folded < chunks && slots[folded] && slots[folded]->done) {
          Chunk& chunk = *slots[folded];
          for (std::size_t i = 0; i < chunk.results.size(); ++i) {
            const DesignResult& d = chunk.results[i];
            const std::uint64_t index = chunk.first + i;
            std::vector<Cell> cells;
            for (std::size_t r = 0; r < R; ++r) {
              const DesignOutcome& o = d.outcomes[r];
              rows[r].add(o, d.buildable);
              rows[r].cpuSeconds += o.seconds;
              markersThisRun += o.classes;
              if (o.failures.empty()) continue;
              if (cells.empty()) cells = designs[index];
              if (!rows[r].firstFailingDesign) {
                rows[r].firstFailingDesign = index;
                rows[r].firstFailure = *o.shortest();
                rows[r].firstFailingCells = cells;
              }
              if (options.onFailure)
                options.onFailure({r, n, index, cells, d.buildable, &o});
            }
          }
          cpuThisSize += chunk.cpuSeconds;
          doneThisRun += chunk.results.size();
          result.distribution.designsByRank[static_cast<std::size_t>(chunk.rank)] += chunk.results.size();
          slots[folded].reset();
          ++folded;
        }
        const double now = since(start);
        if (options.onCheckpoint && now - lastCheckpoint >= options.checkpointInterval) {
          lastCheckpoint = now;
          options.onCheckpoint(snapshot());
        }
        if (options.progress && now >= options.progressDelay &&
            now - lastProgress >= options.progressInterval) {
          lastProgress = now;
          SweepProgress p;
          p.cells = n;
          p.done = from + doneThisRun;
          p.total = designs.size();
          p.markers = markersThisRun;
          p.seconds = now;
          estimateLeft(p.secondsLeftSize, p.secondsLeftAll);
          options.progress(p);
        }
      };

      const auto limitReached = [&] {
        if (interruptRequested()) return Limit::Interrupted;
        if (options.timeLimitSeconds > 0 && since(start) >= options.timeLimitSeconds) return Limit::Time;
        return Limit::None;
      };
      const auto verify = [&] {
        // Between two designs: a limit, or a stop another thread or rank asked for.
        const auto stopNow = [&] {
          const Limit l = limitReached();
          return l != Limit::None || !stop.load(std::memory_order_relaxed) ? l : Limit::Interrupted;
        };
        for (;;) {
          if (stop.load(std::memory_order_relaxed)) return;
          const std::uint64_t c = nextChunk.fetch_add(1);
          if (c >= chunks) return;
          Limit stoppedBy = Limit::None;
          std::unique_ptr<Chunk> chunk =
              sweep::verifyChunk(designs, from + c * kChunkDesigns, options.rules, stopNow, stoppedBy);
          if (!chunk) return requestStop(stoppedBy);
          std::lock_guard<std::mutex> lock(foldMutex);
          slots[c] = std::move(chunk);
          fold();
        }
      };

      sweep::Coordinator::Size size;
      size.cells = n;
      size.from = from;
      size.chunks = chunks;
      size.nextChunk = &nextChunk;
      size.deliver = [&](std::uint64_t c, std::unique_ptr<Chunk> chunk) {
        std::lock_guard<std::mutex> lock(foldMutex);
        slots[c] = std::move(chunk);
        fold();
      };
      size.finished = [&] {
        std::lock_guard<std::mutex> lock(foldMutex);
        return folded == chunks;
      };
      size.stopping = [&] { return stop.load(); };
      size.requestStop = requestStop;
      size.limitReached = limitReached;

      team.run([&](unsigned t) {
        try {
          if (remote && t == 0)
            coordinator.serveSize(size);
          else
            verify();
        } catch (...) {
          // The others end too, rather than wait for chunks that will not come.
          stop.store(true);
          throw;
        }
      });

      const std::uint64_t reached = from + doneThisRun;
      for (std::size_t r = 0; r < R; ++r) {
        rows[r].wallSeconds = wallBefore + since(sizeStart);
        result.state.rows[r].push_back(rows[r]);
      }
      if (reached == designs.size()) {
        sizeCost.emplace_back(n, doneThisRun ? cpuThisSize / doneThisRun : 0);
        sizeCount.emplace_back(n, static_cast<double>(designs.size()));
      }
      if (stop.load()) {
        result.stoppedAtCells = n;
        result.stoppedAfterDesigns = reached;
      }
      if (options.onCheckpoint) {
        lastCheckpoint = since(start);
        options.onCheckpoint(result.state);
      }
    }
  } catch (...) {
    coordinator.finish(nullptr);  // every other rank ends with PeerFailure
    throw;
  }
  result.limit = stopLimit;
  result.seconds = since(start);
  coordinator.finish(&result);
  return result;
}

}  // namespace cairn::verifier
