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
#include "planner/InterleavingSearch.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"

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
    return masks.words() == 1 ? check<1>(s) : check<verifier::kMaxWords>(s);
  }
};

class BitWriter {
 public:
  explicit BitWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void put(std::uint64_t v, unsigned bits) {  // \pre bits <= 64, v < 2^bits
    if (bits == 0) return;
    acc_ |= v << used_;
    if (used_ + bits < 64) {
      used_ += bits;
      return;
    }
    append(acc_, 8);
    acc_ = used_ == 0 ? 0 : v >> (64 - used_);
    used_ = used_ + bits - 64;
  }
  void finish() {
    append(acc_, (used_ + 7) / 8);
    acc_ = 0;
    used_ = 0;
  }

 private:
  void append(std::uint64_t w, unsigned bytes) {
    const std::size_t at = out_.size();
    out_.resize(at + bytes);
    for (unsigned i = 0; i < bytes; ++i) out_[at + i] = static_cast<std::uint8_t>(w >> (8 * i));
  }
  std::vector<std::uint8_t>& out_;
  std::uint64_t acc_ = 0;
  unsigned used_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint64_t get(unsigned bits) {  // \pre bits <= 64
    if (bits == 0) return 0;
    const std::size_t byte = pos_ >> 3;
    const unsigned offset = static_cast<unsigned>(pos_ & 7);
    std::uint64_t v = load(byte) >> offset;
    if (offset != 0 && offset + bits > 64) v |= load(byte + 8) << (64 - offset);
    if (bits < 64) v &= (std::uint64_t{1} << bits) - 1;
    pos_ += bits;
    return v;
  }

 private:
  std::uint64_t load(std::size_t byte) const {  // 8 bytes from `byte`, zero beyond the end
    std::uint64_t w = 0;
    for (std::size_t i = 0; i < 8 && byte + i < in_.size(); ++i)
      w |= static_cast<std::uint64_t>(in_[byte + i]) << (8 * i);
    return w;
  }
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

// Swarm as the robot-level search stores it: a few bits per field, and with `Canonical` the
// fields no robot reads again zeroed (Swarm::canonicalize: the quotient is a bisimulation, same
// successors in the same order and the same properties), with `Symmetric` the robots sorted as
// well, so that states equal up to a permutation of robot ids are one (exact only when the
// protocol says ids decide nothing: RobotProtocol::robotIdsMatter). Traces are replayed on Swarm
// itself, so counterexamples show concrete states.
//
// A state is stored compact (first bit 0) when it fits the design's field widths: structure one
// bit a cell, no misplaced block, each robot's site inside the design's bounding box widened by
// two, no position error, its counter below 4n + 16, and its protocol memory cell sets of the
// design's width; else wide (first bit 1), every field at its full width. The exhaustive
// successors make no faults, so the wide form is a safety net, not a case the search relies on.
template <bool Canonical, bool Symmetric>
class StoredSwarm {
 public:
  using State = Swarm::State;
  using Successor = Swarm::Successor;

  explicit StoredSwarm(const Swarm& swarm) : swarm_(swarm) {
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
    const State s0 = swarm.initial();
    faces_ = s0.faces.size();
    robots_ = s0.robots.size();
    memoryWords_ = robots_ == 0 ? 0 : s0.labels.size() / robots_;
    if (memoryWords_ * robots_ != s0.labels.size())
      throw std::logic_error("robot-level search: protocol memory is not per robot");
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
    for (std::uint8_t f : c.faces) w.put(f, 8);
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
    s.faces.resize(faces_);
    for (auto& f : s.faces) f = static_cast<std::uint8_t>(in.get(8));
    s.robots.resize(robots_);
    s.labels.assign(robots_ * memoryWords_, 0);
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
    if (!compact) return 64;
    const std::size_t below = 64 * i;
    return below >= cells_ ? 0 : static_cast<unsigned>(std::min<std::size_t>(64, cells_ - below));
  }
  const verifier::Word* memoryOf(const State& s, std::size_t r) const {
    return s.labels.data() + r * memoryWords_;
  }
  bool fits(const State& s) const {
    if (!s.misplaced.empty() || s.labels.size() != robots_ * memoryWords_) return false;
    const std::size_t words = swarm_.words();
    for (std::size_t r = 0; r < robots_; ++r) {
      const RobotState& o = s.robots[r];
      if (o.x < x0_ || o.y < y0_ || static_cast<unsigned>(o.x - x0_) >> xBits_ ||
          static_cast<unsigned>(o.y - y0_) >> yBits_ || o.dx != 0 || o.dy != 0 ||
          o.counter >> counterBits_)
        return false;
      const verifier::Word* m = memoryOf(s, r);
      for (std::size_t j = 0; j < memoryWords_; ++j) {
        const unsigned bits = bitsOfWord(j % words, true);
        if (bits < 64 && (m[j] >> bits) != 0) return false;
      }
    }
    return true;
  }
  // The order of the fields, for Symmetric's sorting: any total order of the robot's whole
  // record (state and memory) gives a canonical form.
  bool robotLess(const State& s, std::size_t a, std::size_t b) const {
    const RobotState& p = s.robots[a];
    const RobotState& q = s.robots[b];
    const auto key = [](const RobotState& o) {
      return std::tuple(static_cast<int>(o.phase), static_cast<int>(o.heading), o.seenRowStart,
                        o.requesting, o.x, o.y, o.dx, o.dy, o.counter);
    };
    if (key(p) != key(q)) return key(p) < key(q);
    return std::lexicographical_compare(memoryOf(s, a), memoryOf(s, a) + memoryWords_,
                                        memoryOf(s, b), memoryOf(s, b) + memoryWords_);
  }
  void putRobot(BitWriter& w, const State& s, std::size_t r, bool compact) const {
    const RobotState& o = s.robots[r];
    w.put(static_cast<std::uint8_t>(o.phase), compact ? 3 : 8);
    w.put(static_cast<std::uint8_t>(o.heading), compact ? 2 : 8);
    w.put(o.seenRowStart, 1);
    w.put(o.requesting, 1);
    if (compact) {
      w.put(static_cast<unsigned>(o.x - x0_), xBits_);
      w.put(static_cast<unsigned>(o.y - y0_), yBits_);
      w.put(o.counter, counterBits_);
    } else {
      for (std::int16_t v : {o.x, o.y, o.dx, o.dy}) w.put(static_cast<std::uint16_t>(v), 16);
      w.put(o.counter, 32);
    }
    const std::size_t words = swarm_.words();
    const verifier::Word* m = memoryOf(s, r);
    for (std::size_t j = 0; j < memoryWords_; ++j) w.put(m[j], bitsOfWord(j % words, compact));
  }
  void getRobot(BitReader& in, State& s, std::size_t r, bool compact) const {
    RobotState& o = s.robots[r];
    o.phase = static_cast<RobotPhase>(in.get(compact ? 3 : 8));
    o.heading = static_cast<geometry::Direction>(in.get(compact ? 2 : 8));
    o.seenRowStart = in.get(1) != 0;
    o.requesting = in.get(1) != 0;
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
    const std::size_t words = swarm_.words();
    verifier::Word* m = s.labels.data() + r * memoryWords_;
    for (std::size_t j = 0; j < memoryWords_; ++j) m[j] = in.get(bitsOfWord(j % words, compact));
  }

  const Swarm& swarm_;
  int x0_ = 0, y0_ = 0;
  unsigned xBits_ = 0, yBits_ = 0, counterBits_ = 0;
  std::size_t cells_ = 0, faces_ = 0, robots_ = 0, memoryWords_ = 0;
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
