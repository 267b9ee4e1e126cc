#include "planner/DistributedRobotSearch.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "planner/RobotSearchParts.h"
#include "verifier/KeyCoding.h"
#include "verifier/MemoryBudget.h"
#include "verifier/search/LimitGuard.h"
#include "verifier/search/MemoryMargin.h"

namespace cairn::planner {

using namespace detail;
using verifier::Communicator;

namespace {

using verifier::key_coding::appendVarint;
using verifier::key_coding::getVarint;

constexpr std::uint32_t kUnnumbered = std::numeric_limits<std::uint32_t>::max();

// Per-state marks besides the graph's flags.
enum Mark : std::uint8_t {
  kRecorded = 1,      // numbered and counted (a --max-states cut leaves some states unrecorded)
  kProgressSeed = 2,  // expanded, with a step to another level (a block attached)
  kCanComplete = 4,   // backward reachability from the complete states
  kCanProgress = 8,   // ... from the progress seeds
};

template <class M>
class Driver {
 public:
  Driver(const M& machine, const Swarm& swarm, const DesignMasks& masks,
         const InterleavingOptions& options, const DistributedRobotOptions& d,
         Communicator& comm)
      : machine_(machine),
        swarm_(swarm),
        safety_{masks},
        options_(options),
        d_(d),
        comm_(comm),
        rank_(comm.rank()),
        size_(comm.size()) {}

  // The whole search; fills everything of `v` that the graph decides.
  void run(RobotVerification& v, ChosenState& chosen, bool& haveChosen,
           DistributedRobotStats& cost);

 private:
  using State = typename M::State;
  using Bytes = std::span<const std::uint8_t>;
  static constexpr bool kOrbits = requires(const M& m, Bytes b) { m.orbit(b); };

  double elapsed() const { return guard_.elapsed(); }
  int ownerOf(std::uint64_t hash) const {
    if (size_ == 1) return 0;
    // Remixed: the state set's table and tags use this hash's low and high bits.
    std::uint64_t x = hash * 0x9e3779b97f4a7c15ull;
    x ^= x >> 31;
    return static_cast<int>((static_cast<unsigned __int128>(x) * static_cast<unsigned>(size_)) >>
                            64);
  }
  std::uint64_t memoryBytes() const {
    return set_.memoryBytes() + gid_.capacity() * 4 + flags_.capacity() + marks_.capacity() +
           level_.capacity() * 2 + orbit_.capacity() * 2 + parentRank_.capacity() * 2 +
           parentLocal_.capacity() * 4 + via_.capacity() * 4 + transitions_.capacity() * 4 +
           keyParent_.capacity() * 4 + predSucc_.capacity() * 4 + predRef_.capacity() * 8;
  }
  // This rank's own reason to stop now (agreed with the others by the caller).
  verifier::Limit ownLimit() const {
    verifier::Limit l = guard_.clock();
    if (l == verifier::Limit::None && options_.maxMemoryBytes > 0 &&
        (memoryBytes() > options_.maxMemoryBytes ||
         guard_.memoryNear()))
      l = verifier::Limit::Memory;
    return l;
  }
  // The least limit any rank has (they are agreed: the same on every rank).
  verifier::Limit agreedLimit(verifier::Limit mine, bool& more) {
    std::array<std::uint64_t, 2> v = {static_cast<std::uint64_t>(mine), more ? 1u : 0u};
    comm_.max(v);
    more = v[1] != 0;
    return static_cast<verifier::Limit>(v[0]);
  }

  std::uint32_t add(std::uint16_t parentRank, std::uint32_t parentLocal, std::uint32_t via) {
    gid_.push_back(kUnnumbered);
    flags_.push_back(0);
    marks_.push_back(0);
    level_.push_back(0);
    if constexpr (kOrbits) orbit_.push_back(1);
    parentRank_.push_back(parentRank);
    parentLocal_.push_back(parentLocal);
    via_.push_back(via);
    transitions_.push_back(0);
    return static_cast<std::uint32_t>(gid_.size() - 1);
  }
  void classify(std::uint32_t i) {
    machine_.decode(set_.bytesOf(i), scratch_);
    std::uint8_t f = 0;
    if (machine_.complete(scratch_)) f |= InterleavingGraph::kComplete;
    f |= static_cast<std::uint8_t>(safety_(scratch_) & 0x1f) << InterleavingGraph::kSafetyShift;
    flags_[i] = f;
    level_[i] = levelOf(scratch_);
    if constexpr (kOrbits) orbit_[i] = machine_.orbit(set_.bytesOf(i));
    marks_[i] |= kRecorded;
  }
  std::uint16_t levelOf(const State& s) const {
    return static_cast<std::uint16_t>(swarm_.blocks(s));
  }

  verifier::Limit expandDepth(std::uint32_t lb, std::uint32_t le, DistributedRobotStats& cost);
  void receive(const std::vector<std::uint8_t>& recv, const std::vector<std::size_t>& from);
  std::uint64_t numberNew(std::uint64_t B, std::uint64_t E);
  void backward(DistributedRobotStats& cost);

  const M& machine_;
  const Swarm& swarm_;
  SafetyCheck safety_;
  const InterleavingOptions& options_;
  const DistributedRobotOptions& d_;
  Communicator& comm_;
  int rank_, size_;
  verifier::search::LimitGuard guard_{options_};

  // The states this rank owns, by local index (the state set's ids).
  ByteStateSet set_;
  std::vector<std::uint32_t> gid_;  // verifyRobots()'s id; kUnnumbered until numbered
  std::vector<std::uint8_t> flags_;  // InterleavingGraph's flags
  std::vector<std::uint8_t> marks_;
  std::vector<std::uint16_t> level_, orbit_;
  // The parent link: the least (parent id, step) this state was reached by.
  std::vector<std::uint16_t> parentRank_;
  std::vector<std::uint32_t> parentLocal_, via_;
  std::vector<std::uint32_t> transitions_;  // of an expanded state
  // The states new at the depth being expanded start here; their parents' global ids.
  std::uint32_t newBegin_ = 0;
  std::vector<std::uint32_t> keyParent_;
  // Every edge received: the successor (local) and its predecessor (rank << 32 | local).
  std::vector<std::uint32_t> predSucc_;
  std::vector<std::uint64_t> predRef_;

  State scratch_{};
  std::vector<typename M::Successor> out_;
  std::vector<std::uint8_t> bytes_, received_;
};

template <class M>
void Driver<M>::receive(const std::vector<std::uint8_t>& recv,
                        const std::vector<std::size_t>& from) {
  for (int r = 0; r < size_; ++r) {
    const std::uint8_t* p = recv.data() + from[static_cast<std::size_t>(r)];
    const std::uint8_t* end = recv.data() + from[static_cast<std::size_t>(r) + 1];
    std::uint64_t parent = 0;
    std::uint32_t parentLocal = 0;
    std::vector<std::uint8_t>& last = received_;  // the previous state from this rank
    last.clear();
    while (p < end) {
      const std::uint64_t tag = getVarint(p);
      const auto via = static_cast<std::uint32_t>(tag >> 2);
      if (tag & 1) {
        parent += getVarint(p);
        parentLocal = static_cast<std::uint32_t>(getVarint(p));
      }
      if (tag & 2) {
        const std::uint8_t* mask = p;
        p += (last.size() + 7) / 8;
        for (std::size_t j = 0; j < last.size(); ++j)
          if (mask[j / 8] >> (j % 8) & 1) last[j] = *p++;
      } else {
        const auto length = static_cast<std::size_t>(getVarint(p));
        last.assign(p, p + length);
        p += length;
      }
      const Bytes b(last.data(), last.size());
      const auto [id, isNew] = set_.insert(b, ByteStateSet::hashOf(b));
      if (isNew) {
        add(static_cast<std::uint16_t>(r), parentLocal, via);
        keyParent_.push_back(static_cast<std::uint32_t>(parent));
      } else if (id >= newBegin_) {
        std::uint32_t& key = keyParent_[id - newBegin_];
        if (std::pair(parent, via) < std::pair<std::uint64_t, std::uint32_t>(key, via_[id])) {
          key = static_cast<std::uint32_t>(parent);
          via_[id] = via;
          parentRank_[id] = static_cast<std::uint16_t>(r);
          parentLocal_[id] = parentLocal;
        }
      }
      predSucc_.push_back(id);
      predRef_.push_back(static_cast<std::uint64_t>(r) << 32 | parentLocal);
    }
  }
}

// Expands this rank's states of one depth (local ids lb .. le), in rounds. Returns the limit
// that stopped it (then the depth is as it was before).
template <class M>
verifier::Limit Driver<M>::expandDepth(std::uint32_t lb, std::uint32_t le,
                                       DistributedRobotStats& cost) {
  std::vector<std::uint32_t> order(le - lb);
  std::iota(order.begin(), order.end(), lb);
  // In id order, so that the parent ids of a message grow (they are sent as differences).
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return gid_[a] < gid_[b]; });
  const auto n = static_cast<std::size_t>(size_);
  std::vector<std::vector<std::uint8_t>> send(n);
  std::vector<std::uint32_t> lastParent(n);
  std::vector<std::uint64_t> lastGid(n);
  std::vector<std::vector<std::uint8_t>> last(n);  // the state sent last to each rank this round
  std::vector<std::uint8_t> recv;
  std::vector<std::size_t> from;
  const std::size_t robots = machine_.robots();
  std::size_t pos = 0;
  for (;;) {
    std::fill(lastParent.begin(), lastParent.end(), kUnnumbered);
    std::fill(lastGid.begin(), lastGid.end(), 0);
    for (auto& l : last) l.clear();
    std::uint64_t pending = 0;
    verifier::Limit mine = verifier::Limit::None;
    for (std::size_t count = 0; pos < order.size() && pending < d_.roundBytes; ++pos, ++count) {
      if ((count & 255) == 255 && (mine = ownLimit()) != verifier::Limit::None) break;
      const std::uint32_t i = order[pos];
      if (flags_[i] & InterleavingGraph::kComplete) continue;  // a goal has no edges
      machine_.decode(set_.bytesOf(i), scratch_);
      std::uint32_t edges = 0;
      bool seed = false;
      for (std::size_t r = 0; r < robots; ++r) {
        out_.clear();
        machine_.successors(scratch_, r, out_, false);
        for (std::size_t k = 0; k < out_.size(); ++k) {
          bytes_.clear();
          machine_.encode(out_[k].state, bytes_);
          const auto dest = static_cast<std::size_t>(ownerOf(ByteStateSet::hashOf(bytes_)));
          seed = seed || levelOf(out_[k].state) != level_[i];
          std::vector<std::uint8_t>& b = send[dest];
          std::vector<std::uint8_t>& prev = last[dest];
          const std::size_t before = b.size();
          const std::uint64_t via = r << 24 | k;
          // Siblings differ in a few bytes (one robot's fields): a state as long as the one sent
          // before it goes as a mask of the bytes that differ and those bytes.
          const bool delta = prev.size() == bytes_.size() && !prev.empty();
          const bool header = lastParent[dest] != i;
          appendVarint(b, via << 2 | (delta ? 2u : 0u) | (header ? 1u : 0u));
          if (header) {
            appendVarint(b, gid_[i] - lastGid[dest]);
            appendVarint(b, i);
            lastParent[dest] = i;
            lastGid[dest] = gid_[i];
          }
          if (delta) {
            const std::size_t maskAt = b.size();
            b.resize(maskAt + (bytes_.size() + 7) / 8, 0);
            for (std::size_t j = 0; j < bytes_.size(); ++j)
              if (bytes_[j] != prev[j]) {
                b[maskAt + j / 8] = static_cast<std::uint8_t>(b[maskAt + j / 8] | 1u << (j % 8));
                b.push_back(bytes_[j]);
              }
          } else {
            appendVarint(b, bytes_.size());
            b.insert(b.end(), bytes_.begin(), bytes_.end());
          }
          prev = bytes_;
          pending += b.size() - before;
          ++edges;
        }
      }
      transitions_[i] = edges;
      flags_[i] |= InterleavingGraph::kExpanded | (edges == 0 ? InterleavingGraph::kTerminal : 0);
      if (seed) marks_[i] |= kProgressSeed;
    }
    if (mine == verifier::Limit::None) mine = ownLimit();
    comm_.allToAll(send, recv, from);
    ++cost.rounds;
    for (auto& b : send) b.clear();
    receive(recv, from);
    bool more = pos < order.size();
    const verifier::Limit l = agreedLimit(mine, more);
    if (l != verifier::Limit::None) {
      for (std::uint32_t i = lb; i < le; ++i) {
        flags_[i] &= static_cast<std::uint8_t>(
            ~(InterleavingGraph::kExpanded | InterleavingGraph::kTerminal));
        marks_[i] &= static_cast<std::uint8_t>(~kProgressSeed);
        transitions_[i] = 0;
      }
      return l;
    }
    if (!more) return verifier::Limit::None;
  }
}

// Numbers the states new at this depth (parents' ids B .. E) as a sequential breadth-first
// search would: by their least (parent id, step). Each rank sorts the pairs of one range of
// parent ids. Returns how many there are over all ranks.
template <class M>
std::uint64_t Driver<M>::numberNew(std::uint64_t B, std::uint64_t E) {
  const auto n = static_cast<std::size_t>(size_);
  const std::uint64_t span = E - B;
  auto rangeOf = [&](std::uint64_t parent) {
    return static_cast<std::size_t>((parent - B) * n / span);
  };
  const auto fresh = static_cast<std::uint32_t>(gid_.size() - newBegin_);
  std::vector<std::vector<std::uint8_t>> send(n);
  for (std::uint32_t k = 0; k < fresh; ++k) {
    auto& b = send[rangeOf(keyParent_[k])];
    appendVarint(b, keyParent_[k] - B);
    appendVarint(b, via_[newBegin_ + k]);
  }
  std::vector<std::uint8_t> recv;
  std::vector<std::size_t> from;
  comm_.allToAll(send, recv, from);
  struct Entry {
    std::uint64_t parent;
    std::uint32_t via, source, index;
  };
  std::vector<Entry> entries;
  std::vector<std::uint32_t> fromSource(n, 0);
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint8_t* p = recv.data() + from[r];
    const std::uint8_t* end = recv.data() + from[r + 1];
    while (p < end) {
      Entry e;
      e.parent = getVarint(p);
      e.via = static_cast<std::uint32_t>(getVarint(p));
      e.source = static_cast<std::uint32_t>(r);
      e.index = fromSource[r]++;
      entries.push_back(e);
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return std::pair(a.parent, a.via) < std::pair(b.parent, b.via);
  });
  std::vector<std::uint64_t> counts(n, 0);
  counts[static_cast<std::size_t>(rank_)] = entries.size();
  comm_.sum(counts);
  std::uint64_t first = 0, total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (r < static_cast<std::size_t>(rank_)) first += counts[r];
    total += counts[r];
  }
  // The ids go back to each source in the order it sent the pairs.
  std::vector<std::vector<std::uint64_t>> ids(n);
  for (std::size_t r = 0; r < n; ++r) ids[r].resize(fromSource[r]);
  for (std::size_t j = 0; j < entries.size(); ++j)
    ids[entries[j].source][entries[j].index] = first + j;
  for (std::size_t r = 0; r < n; ++r) {
    send[r].clear();
    for (std::uint64_t id : ids[r]) appendVarint(send[r], id);
  }
  entries = {};
  comm_.allToAll(send, recv, from);
  std::vector<const std::uint8_t*> cursor(n);
  for (std::size_t r = 0; r < n; ++r) cursor[r] = recv.data() + from[r];
  for (std::uint32_t k = 0; k < fresh; ++k)
    gid_[newBegin_ + k] = static_cast<std::uint32_t>(E + getVarint(cursor[rangeOf(keyParent_[k])]));
  return total;
}

// Backward reachability from the complete states and from the progress seeds at once, in rounds.
template <class M>
void Driver<M>::backward(DistributedRobotStats& cost) {
  const std::size_t n = gid_.size();
  std::vector<std::uint64_t> predBegin(n + 1, 0);
  for (std::uint32_t t : predSucc_) ++predBegin[t + 1];
  for (std::size_t i = 0; i < n; ++i) predBegin[i + 1] += predBegin[i];
  std::vector<std::uint64_t> preds(predSucc_.size());
  {
    std::vector<std::uint64_t> fill(predBegin.begin(), predBegin.end() - 1);
    for (std::size_t e = 0; e < predSucc_.size(); ++e) preds[fill[predSucc_[e]]++] = predRef_[e];
  }
  predSucc_ = {};
  predRef_ = {};

  std::vector<std::uint64_t> queue;  // local << 1 | 0 for "can complete", 1 for "can progress"
  auto reach = [&](std::uint32_t local, unsigned which) {
    const std::uint8_t bit = which == 0 ? kCanComplete : kCanProgress;
    if (marks_[local] & bit) return;
    marks_[local] |= bit;
    queue.push_back(static_cast<std::uint64_t>(local) << 1 | which);
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    if (flags_[i] & InterleavingGraph::kComplete) reach(i, 0);
    if (marks_[i] & kProgressSeed) reach(i, 1);
  }
  const auto ranks = static_cast<std::size_t>(size_);
  std::vector<std::vector<std::uint8_t>> send(ranks);
  std::vector<std::uint8_t> recv;
  std::vector<std::size_t> from;
  for (;;) {
    // A round's messages stay within the budget (MPI counts a buffer in an int); what is left
    // in the queue waits for the next round.
    std::array<std::uint64_t, 1> sent = {0};
    std::uint64_t pending = 0;
    while (!queue.empty() && pending < d_.roundBytes) {
      const std::uint64_t q = queue.back();
      queue.pop_back();
      const auto t = static_cast<std::uint32_t>(q >> 1);
      const auto which = static_cast<unsigned>(q & 1);
      for (std::uint64_t e = predBegin[t]; e < predBegin[t + 1]; ++e) {
        const auto r = static_cast<int>(preds[e] >> 32);
        const auto local = static_cast<std::uint32_t>(preds[e]);
        if (r == rank_) {
          reach(local, which);
        } else {
          auto& b = send[static_cast<std::size_t>(r)];
          const std::size_t before = b.size();
          appendVarint(b, static_cast<std::uint64_t>(local) << 1 | which);
          pending += b.size() - before;
          ++sent[0];
        }
      }
    }
    sent[0] += queue.size();
    comm_.sum(sent);
    if (sent[0] == 0) break;  // nothing in flight anywhere, and every queue is empty
    comm_.allToAll(send, recv, from);
    ++cost.livenessRounds;
    for (auto& b : send) b.clear();
    const std::uint8_t* p = recv.data();
    const std::uint8_t* end = recv.data() + recv.size();
    while (p < end) {
      const std::uint64_t m = getVarint(p);
      reach(static_cast<std::uint32_t>(m >> 1), static_cast<unsigned>(m & 1));
    }
  }
}

template <class M>
void Driver<M>::run(RobotVerification& v, ChosenState& chosen, bool& haveChosen,
                    DistributedRobotStats& cost) {
  guard_.restart();
  cost.ranks = size_;
  {
    const State s0 = machine_.initial();
    machine_.encode(s0, bytes_);
    if (ownerOf(ByteStateSet::hashOf(bytes_)) == rank_) {
      set_.insert(bytes_);
      add(static_cast<std::uint16_t>(rank_), 0, 0);
      gid_[0] = 0;
      classify(0);
    }
  }
  std::uint64_t B = 0, E = 1;  // the global ids of the depth to expand
  std::uint32_t lb = 0, le = static_cast<std::uint32_t>(gid_.size());
  std::size_t depth = 0;  // the depth to expand
  std::size_t deepest = 0;  // the deepest depth with a recorded state
  std::uint64_t peak = 0;
  verifier::Limit limit = verifier::Limit::None;
  while (E > B) {
    const double depthStart = elapsed();
    peak = std::max(peak, memoryBytes());
    bool more = false;
    limit = agreedLimit(ownLimit(), more);
    if (limit != verifier::Limit::None) break;
    if (rank_ == 0)
      guard_.progressAt(depthStart, [&] {
        return verifier::SearchProgress{depth, E, depthStart, memoryBytes(), {}};
      });
    newBegin_ = static_cast<std::uint32_t>(gid_.size());
    keyParent_.clear();
    limit = expandDepth(lb, le, cost);
    if (limit != verifier::Limit::None) break;
    const std::uint64_t fresh = numberNew(B, E);
    std::uint64_t recorded = fresh;
    if (options_.maxStates > 0 && E + fresh > options_.maxStates) {
      // Where verifyRobots() stops: at the state that would be one too many, the parent that
      // reached it first stays unexpanded, and so do the parents after it.
      const std::uint64_t cut = options_.maxStates;
      std::array<std::uint64_t, 1> cutParent = {0};
      for (std::uint32_t i = newBegin_; i < gid_.size(); ++i)
        if (gid_[i] == cut) cutParent[0] = std::uint64_t{keyParent_[i - newBegin_]} + 1;
      comm_.sum(cutParent);
      for (std::uint32_t i = lb; i < le; ++i)
        if (gid_[i] + std::uint64_t{1} >= cutParent[0]) {
          flags_[i] &= static_cast<std::uint8_t>(
              ~(InterleavingGraph::kExpanded | InterleavingGraph::kTerminal));
          transitions_[i] = 0;
        }
      recorded = cut - E;
      limit = verifier::Limit::States;
    }
    for (std::uint32_t i = newBegin_; i < gid_.size(); ++i)
      if (gid_[i] < E + recorded) classify(i);
    if (recorded > 0) deepest = depth + 1;
    cost.layerSeconds.push_back(elapsed() - depthStart);
    if (limit != verifier::Limit::None) break;
    B = E;
    E += recorded;
    lb = newBegin_;
    le = static_cast<std::uint32_t>(gid_.size());
    ++depth;
  }
  keyParent_ = {};
  peak = std::max(peak, memoryBytes());

  v.limit = limit;
  v.livenessChecked = limit == verifier::Limit::None;
  v.depth = deepest;
  if (v.livenessChecked) backward(cost);

  // The counts, over this rank's recorded states, then summed; the first (least id) state of
  // each kind, then the least over the ranks.
  constexpr std::size_t kFields = 5 + kRobotProperties;
  std::array<std::uint64_t, 2 * kFields + 1> sums{};
  constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
  std::array<std::uint64_t, 3> firsts = {kNone, kNone, kNone};  // unsafe, stuck, dead end
  const auto deadEndBit = static_cast<std::size_t>(RobotProperty::DeadEnd);
  for (std::uint32_t i = 0; i < gid_.size(); ++i) {
    if (!(marks_[i] & kRecorded)) continue;
    const std::uint64_t w = kOrbits ? orbit_[i] : 1;
    auto add = [&](std::size_t field, std::uint64_t count) {
      sums[field] += count * w;
      sums[kFields + field] += count;
    };
    const SafetyMask m = static_cast<SafetyMask>(flags_[i] >> InterleavingGraph::kSafetyShift);
    const bool deadlock = flags_[i] & InterleavingGraph::kTerminal;
    add(0, 1);
    add(1, transitions_[i]);
    add(2, (flags_[i] & InterleavingGraph::kComplete) ? 1 : 0);
    add(3, deadlock);
    for (RobotProperty p : {RobotProperty::Blocked, RobotProperty::Trapped, RobotProperty::Misplaced})
      if (m & bitOf(p)) add(5 + static_cast<std::size_t>(p), 1);
    if (m != 0) firsts[0] = std::min<std::uint64_t>(firsts[0], gid_[i]);
    const bool deadEnd = v.livenessChecked ? !(marks_[i] & kCanComplete) : deadlock;
    if (deadEnd) {
      add(5 + deadEndBit, 1);
      firsts[2] = std::min<std::uint64_t>(firsts[2], gid_[i]);
      const bool stuck = v.livenessChecked ? !(marks_[i] & kCanProgress) : deadlock;
      add(4, stuck);
      if (stuck) firsts[1] = std::min<std::uint64_t>(firsts[1], gid_[i]);
    }
    sums[2 * kFields] += set_.bytesOf(i).size();
  }
  comm_.sum(sums);
  for (auto& f : firsts) f = kNone - f;  // the least is the greatest complement
  comm_.max(firsts);
  for (auto& f : firsts) f = kNone - f;
  RobotCounts all, stored;
  for (auto [counts, at] : {std::pair{&all, std::size_t{0}}, std::pair{&stored, kFields}}) {
    counts->states = sums[at];
    counts->transitions = sums[at + 1];
    counts->completeStates = sums[at + 2];
    counts->deadlocks = sums[at + 3];
    counts->stuck = sums[at + 4];
    for (std::size_t p = 0; p < kRobotProperties; ++p) counts->violations[p] = sums[at + 5 + p];
  }
  static_cast<RobotCounts&>(v) = all;
  v.storedStates = stored.states;
  v.storedStateBytes = sums[2 * kFields];
  if (v.symmetry) v.symmetry->stored = stored;
  v.verdict = robotVerdict(firsts[0] != kNone, v.deadlocks, v.livenessChecked, firsts[2] != kNone);

  const std::uint64_t target = firsts[0] != kNone ? firsts[0] : firsts[1] != kNone ? firsts[1] : firsts[2];
  haveChosen = target != kNone;
  if (haveChosen) {
    // Its owner, what it is, then the parent links back to the initial state, one owner at a
    // time.
    std::array<std::uint64_t, 5> at{};
    for (std::uint32_t i = 0; i < gid_.size(); ++i)
      if ((marks_[i] & kRecorded) && gid_[i] == target) {
        at = {static_cast<std::uint64_t>(rank_) + 1, i,
              static_cast<std::uint64_t>(flags_[i] >> InterleavingGraph::kSafetyShift),
              (flags_[i] & InterleavingGraph::kTerminal) ? 1u : 0u,
              (marks_[i] & kCanProgress) ? 1u : 0u};
      }
    comm_.sum(at);
    chosen.safety = static_cast<SafetyMask>(at[2]);
    chosen.terminal = at[3] != 0;
    chosen.canProgress = !v.livenessChecked || at[4] != 0;
    auto owner = static_cast<int>(at[0] - 1);
    auto local = static_cast<std::uint32_t>(at[1]);
    std::vector<bool> canComplete;  // along the trace, from its end
    for (;;) {
      std::array<std::uint64_t, 5> link{};
      if (owner == rank_)
        link = {gid_[local], parentRank_[local], parentLocal_[local], via_[local],
                (marks_[local] & kCanComplete) ? 1u : 0u};
      comm_.sum(link);
      canComplete.push_back(link[4] != 0);
      if (link[0] == 0) break;
      chosen.storedSteps.emplace_back(link[3] >> 24, link[3] & 0xffffffu);
      owner = static_cast<int>(link[1]);
      local = static_cast<std::uint32_t>(link[2]);
    }
    std::reverse(chosen.storedSteps.begin(), chosen.storedSteps.end());
    std::reverse(canComplete.begin(), canComplete.end());
    if (v.livenessChecked)
      for (std::size_t i = 0; i < canComplete.size(); ++i)
        if (!canComplete[i]) {
          chosen.noReturnStep = i;
          break;
        }
  }

  std::array<std::uint64_t, 1> sent = {comm_.bytesSent()};
  comm_.sum(sent);
  std::array<std::uint64_t, 1> peaks = {peak};
  comm_.max(peaks);
  cost.bytesSent = sent[0];
  v.peakMemoryBytes = peaks[0];
}

template <class M>
void runDriver(const M& machine, const Swarm& swarm, const DesignMasks& masks,
               const InterleavingOptions& options, const DistributedRobotOptions& d,
               Communicator& comm, RobotVerification& v, ChosenState& chosen, bool& haveChosen,
               DistributedRobotStats& cost) {
  Driver<M> driver(machine, swarm, masks, options, d, comm);
  driver.run(v, chosen, haveChosen, cost);
}

}  // namespace

RobotVerification verifyRobotsDistributed(const Swarm& swarm, const InterleavingOptions& options,
                                          bool reduce, bool symmetry,
                                          const DistributedRobotOptions& distributed,
                                          DistributedRobotStats* cost) {
  const auto start = std::chrono::steady_clock::now();
  verifier::LocalCommunicator local;
  Communicator& comm = distributed.comm ? *distributed.comm : local;
  DistributedRobotStats ignored;
  DistributedRobotStats& c = cost ? *cost : ignored;
  const DesignMasks masks(swarm.design());
  if (swarm.robots() > 255)
    throw std::length_error("the interleaving search takes at most 255 robots");
  const std::string obstacle = symmetry ? robotSymmetryObstacle(swarm) : std::string();
  const bool symmetric = symmetry && obstacle.empty();
  RobotVerification v = robotVerificationFrame(swarm, options, reduce, symmetry, obstacle);
  v.threads = 1;
  ChosenState chosen;
  bool haveChosen = false;
  std::optional<StoredSwarm<true, true>> symmetricMachine;
  if (symmetric) {
    symmetricMachine.emplace(swarm);
    runDriver(*symmetricMachine, swarm, masks, options, distributed, comm, v, chosen, haveChosen, c);
  } else if (reduce) {
    runDriver(StoredSwarm<true, false>{swarm}, swarm, masks, options, distributed, comm, v, chosen,
              haveChosen, c);
  } else {
    runDriver(StoredSwarm<false, false>{swarm}, swarm, masks, options, distributed, comm, v,
              chosen, haveChosen, c);
  }
  if (haveChosen)
    v.counterexample = counterexampleOf(swarm, masks, symmetric ? &*symmetricMachine : nullptr,
                                        chosen, v.livenessChecked);
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

}  // namespace cairn::planner
