#include "planner/InterleavingSearch.h"

#include <bit>

namespace cairn::planner {

namespace {

constexpr double kMaxLoad = 0.7;

std::uint8_t tagOf(std::uint64_t h) { return static_cast<std::uint8_t>(h >> 56); }

}  // namespace

std::uint64_t ByteStateSet::hashOf(std::span<const std::uint8_t> bytes) {
  // 8 bytes at a time through a multiply-xorshift mix (the encodings are short, a few words).
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ bytes.size();
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, bytes.data() + i, 8);
    h = (h ^ w) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  std::uint64_t tail = 0;
  for (std::size_t j = 0; i + j < bytes.size(); ++j)
    tail |= static_cast<std::uint64_t>(bytes[i + j]) << (8 * j);
  h = (h ^ tail) * 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 29;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 32;
  return h;
}

std::span<const std::uint8_t> ByteStateSet::bytesOf(std::uint32_t id) const {
  if (!variable_) return {arena_.data() + static_cast<std::size_t>(id) * fixedSize_, fixedSize_};
  return {arena_.data() + offsets_[id], static_cast<std::size_t>(offsets_[id + 1] - offsets_[id])};
}

std::optional<std::uint32_t> ByteStateSet::find(std::span<const std::uint8_t> bytes,
                                                std::uint64_t h) const {
  if (slots_.empty()) return std::nullopt;
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = static_cast<std::size_t>(h) & mask;; i = (i + 1) & mask) {
    const std::uint32_t slot = slots_[i];
    if (slot == 0) return std::nullopt;
    if (tags_[i] != tagOf(h)) continue;
    const auto other = bytesOf(slot - 1);
    if (other.size() == bytes.size() &&
        (bytes.empty() || std::memcmp(other.data(), bytes.data(), bytes.size()) == 0))
      return slot - 1;
  }
}

void ByteStateSet::grow() {
  const std::size_t cap = slots_.empty() ? 1024 : slots_.size() * 2;
  slots_.assign(cap, 0);
  tags_.assign(cap, 0);
  const std::size_t mask = cap - 1;
  for (std::uint32_t id = 0; id < count_; ++id) {
    const std::uint64_t h = hashOf(bytesOf(id));
    std::size_t i = static_cast<std::size_t>(h) & mask;
    while (slots_[i] != 0) i = (i + 1) & mask;
    slots_[i] = id + 1;
    tags_[i] = tagOf(h);
  }
}

std::pair<std::uint32_t, bool> ByteStateSet::insert(std::span<const std::uint8_t> bytes,
                                                    std::uint64_t h) {
  if (static_cast<double>(count_ + 1) > kMaxLoad * static_cast<double>(slots_.size())) grow();
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = static_cast<std::size_t>(h) & mask;
  for (; slots_[i] != 0; i = (i + 1) & mask) {
    if (tags_[i] != tagOf(h)) continue;
    const auto other = bytesOf(slots_[i] - 1);
    if (other.size() == bytes.size() &&
        (bytes.empty() || std::memcmp(other.data(), bytes.data(), bytes.size()) == 0))
      return {slots_[i] - 1, false};
  }
  if (count_ == 0) fixedSize_ = bytes.size();
  if (!variable_ && bytes.size() != fixedSize_) {
    // The first record of another length: from now on every record has an offset.
    variable_ = true;
    offsets_.resize(count_ + 1);
    for (std::size_t k = 0; k <= count_; ++k) offsets_[k] = k * fixedSize_;
  }
  arena_.insert(arena_.end(), bytes.begin(), bytes.end());
  if (variable_) offsets_.push_back(arena_.size());
  const auto id = static_cast<std::uint32_t>(count_++);
  slots_[i] = id + 1;
  tags_[i] = tagOf(h);
  return {id, true};
}

std::uint64_t ByteStateSet::memoryBytes() const {
  return arena_.capacity() + offsets_.capacity() * sizeof(std::uint64_t) +
         slots_.capacity() * sizeof(std::uint32_t) + tags_.capacity();
}

std::vector<std::pair<std::size_t, std::size_t>> InterleavingGraph::stepsTo(
    std::uint32_t s) const {
  std::vector<std::pair<std::size_t, std::size_t>> steps;
  for (; s != 0; s = parent[s]) steps.emplace_back(via[s] >> 24, via[s] & 0xffffffu);
  std::reverse(steps.begin(), steps.end());
  return steps;
}

std::uint64_t InterleavingGraph::memoryBytes() const {
  return parent.capacity() * sizeof(std::uint32_t) + via.capacity() * sizeof(std::uint32_t) +
         flags.capacity() + edgeBegin.capacity() * sizeof(std::uint64_t) +
         edges.capacity() * sizeof(std::uint32_t) + level.capacity() * sizeof(std::uint16_t) +
         orbit.capacity() * sizeof(std::uint16_t);
}

namespace {

// The reversed edges as a compressed adjacency: the predecessors of t are
// preds[begin[t] .. begin[t + 1]). With `distinct`, a source appears once per target however
// many of its edges lead there.
struct Predecessors {
  std::vector<std::uint64_t> begin;
  std::vector<std::uint32_t> preds;
};

Predecessors predecessorsOf(const InterleavingGraph& g, bool distinct) {
  const std::size_t n = g.size();
  Predecessors p;
  p.begin.assign(n + 1, 0);
  std::vector<std::uint32_t> targets;
  // The targets of s: in edge order, or sorted and distinct.
  const auto targetsOf = [&](std::size_t s) -> const std::vector<std::uint32_t>& {
    targets.assign(g.edges.begin() + static_cast<std::ptrdiff_t>(g.edgeBegin[s]),
                   g.edges.begin() + static_cast<std::ptrdiff_t>(g.edgeBegin[s + 1]));
    if (distinct) {
      std::sort(targets.begin(), targets.end());
      targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
    }
    return targets;
  };
  for (std::size_t s = 0; s < g.expanded(); ++s)
    for (std::uint32_t t : targetsOf(s)) ++p.begin[t + 1];
  for (std::size_t i = 0; i < n; ++i) p.begin[i + 1] += p.begin[i];
  p.preds.resize(p.begin[n]);
  std::vector<std::uint64_t> fill(p.begin.begin(), p.begin.end() - 1);
  for (std::size_t s = 0; s < g.expanded(); ++s)
    for (std::uint32_t t : targetsOf(s)) p.preds[fill[t]++] = static_cast<std::uint32_t>(s);
  return p;
}

// Every state that can reach a state of `seeds` along the edges (backward reachability).
std::vector<bool> backwardReach(const InterleavingGraph& g, std::vector<bool> reach) {
  const Predecessors p = predecessorsOf(g, false);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < g.size(); ++s)
    if (reach[s]) queue.push_back(s);
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::uint32_t t = queue[q];
    for (std::uint64_t e = p.begin[t]; e < p.begin[t + 1]; ++e)
      if (!reach[p.preds[e]]) {
        reach[p.preds[e]] = true;
        queue.push_back(p.preds[e]);
      }
  }
  return reach;
}

}  // namespace

std::vector<bool> canComplete(const InterleavingGraph& g) {
  std::vector<bool> seeds(g.size(), false);
  for (std::uint32_t s = 0; s < g.size(); ++s) seeds[s] = g.complete(s);
  return backwardReach(g, std::move(seeds));
}

std::vector<bool> canForceComplete(const InterleavingGraph& g,
                                   const std::vector<bool>& universal) {
  const std::size_t n = g.size();
  const Predecessors p = predecessorsOf(g, true);
  // Successors still to be won before a state is: one for the scheduler's states, every
  // distinct one for the adversary's (its entries among the distinct predecessors).
  std::vector<std::uint32_t> need(n, 1);
  for (std::uint32_t s = 0; s < n; ++s)
    if (universal[s]) need[s] = 0;
  for (std::uint32_t s : p.preds)
    if (universal[s]) ++need[s];
  std::vector<bool> win(n, false);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < n; ++s)
    if (g.complete(s)) {
      win[s] = true;
      queue.push_back(s);
    }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::uint32_t t = queue[q];
    for (std::uint64_t e = p.begin[t]; e < p.begin[t + 1]; ++e) {
      const std::uint32_t s = p.preds[e];
      if (!win[s] && --need[s] == 0) {
        win[s] = true;
        queue.push_back(s);
      }
    }
  }
  return win;
}

std::vector<bool> canProgress(const InterleavingGraph& g) {
  std::vector<bool> seeds(g.size(), false);
  for (std::uint32_t s = 0; s < g.expanded(); ++s)
    for (std::uint64_t e = g.edgeBegin[s]; e < g.edgeBegin[s + 1] && !seeds[s]; ++e)
      seeds[s] = g.level[g.edges[e]] != g.level[s];
  return backwardReach(g, std::move(seeds));
}

}  // namespace cairn::planner
