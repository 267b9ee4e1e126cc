#pragma once
// What the robot-level search of one process (planner/RobotVerifier.cpp) and the one spread over
// ranks (planner/DistributedRobotSearch.cpp) share, so that both store the same states in the
// same bytes, check the same properties and report a counterexample the same way; the memory
// abstraction (planner/MemoryAbstraction.cpp) stores its states the same way. Not for use
// outside these three.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "geometry/Cell.h"
#include "planner/BitCoding.h"
#include "planner/InterleavingSearch.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/search/KeyWidth.h"

namespace cairn::planner::detail {

using geometry::Cell;
using verifier::CellBits;
using verifier::DesignMasks;

constexpr SafetyMask bitOf(RobotProperty p) {
  return static_cast<SafetyMask>(1u << static_cast<int>(p));
}

// The safety properties of one state, on its structure: misplaced blocks, and the verifier's
// blocked and trapped masks (the same functions the structure-level verifier uses).
struct SafetyCheck {
  const DesignMasks& masks;

  template <std::size_t K>
  SafetyMask check(const Swarm::State& s) const {
    CellBits<K> p;
    for (std::size_t i = 0; i < s.structure.size() && i < K; ++i) p.w[i] = s.structure[i];
    SafetyMask m = 0;
    if (!s.misplaced.empty()) m |= bitOf(RobotProperty::Misplaced);
    if (masks.blockedSites(p).any()) m |= bitOf(RobotProperty::Blocked);
    if (masks.unreachable(p).any()) m |= bitOf(RobotProperty::Trapped);
    return m;
  }
  SafetyMask operator()(const Swarm::State& s) const {
    return verifier::search::withKeyWidth<verifier::kMaxWords>(
        masks.words(), 0, masks.cells(),
        [&](auto width) { return check<decltype(width)::value>(s); });
  }
};

// Swarm as the robot-level search stores it: a few bits per field, and with `Canonical` the
// fields no robot reads again zeroed (Swarm::canonicalize: the quotient is a bisimulation, same
// successors in the same order and the same properties), with `Symmetric` the robots sorted as
// well, so that states equal up to a permutation of robot ids are one (exact only when the
// protocol says ids decide nothing: ProtocolSymmetry::robotIdsMatter). Traces are replayed on
// Swarm itself, so counterexamples show concrete states.
//
// The protocol's stores are written by the protocol itself (ProtocolStateCoding): the bytes
// about the world after the structure, a robot's memory after its core fields; its flags are
// stored as they are. A state is stored compact (first bit 0) when it fits the design's field
// widths: structure one bit a cell, no misplaced block, each robot's site inside the design's
// bounding box widened by two, no position error, its counter below 4n + 16, and the protocol's
// stores at the protocol's compact widths; else wide (first bit 1), every field at its full
// width. The exhaustive successors make no faults, so the wide form is a safety net, not a case
// the search relies on.
template <bool Canonical, bool Symmetric>
class StoredSwarm {
 public:
  using State = Swarm::State;
  using Successor = Swarm::Successor;

  explicit StoredSwarm(const Swarm& swarm)
      : swarm_(swarm), coding_(swarm.stateCoding()) {
    const auto& cells = swarm.design().cells();
    int minX = 0, maxX = 0, minY = 0, maxY = 0;
    for (const Cell& c : cells) {
      minX = std::min(minX, c.x);
      maxX = std::max(maxX, c.x);
      minY = std::min(minY, c.y);
      maxY = std::max(maxY, c.y);
    }
    x0_ = minX - 2;
    y0_ = minY - 2;
    xBits_ = static_cast<unsigned>(std::bit_width(static_cast<unsigned>(maxX + 2 - x0_)));
    yBits_ = static_cast<unsigned>(std::bit_width(static_cast<unsigned>(maxY + 2 - y0_)));
    cells_ = cells.size();
    counterBits_ = static_cast<unsigned>(std::bit_width(4 * cells_ + 16));
    robots_ = swarm.robots();
  }

  State initial() const { return swarm_.initial(); }
  std::size_t robots() const { return swarm_.robots(); }
  bool complete(const State& s) const { return swarm_.complete(s); }
  void successors(const State& s, std::size_t r, std::vector<Successor>& out,
                  bool withLabels = true) const {
    swarm_.successors(s, r, out, withLabels);
  }

  void encode(const State& s, std::vector<std::uint8_t>& out) const {
    thread_local State c;
    c = s;
    if constexpr (Canonical) swarm_.canonicalize(c);
    const bool compact = fits(c);
    BitWriter w(out);
    w.put(compact ? 0 : 1, 1);
    const std::size_t words = swarm_.words();
    for (std::size_t i = 0; i < words; ++i) w.put(c.structure[i], bitsOfWord(i, compact));
    if (!compact) {
      w.put(c.misplaced.size(), 32);
      for (const Cell& m : c.misplaced) {
        w.put(static_cast<std::uint32_t>(m.x), 32);
        w.put(static_cast<std::uint32_t>(m.y), 32);
      }
    }
    coding_.encodeShared(c, w, compact);
    thread_local std::vector<std::size_t> order;
    order.resize(robots_);
    for (std::size_t r = 0; r < robots_; ++r) order[r] = r;
    if constexpr (Symmetric)
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return robotLess(c, a, b); });
    for (std::size_t r : order) putRobot(w, c, r, compact);
    w.finish();
  }

  void decode(std::span<const std::uint8_t> bytes, State& s) const {
    BitReader in(bytes);
    const bool compact = in.get(1) == 0;
    const std::size_t words = swarm_.words();
    s.structure.assign(words, 0);
    for (std::size_t i = 0; i < words; ++i) s.structure[i] = in.get(bitsOfWord(i, compact));
    s.misplaced.clear();
    if (!compact) {
      const auto m = static_cast<std::size_t>(in.get(32));
      for (std::size_t i = 0; i < m; ++i) {
        const auto x = static_cast<std::int32_t>(in.get(32));
        const auto y = static_cast<std::int32_t>(in.get(32));
        s.misplaced.push_back({x, y});
      }
    }
    s.robots.resize(robots_);
    coding_.decodeShared(in, s, compact);
    for (std::size_t r = 0; r < robots_; ++r) getRobot(in, s, r, compact);
  }

  // The states these bytes stand for: K! over the product of m! for each group of m robots in
  // one robot state. \pre K <= 8
  std::uint16_t orbit(std::span<const std::uint8_t> bytes) const
    requires Symmetric
  {
    thread_local State s;
    decode(bytes, s);
    std::uint32_t n = 1;
    for (std::size_t r = 1; r <= robots_; ++r) n *= static_cast<std::uint32_t>(r);
    for (std::size_t r = 0; r < robots_;) {  // the robots are sorted: equal ones are adjacent
      std::size_t e = r + 1;
      while (e < robots_ && !robotLess(s, r, e)) ++e;
      for (std::size_t m = 2; m <= e - r; ++m) n /= static_cast<std::uint32_t>(m);
      r = e;
    }
    return static_cast<std::uint16_t>(n);
  }

 private:
  // Bits stored of structure word i: the design's cells in it when compact.
  unsigned bitsOfWord(std::size_t i, bool compact) const {
    return cellSetWordBits(cells_, i, compact);
  }
  bool fits(const State& s) const {
    if (!s.misplaced.empty()) return false;
    for (std::size_t r = 0; r < robots_; ++r) {
      const RobotState& o = s.robots[r];
      if (o.x < x0_ || o.y < y0_ || static_cast<unsigned>(o.x - x0_) >> xBits_ ||
          static_cast<unsigned>(o.y - y0_) >> yBits_ || o.dx != 0 || o.dy != 0 ||
          o.counter >> counterBits_)
        return false;
    }
    return coding_.fitsCompact(s);
  }
  // The order of the fields, for Symmetric's sorting: any total order of the robot's whole
  // record (core fields, flags and the protocol's memory) gives a canonical form.
  bool robotLess(const State& s, std::size_t a, std::size_t b) const {
    const RobotState& p = s.robots[a];
    const RobotState& q = s.robots[b];
    const auto key = [](const RobotState& o) {
      return std::tuple(static_cast<int>(o.phase), static_cast<int>(o.heading), o.flags, o.x, o.y,
                        o.dx, o.dy, o.counter);
    };
    if (key(p) != key(q)) return key(p) < key(q);
    return coding_.robotLess(s, a, b);
  }
  void putRobot(BitWriter& w, const State& s, std::size_t r, bool compact) const {
    const RobotState& o = s.robots[r];
    if (o.flags >> kRobotFlagBits)
      throw std::logic_error("robot-level search: a protocol flag beyond the " +
                             std::to_string(kRobotFlagBits) + " bits of RobotState::flags");
    w.put(static_cast<std::uint8_t>(o.phase), compact ? 3 : 8);
    w.put(static_cast<std::uint8_t>(o.heading), compact ? 2 : 8);
    for (unsigned bit = 0; bit < kRobotFlagBits; ++bit) w.put((o.flags >> bit) & 1u, 1);
    if (compact) {
      w.put(static_cast<unsigned>(o.x - x0_), xBits_);
      w.put(static_cast<unsigned>(o.y - y0_), yBits_);
      w.put(o.counter, counterBits_);
    } else {
      for (std::int16_t v : {o.x, o.y, o.dx, o.dy}) w.put(static_cast<std::uint16_t>(v), 16);
      w.put(o.counter, 32);
    }
    coding_.encodeRobot(s, r, w, compact);
  }
  void getRobot(BitReader& in, State& s, std::size_t r, bool compact) const {
    RobotState& o = s.robots[r];
    o.phase = static_cast<RobotPhase>(in.get(compact ? 3 : 8));
    o.heading = static_cast<geometry::Direction>(in.get(compact ? 2 : 8));
    o.flags = 0;
    for (unsigned bit = 0; bit < kRobotFlagBits; ++bit)
      o.flags = static_cast<std::uint8_t>(o.flags | in.get(1) << bit);
    if (compact) {
      o.x = static_cast<std::int16_t>(static_cast<int>(in.get(xBits_)) + x0_);
      o.y = static_cast<std::int16_t>(static_cast<int>(in.get(yBits_)) + y0_);
      o.dx = o.dy = 0;
      o.counter = static_cast<std::uint32_t>(in.get(counterBits_));
    } else {
      o.x = static_cast<std::int16_t>(in.get(16));
      o.y = static_cast<std::int16_t>(in.get(16));
      o.dx = static_cast<std::int16_t>(in.get(16));
      o.dy = static_cast<std::int16_t>(in.get(16));
      o.counter = static_cast<std::uint32_t>(in.get(32));
    }
    coding_.decodeRobot(in, s, r, compact);
  }

  const Swarm& swarm_;
  const ProtocolStateCoding& coding_;
  int x0_ = 0, y0_ = 0;
  unsigned xBits_ = 0, yBits_ = 0, counterBits_ = 0;
  std::size_t cells_ = 0, robots_ = 0;
};

// The cells that explain `kind` in state s.
std::vector<Cell> explanationOf(const Swarm& swarm, const DesignMasks& masks,
                                const Swarm::State& s, RobotProperty kind);

// The (robot, choice) steps on Swarm of a path of `stored` steps: from each concrete state, the
// first step whose result encodes as the stored path's next state does.
std::vector<std::pair<std::size_t, std::size_t>> concretePath(
    const Swarm& swarm, const StoredSwarm<true, true>& stored,
    const std::vector<std::pair<std::size_t, std::size_t>>& steps);

// The fields of a RobotVerification that describe the run rather than its result: the rules,
// robots, algorithm, ..., and `symmetry` when it was asked for (applied when `obstacle` is "").
RobotVerification robotVerificationFrame(const Swarm& swarm, const InterleavingOptions& options,
                                         bool reduce, bool symmetryAsked,
                                         const std::string& obstacle);

// The state a counterexample ends in, as the search knows it.
struct ChosenState {
  SafetyMask safety = 0;
  bool terminal = false;      // expanded, and no robot can act
  bool canProgress = true;    // when liveness was checked: some block can still be attached
  std::vector<std::pair<std::size_t, std::size_t>> storedSteps;  // on the stored machine
  std::optional<std::size_t> noReturnStep;
};

// The counterexample ending in `chosen`, replayed on Swarm itself (through concretePath when
// `symmetric` is the machine the steps were taken on).
RobotCounterexample counterexampleOf(const Swarm& swarm, const DesignMasks& masks,
                                     const StoredSwarm<true, true>* symmetric,
                                     const ChosenState& chosen, bool livenessChecked);

// A safety violation or a deadlock is a counterexample whatever lies beyond a limit; anything
// else found on a partial graph is not an answer.
inline verifier::Verdict robotVerdict(bool unsafe, std::uint64_t deadlocks, bool livenessChecked,
                                      bool deadEnd) {
  if (unsafe || deadlocks != 0 || (livenessChecked && deadEnd))
    return verifier::Verdict::Counterexample;
  return livenessChecked ? verifier::Verdict::Correct : verifier::Verdict::Incomplete;
}

}  // namespace cairn::planner::detail
