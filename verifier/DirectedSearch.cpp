#include "verifier/DirectedSearch.h"

#include <array>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/Replay.h"
#include "verifier/Violation.h"

namespace cairn::verifier {
namespace {

using Bits = CellBits<kMaxWords>;

// splitmix64: a small, fast generator whose streams for different seeds are independent enough
// for choosing among a few sites; std:: engines differ between library versions, this does not.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

// How a walk orders the permitted sites: the highest score wins, ties at random.
enum class Policy {
  Random,          // every permitted site alike
  MostNeighbours,  // the site with the most blocks beside it: fills pockets, closes faces
  RowsOutward,     // the row nearest the marker's first: a base built row by row
  ColumnsOutward,  // the column nearest the marker's first
  AlongLastLine,   // the row of the last block, then its column: runs completed one at a time
};
constexpr std::array<Policy, 5> kPolicies = {Policy::Random, Policy::MostNeighbours,
                                             Policy::RowsOutward, Policy::ColumnsOutward,
                                             Policy::AlongLastLine};
// The share of uniformly random choices, by round of the policies.
constexpr std::array<double, 4> kNoise = {0.0, 0.02, 0.1, 0.3};

class Walker {
 public:
  Walker(const geometry::ShapeMap& design, const RuleSet& rules)
      : design_(design),
        rules_(rules),
        masks_(design),
        words_(masks_.words()),
        protocol_(rules.protocolBytes()),
        next_(rules.protocolBytes()),
        nbr_(design.size()) {
    for (std::size_t i = 0; i < design.size(); ++i)
      for (geometry::Direction d : geometry::kDirections)
        nbr_[i][static_cast<int>(d)] = design.indexOf(geometry::neighbour(design.cells()[i], d));
  }

  // One walk; returns its violation mask (0: it completed the design) and leaves the trace in
  // trace_ (design indices).
  std::uint8_t walk(Policy policy, double noise, Rng& rng, std::uint64_t& attachments) {
    Bits p;
    p.set(masks_.markerIndex());
    rules_.initialProtocol(protocol_);
    trace_.clear();
    std::size_t last = masks_.markerIndex();
    for (;;) {
      std::uint8_t mask = 0;
      if (masks_.blockedSites(p).any()) mask |= bitOf(Property::Blocked);
      if (masks_.unreachable(p).any()) mask |= bitOf(Property::Trapped);
      Bits allowed;
      rules_.attachable(view(p), protocol_, ref(allowed));
      const bool complete = andNot(masks_.all<kMaxWords>(), p).none();
      if (!complete && allowed.none()) mask |= bitOf(Property::DeadEnd);
      if (mask != 0 || complete) return mask;
      const std::size_t site = choose(allowed, p, policy, noise, last, rng);
      rules_.attach(view(p), protocol_, site, next_);
      protocol_.swap(next_);
      p.set(site);
      trace_.push_back(site);
      last = site;
      ++attachments;
    }
  }

  const std::vector<std::size_t>& trace() const { return trace_; }

 private:
  CellSetView view(const Bits& b) const { return {std::span<const Word>(b.w.data(), words_)}; }
  CellSetRef ref(Bits& b) const { return {std::span<Word>(b.w.data(), words_)}; }

  int score(std::size_t site, const Bits& p, Policy policy, std::size_t last) const {
    const geometry::Cell c = design_.cells()[site];
    const geometry::Cell l = design_.cells()[last];
    switch (policy) {
      case Policy::Random:
        return 0;
      case Policy::MostNeighbours: {
        int n = 0;
        for (int q : nbr_[site]) n += q >= 0 && p.test(static_cast<std::size_t>(q));
        return n;
      }
      case Policy::RowsOutward:
        return -std::abs(c.y);
      case Policy::ColumnsOutward:
        return -std::abs(c.x);
      case Policy::AlongLastLine:
        return c.y == l.y ? 2 : c.x == l.x ? 1 : 0;
    }
    return 0;
  }

  std::size_t choose(const Bits& allowed, const Bits& p, Policy policy, double noise,
                     std::size_t last, Rng& rng) {
    best_.clear();
    const bool random = noise > 0 && rng.unit() < noise;
    int top = 0;
    for (std::size_t i = 0; i < design_.size(); ++i) {
      if (!allowed.test(i)) continue;
      const int s = random ? 0 : score(i, p, policy, last);
      if (best_.empty() || s > top) {
        best_.clear();
        top = s;
      }
      if (s == top) best_.push_back(i);
    }
    return best_[rng.below(best_.size())];
  }

  const geometry::ShapeMap& design_;
  const RuleSet& rules_;
  DesignMasks masks_;
  std::size_t words_;
  std::vector<std::uint8_t> protocol_, next_;
  std::vector<std::array<int, 4>> nbr_;
  std::vector<std::size_t> trace_;
  std::vector<std::size_t> best_;
};

// The trace replayed under the rule set, as the counterexample it reports.
Counterexample replayed(const geometry::ShapeMap& design, const RuleSet& rules,
                        const std::vector<std::size_t>& trace) {
  Counterexample cx;
  for (std::size_t i : trace) cx.trace.push_back(design.cells()[i]);
  const ReplayResult r = replay(design, rules, cx.trace);
  if (r.refused || r.violations.empty())
    throw std::logic_error("the directed search's trace does not replay to a violation");
  std::uint8_t mask = 0;
  for (const Violation& v : r.violations) mask |= bitOf(v.kind);
  cx.kind = primaryViolation(mask);
  for (const Violation& v : r.violations)
    if (v.kind == cx.kind) cx.violations.push_back(v);
  for (const Violation& v : r.violations)
    if (v.kind != cx.kind) cx.violations.push_back(v);
  cx.structure = r.structure;
  cx.shortest = false;
  return cx;
}

}  // namespace

DirectedSearchResult searchDirected(const geometry::ShapeMap& design, const RuleSet& rules,
                                    const DirectedSearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  DirectedSearchResult out;
  Walker walker(design, rules);
  for (std::uint64_t w = 0; options.maxWalks == 0 || w < options.maxWalks; ++w) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      out.limit = Limit::Interrupted;
      break;
    }
    if (options.timeLimitSeconds > 0 && elapsed() >= options.timeLimitSeconds) {
      out.limit = Limit::Time;
      break;
    }
    const Policy policy = kPolicies[w % kPolicies.size()];
    const double noise = kNoise[(w / kPolicies.size()) % kNoise.size()];
    Rng rng{options.seed * 0x2545f4914f6cdd1dULL + w};
    ++out.walks;
    if (walker.walk(policy, noise, rng, out.attachments) != 0) {
      out.counterexample = replayed(design, rules, walker.trace());
      out.verdict = Verdict::Counterexample;
      break;
    }
  }
  // Every walk completed the design: still no proof.
  if (out.verdict == Verdict::Incomplete && out.limit == Limit::None) out.limit = Limit::Engine;
  out.seconds = elapsed();
  return out;
}

}  // namespace cairn::verifier
