#pragma once
// The questions a construction schedule (planner/ConstructionOrder.h) asks of a rule set and of
// the design's masks, and the enumeration of the valid rounds from a search node. Internal to the
// planner: shared by ConstructionOrder.cpp's greedy and drop-aware searches and by the exact
// search's model for the layered search (planner/ScheduleModel.h).

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/RuleSet.h"
#include "verifier/search/KeyWidth.h"

namespace cairn::planner::schedule {

using geometry::Cell;
using verifier::CellBits;
using verifier::kMaxWords;
using verifier::Word;

using Bits = CellBits<kMaxWords>;

// A search state: P and the protocol states that the orders leading to it may have left (one
// for rule sets without protocol state: the empty string). Sorted and unique.
struct Node {
  Bits p{};
  std::vector<std::string> protocols;
};

// The questions the schedule asks of a rule set and of the design's masks, on fixed-size sets.
class ScheduleProblem {
 public:
  ScheduleProblem(const geometry::ShapeMap& design, const verifier::RuleSet& rules)
      : design_(design),
        masks_(design),
        rules_(rules),
        words_(masks_.words()),
        protocolBytes_(rules.protocolBytes()) {
    for (std::size_t i = 0; i < design.size(); ++i) all_.set(i);
    // Breadth-first distance from the marker through design cells.
    distance_.assign(design.size(), design.size());
    std::vector<std::size_t> queue{masks_.markerIndex()};
    distance_[masks_.markerIndex()] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const Cell c = design.cells()[queue[q]];
      for (geometry::Direction d : geometry::kDirections) {
        const int j = design.indexOf(geometry::neighbour(c, d));
        if (j >= 0 && distance_[static_cast<std::size_t>(j)] == design.size()) {
          distance_[static_cast<std::size_t>(j)] = distance_[queue[q]] + 1;
          queue.push_back(static_cast<std::size_t>(j));
        }
      }
    }
  }

  // The greedy's preference between two valid rounds: more sites first, then nearer the marker
  // (sum of the sites' distances through the design: the structure grows outward, which keeps
  // a robot's approach to each site open), then row-major.
  bool preferred(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b) const {
    if (a.size() != b.size()) return a.size() > b.size();
    std::size_t da = 0, db = 0;
    for (std::size_t i : a) da += distance_[i];
    for (std::size_t i : b) db += distance_[i];
    if (da != db) return da < db;
    return a < b;
  }

  const geometry::ShapeMap& design() const { return design_; }
  const Bits& all() const { return all_; }
  std::size_t cells() const { return design_.size(); }
  std::size_t protocolBytes() const { return protocolBytes_; }

  Node initial() const {
    Node n;
    n.p.set(masks_.markerIndex());
    std::string proto(protocolBytes_, '\0');
    if (protocolBytes_ != 0) rules_.initialProtocol(bytes(proto));
    n.protocols.push_back(std::move(proto));
    return n;
  }

  Bits attachable(const Bits& p, const std::string& protocol) const {
    Bits out{};
    rules_.attachable(view(p), cbytes(protocol),
                      verifier::CellSetRef{std::span<Word>(out.w.data(), words_)});
    return out;
  }
  // The protocol state after attaching `site` to `p` (p before the attachment).
  std::string attach(const Bits& p, const std::string& protocol, std::size_t site) const {
    if (protocolBytes_ == 0) return protocol;
    std::string next = protocol;
    rules_.attach(view(p), cbytes(protocol), site, bytes(next));
    return next;
  }
  // SPEC §3 `blocked` or `trapped` holds for p.
  bool violates(const Bits& p) const {
    return verifier::search::withKeyWidth<kMaxWords>(words_, 0, design_.size(), [&](auto width) {
      return violatesK<decltype(width)::value>(p);
    });
  }

  std::vector<Cell> cellsOf(const Bits& b) const {
    std::vector<Cell> out;
    b.forEach([&](std::size_t i) { out.push_back(design_.cells()[i]); });
    return out;
  }

 private:
  template <std::size_t K>
  bool violatesK(const Bits& p) const {
    CellBits<K> b;
    for (std::size_t i = 0; i < K; ++i) b.w[i] = p.w[i];
    return masks_.blockedSites(b).any() || masks_.unreachable(b).any();
  }
  verifier::CellSetView view(const Bits& p) const {
    return {std::span<const Word>(p.w.data(), words_)};
  }
  static std::span<const std::uint8_t> cbytes(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
  }
  static std::span<std::uint8_t> bytes(std::string& s) {
    return {reinterpret_cast<std::uint8_t*>(s.data()), s.size()};
  }

  const geometry::ShapeMap& design_;
  verifier::DesignMasks masks_;
  const verifier::RuleSet& rules_;
  std::size_t words_;
  std::size_t protocolBytes_;
  Bits all_{};
  std::vector<std::size_t> distance_;
};

// P ∪ Q for one subset Q of a candidate round, the protocol states of every order of Q, and the
// sites attachable under all of them.
struct SubsetEntry {
  Bits p{};
  Bits attachable{};  // intersection over `protocols`
  std::vector<std::string> protocols;
};

inline SubsetEntry entryFor(const ScheduleProblem& e, Bits p, std::vector<std::string> protocols) {
  SubsetEntry s;
  s.p = p;
  std::sort(protocols.begin(), protocols.end());
  protocols.erase(std::unique(protocols.begin(), protocols.end()), protocols.end());
  bool first = true;
  for (const std::string& proto : protocols) {
    const Bits a = e.attachable(p, proto);
    s.attachable = first ? a : s.attachable & a;
    first = false;
  }
  s.protocols = std::move(protocols);
  return s;
}

// Enumerates the valid rounds from `node` in depth-first, row-major order (so rounds come in
// lexicographic order of their sorted sites, and the first one is the first-fit round).
// visit(round sites, entry of the whole round) returns false to stop the enumeration.
class RoundEnumerator {
 public:
  RoundEnumerator(const ScheduleProblem& e, unsigned robots) : e_(e), robots_(robots) {}

  template <class Visit>
  void run(const Node& node, Visit&& visit) {
    std::vector<SubsetEntry> entries{entryFor(e_, node.p, node.protocols)};
    std::vector<std::size_t> round;
    stop_ = false;
    dfs(entries, round, 0, visit);
  }

 private:
  template <class Visit>
  void dfs(const std::vector<SubsetEntry>& entries, std::vector<std::size_t>& round,
           std::size_t from, Visit& visit) {
    // A new site must be attachable after every subset of the round so far, in every order.
    Bits candidates = entries[0].attachable;
    for (const SubsetEntry& s : entries) candidates &= s.attachable;
    std::vector<std::size_t> sites;
    candidates.forEach([&](std::size_t i) {
      if (i >= from) sites.push_back(i);
    });
    const std::size_t r = round.size();
    for (std::size_t site : sites) {
      if (stop_) return;
      std::vector<SubsetEntry> next = entries;
      next.resize(entries.size() * 2);
      bool valid = true;
      for (std::size_t m = entries.size(); m < next.size() && valid; ++m) {
        const std::size_t q = m - entries.size();  // Q: the subset of the old round
        Bits p = entries[q].p;
        p.set(site);
        if (e_.violates(p)) {
          valid = false;
          break;
        }
        // Every order of Q ∪ {site}: the last attachment is `site` (after Q) or a member of Q
        // (after the rest, which holds site).
        std::vector<std::string> protocols;
        for (const std::string& proto : entries[q].protocols)
          protocols.push_back(e_.attach(entries[q].p, proto, site));
        for (std::size_t j = 0; j < r; ++j) {
          if (!((q >> j) & 1u)) continue;
          const SubsetEntry& before = next[m & ~(std::size_t{1} << j)];
          for (const std::string& proto : before.protocols)
            protocols.push_back(e_.attach(before.p, proto, round[j]));
        }
        next[m] = entryFor(e_, p, std::move(protocols));
        // The sites of the old round not in Q must stay attachable after Q ∪ {site}.
        if (m + 1 < next.size())
          for (std::size_t j = 0; j < r; ++j)
            if (!((q >> j) & 1u) && !next[m].attachable.test(round[j])) valid = false;
      }
      if (!valid) continue;
      round.push_back(site);
      if (!visit(static_cast<const std::vector<std::size_t>&>(round), next.back())) stop_ = true;
      if (!stop_ && round.size() < robots_) dfs(next, round, site + 1, visit);
      round.pop_back();
    }
  }

  const ScheduleProblem& e_;
  unsigned robots_;
  bool stop_ = false;
};

}  // namespace cairn::planner::schedule
