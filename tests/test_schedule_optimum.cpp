// The exact schedule search (planner/ConstructionOrder.h) against an independent minimum: on every
// library design of at most kMaxCells cells (holes and other invalid designs included), under
// every built-in rule set and variant, for K = 1, 2, 3 robots, the fewest rounds found by a plain
// breadth-first search over (P, protocol states) whose rounds are every subset of at most K
// empty sites, checked by replaying every permutation from every protocol state. The schedule
// search must find exactly that many rounds and call them optimal, or prove that there is no
// complete schedule exactly where the plain search finds none. Whatever its enumeration order,
// pruning and deduplication, these are its results.

#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "geometry/ShapeParser.h"
#include "planner/ConstructionOrder.h"
#include "tests/ShapeLibrary.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/RuleSet.h"

using cairn::geometry::ShapeMap;
using cairn::verifier::CellBits;
using cairn::verifier::Word;

namespace {

constexpr std::size_t kMaxCells = 12;  // one word per structure, and every subset of K sites

// A structure and the protocol states the orders leading to it may have left (sorted, unique).
using Node = std::pair<Word, std::vector<std::string>>;

class PlainSearch {
 public:
  PlainSearch(const ShapeMap& design, const cairn::verifier::RuleSet& rules)
      : masks_(design), rules_(rules), n_(design.size()) {
    all_ = n_ == 64 ? ~Word{0} : (Word{1} << n_) - 1;
  }

  // The fewest rounds from the marker to the whole design; none when no schedule completes it.
  std::optional<std::size_t> minimumRounds(unsigned robots) const {
    std::string proto(rules_.protocolBytes(), '\0');
    if (!proto.empty()) rules_.initialProtocol(bytes(proto));
    Node start{Word{1} << masks_.markerIndex(), {proto}};
    if (start.first == all_) return 0;
    std::set<Node> seen{start};
    std::vector<Node> layer{start};
    for (std::size_t rounds = 1; !layer.empty(); ++rounds) {
      std::vector<Node> next;
      for (const Node& node : layer) {
        std::vector<std::size_t> empty;
        for (std::size_t i = 0; i < n_; ++i)
          if (!((node.first >> i) & 1u)) empty.push_back(i);
        std::vector<std::size_t> round;
        // Every subset of at most `robots` empty sites.
        auto subsets = [&](auto& self, std::size_t from) -> bool {
          for (std::size_t j = from; j < empty.size(); ++j) {
            round.push_back(empty[j]);
            if (std::optional<Node> child = apply(node, round)) {
              if (child->first == all_) return true;
              if (seen.insert(*child).second) next.push_back(std::move(*child));
            }
            if (round.size() < robots && self(self, j + 1)) return true;
            round.pop_back();
          }
          return false;
        };
        if (subsets(subsets, 0)) return rounds;
      }
      layer = std::move(next);
    }
    return std::nullopt;
  }

 private:
  // The node after `round` when every permutation of it, from every protocol state of `node`,
  // attaches site after site without a blocked or trapped structure on the way.
  std::optional<Node> apply(const Node& node, std::vector<std::size_t> round) const {
    std::sort(round.begin(), round.end());
    std::set<std::string> after;
    do {
      for (const std::string& start : node.second) {
        Word p = node.first;
        std::string proto = start;
        for (std::size_t site : round) {
          Word attachable = 0;
          rules_.attachable(view(p), cbytes(proto), cairn::verifier::CellSetRef{{&attachable, 1}});
          if (!((attachable >> site) & 1u)) return std::nullopt;
          if (!proto.empty()) {
            std::string next = proto;
            rules_.attach(view(p), cbytes(proto), site, bytes(next));
            proto = std::move(next);
          }
          p |= Word{1} << site;
          CellBits<1> b;
          b.w[0] = p;
          if (masks_.blockedSites(b).any() || masks_.unreachable(b).any()) return std::nullopt;
        }
        after.insert(proto);
      }
    } while (std::next_permutation(round.begin(), round.end()));
    Word p = node.first;
    for (std::size_t site : round) p |= Word{1} << site;
    return Node{p, {after.begin(), after.end()}};
  }

  static cairn::verifier::CellSetView view(const Word& p) { return {{&p, 1}}; }
  static std::span<const std::uint8_t> cbytes(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
  }
  static std::span<std::uint8_t> bytes(std::string& s) {
    return {reinterpret_cast<std::uint8_t*>(s.data()), s.size()};
  }

  cairn::verifier::DesignMasks masks_;
  const cairn::verifier::RuleSet& rules_;
  std::size_t n_;
  Word all_ = 0;
};

}  // namespace

TEST_CASE("the exact schedule search finds the fewest rounds on every small library design") {
  std::size_t designs = 0, runs = 0, impossible = 0, shorterThanGreedy = 0;
  for (const std::string& file : cairn::test::shapeFiles("shapes")) {
    const ShapeMap design = cairn::geometry::readShapeFile(file);
    if (design.size() > kMaxCells) continue;
    ++designs;
    for (const cairn::verifier::RuleSetInfo& info : cairn::verifier::ruleSets()) {
      std::vector<std::string> variants = info.variantNames();
      if (variants.empty()) variants.push_back("");
      for (const std::string& variant : variants) {
        std::unique_ptr<cairn::verifier::RuleSet> rules;
        try {
          rules = info.make(design, variant);
        } catch (const std::invalid_argument&) {
          continue;  // e.g. 1A on a design without a marker edge
        }
        REQUIRE(cairn::verifier::paddedWordsFor(design.size()) == 1);
        const PlainSearch plain(design, *rules);
        for (unsigned robots = 1; robots <= 3; ++robots) {
          INFO(file << " under " << info.name << (variant.empty() ? "" : ":" + variant) << ", "
                    << robots << " robots");
          cairn::planner::ScheduleOptions options;
          options.robots = robots;
          const cairn::planner::Schedule s =
              cairn::planner::scheduleRounds(design, *rules, info.name, options);
          const std::optional<std::size_t> fewest = plain.minimumRounds(robots);
          ++runs;
          REQUIRE_FALSE(s.budgetHit);
          if (!fewest) {
            ++impossible;
            CHECK_FALSE(s.complete);
            CHECK(s.provenImpossible);
            continue;
          }
          REQUIRE(s.complete);
          CHECK(s.optimal);
          CHECK(s.rounds.size() == *fewest);
          CHECK(cairn::planner::checkSchedule(design, *rules, robots, s.rounds) == "");
          if (s.method == cairn::planner::ScheduleMethod::Exact && s.statesExplored != 0 &&
              s.note.find("greedy needed") != std::string::npos)
            ++shorterThanGreedy;
        }
      }
    }
  }
  // The sweep is not vacuous: it covers designs of every kind, some with no complete schedule
  // and some where the greedy schedule is beaten.
  CHECK(designs >= 20);
  CHECK(impossible > 0);
  CHECK(shorterThanGreedy > 0);
  WARN(designs << " designs, " << runs << " schedules, " << impossible
               << " without a complete one, " << shorterThanGreedy << " shorter than the greedy");
}
