#include "planner/InterleavingSearch.h"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace cairn::planner {

std::vector<std::uint32_t> InterleavingGraph::statesTo(std::uint32_t s) const {
  std::vector<std::uint32_t> ids;
  for (; s != 0; s = parent[s]) ids.push_back(s);
  ids.push_back(0);
  std::reverse(ids.begin(), ids.end());
  return ids;
}

std::vector<std::pair<std::size_t, std::size_t>> InterleavingGraph::stepsTo(std::uint32_t s) const {
  std::vector<std::pair<std::size_t, std::size_t>> steps;
  const std::vector<std::uint32_t> ids = statesTo(s);
  for (std::size_t i = 1; i < ids.size(); ++i)
    steps.emplace_back(via[ids[i]] >> 24, via[ids[i]] & 0xffffffu);
  return steps;
}

std::uint64_t InterleavingGraph::memoryBytes() const {
  return parent.capacity() * sizeof(std::uint32_t) + via.capacity() * sizeof(std::uint32_t) +
         flags.capacity() + edgeBegin.capacity() * sizeof(std::uint64_t) +
         edges.capacity() * sizeof(std::uint32_t) + level.capacity() * sizeof(std::uint16_t) +
         orbit.capacity() * sizeof(std::uint16_t) + joined.capacity() / 8 + orElse.capacity() / 8;
}

namespace {

// The reversed edges as a compressed adjacency: the predecessors of t are
// preds[begin[t] .. begin[t + 1]), a source once per edge.
struct Predecessors {
  std::vector<std::uint64_t> begin;
  std::vector<std::uint32_t> preds;
};

Predecessors predecessorsOf(const InterleavingGraph& g) {
  const std::size_t n = g.size();
  Predecessors p;
  p.begin.assign(n + 1, 0);
  for (std::size_t e = 0; e < g.edgeBegin[g.expanded()]; ++e) ++p.begin[g.edges[e] + 1];
  for (std::size_t i = 0; i < n; ++i) p.begin[i + 1] += p.begin[i];
  p.preds.resize(p.begin[n]);
  std::vector<std::uint64_t> fill(p.begin.begin(), p.begin.end() - 1);
  for (std::size_t s = 0; s < g.expanded(); ++s)
    for (std::uint64_t e = g.edgeBegin[s]; e < g.edgeBegin[s + 1]; ++e)
      p.preds[fill[g.edges[e]]++] = static_cast<std::uint32_t>(s);
  return p;
}

// Every state that can reach a state of `seeds` along the edges (backward reachability).
std::vector<bool> backwardReach(const InterleavingGraph& g, std::vector<bool> reach) {
  const Predecessors p = predecessorsOf(g);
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

std::vector<bool> canForceComplete(const InterleavingGraph& g) {
  const std::size_t n = g.size();
  // The choices that lead into each state, as reversed edges: a choice of one answer names its
  // source state (any target of it wins the source); a choice of several answers names its
  // group, which is won once each answer is, and then wins its owner; an answer of one target
  // names the group too, one of several targets names the answer, which counts for its group
  // once, when its first target is won.
  constexpr std::uint32_t kGroup = 1u << 31, kAnswer = 1u << 30;
  if (n >= kAnswer) throw std::length_error("the game takes fewer than 2^30 states");
  std::vector<std::uint32_t> owner, need;  // per group
  std::vector<std::uint32_t> groupOf;      // per answer of several targets
  std::vector<std::uint64_t> begin(n + 1, 0);
  std::vector<std::uint32_t> into;
  const auto flag = [](const std::vector<bool>& f, std::uint64_t e) { return !f.empty() && f[e]; };
  // Calls visit(entry, target) once per edge; groups and answers are numbered in the same order
  // on every pass, and recorded on the first.
  const auto forEachEdge = [&](bool first, auto&& visit) {
    std::uint32_t groups = 0, answers = 0;
    for (std::uint32_t s = 0; s < g.expanded(); ++s) {
      const std::uint64_t end = g.edgeBegin[s + 1];
      for (std::uint64_t e = g.edgeBegin[s]; e < end;) {
        // The choice [e, run) and its answers.
        std::uint64_t run = e + 1;
        std::uint32_t count = 1;
        for (; run < end && (flag(g.joined, run) || flag(g.orElse, run)); ++run)
          count += !flag(g.orElse, run);
        if (count == 1) {
          for (; e < run; ++e) visit(s, g.edges[e]);
          continue;
        }
        if (first) {
          if (groups + 1 >= kAnswer)
            throw std::length_error("the game takes fewer than 2^30 choices");
          owner.push_back(s);
          need.push_back(count);
        }
        while (e < run) {
          std::uint64_t stop = e + 1;
          while (stop < run && flag(g.orElse, stop)) ++stop;
          if (stop == e + 1) {
            visit(kGroup | groups, g.edges[e]);
          } else {
            if (first) {
              if (answers + 1 >= kAnswer)
                throw std::length_error("the game takes fewer than 2^30 answers");
              groupOf.push_back(groups);
            }
            for (; e < stop; ++e) visit(kAnswer | answers, g.edges[e]);
            ++answers;
          }
          e = stop;
        }
        ++groups;
      }
    }
  };
  forEachEdge(true, [&](std::uint32_t, std::uint32_t t) { ++begin[t + 1]; });
  for (std::size_t i = 0; i < n; ++i) begin[i + 1] += begin[i];
  into.resize(begin[n]);
  std::vector<std::uint64_t> fill(begin.begin(), begin.end() - 1);
  forEachEdge(false, [&](std::uint32_t entry, std::uint32_t t) { into[fill[t]++] = entry; });
  fill.clear();
  fill.shrink_to_fit();

  std::vector<bool> win(n, false), answered(groupOf.size(), false);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < n; ++s)
    if (g.complete(s)) {
      win[s] = true;
      queue.push_back(s);
    }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::uint32_t t = queue[q];
    for (std::uint64_t e = begin[t]; e < begin[t + 1]; ++e) {
      std::uint32_t s = into[e];
      if ((s & (kGroup | kAnswer)) == kAnswer) {
        const std::uint32_t answer = s & ~kAnswer;
        if (answered[answer]) continue;
        answered[answer] = true;
        s = kGroup | groupOf[answer];
      }
      if (s & kGroup) {
        const std::uint32_t group = s & ~kGroup;
        if (--need[group] != 0) continue;
        s = owner[group];
      }
      if (!win[s]) {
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
