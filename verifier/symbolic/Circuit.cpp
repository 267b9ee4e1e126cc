#include "verifier/symbolic/Circuit.h"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "verifier/RuleSet.h"
#include "verifier/symbolic/Cnf.h"
#include "verifier/symbolic/SiteEncoding.h"

namespace cairn::verifier::symbolic {

using geometry::Cell;
using geometry::Direction;
using geometry::kDirections;

namespace {

constexpr int di(Direction d) { return static_cast<int>(d); }

class Builder {
 public:
  // `key` is what the circuit is called (circuitKey), `own` the rule set whose encoders run.
  Builder(const geometry::ShapeMap& design, std::string_view key, Deadline* budget,
          const RuleSetInfo& own, std::string_view variant, bool coarse)
      : coarse_(coarse),
        design_(design),
        n_(design.size()),
        nbr_(design.size()),
        budget_(budget),
        own_(own),
        variant_(variant) {
    c_.rules = std::string(key);
    c_.protocol = own.encodeFaces != nullptr;
    for (std::size_t i = 0; i < n_; ++i)
      for (Direction d : kDirections)
        nbr_[i][di(d)] = design.indexOf(geometry::neighbour(design.cells()[i], d));
    const int m = design.indexOf({0, 0});
    if (m < 0) throw std::invalid_argument("the design does not contain its marker");
    marker_ = static_cast<std::size_t>(m);
    exterior_ = exteriorOf(design);
  }

  Circuit build() {
    declare();
    Aig& g = c_.aig;
    // Site selection: a decoder shared by prefix.
    std::vector<Lit> sel{kTrue};
    for (std::size_t b = c_.siteInputs.size(); b-- > 0;) {
      std::vector<Lit> wider;
      wider.reserve(sel.size() * 2);
      for (Lit s : sel) {
        tick(wider.size());
        wider.push_back(g.andOf(s, negate(c_.siteInputs[b])));
        wider.push_back(g.andOf(s, c_.siteInputs[b]));
      }
      sel.swap(wider);
    }
    // sel[v] is the code whose bits, most significant first, spell v.
    c_.attachable.assign(n_, kFalse);
    SiteEncoding e{design_, variant_, g, c_.block, budget_};
    e.neighbours = nbr_;
    e.marker = marker_;
    if (c_.protocol) e.face = c_.face;
    e.coarse = coarse_;
    own_.encodeAttachable(e);
    if (e.attachable.size() != n_)
      throw std::logic_error("the circuit encoder of " + own_.name + " gave " +
                             std::to_string(e.attachable.size()) + " sites for " +
                             std::to_string(n_) + " cells");
    c_.attachable = std::move(e.attachable);
    c_.overApproximate = e.overApproximate;
    c_.fullDefinitions = e.fullDefinitions;
    c_.coarser = e.coarse && e.coarser;
    go_.assign(n_, kFalse);
    for (std::size_t i = 0; i < n_; ++i) go_[i] = g.andOf(sel[i], c_.attachable[i]);
    c_.next.assign(n_, kTrue);
    for (std::size_t i = 0; i < n_; ++i) {
      tick(i);
      if (i == marker_) continue;
      c_.next[i] = g.orOf(c_.block[i], go_[i]);
      g.setNext(static_cast<std::size_t>(c_.cellLatch[i]), c_.next[i]);
    }
    if (c_.protocol) {
      e.go = go_;
      own_.encodeFaces(e);
    }
    properties();
    g.addOutput(c_.bad, "bad");
    return std::move(c_);
  }

 private:
  // Polls the budget every 256 steps of a loop over cells (a few thousand gates).
  void tick(std::size_t step) {
    if (budget_ != nullptr && (step & 0xff) == 0) budget_->poll();
  }
  std::string cellName(std::size_t i) const {
    return std::to_string(design_.cells()[i].x) + "," + std::to_string(design_.cells()[i].y);
  }
  bool inDesign(std::size_t i, Direction d) const { return nbr_[i][di(d)] >= 0; }
  std::size_t at(std::size_t i, Direction d) const {
    return static_cast<std::size_t>(nbr_[i][di(d)]);
  }
  Lit blockAt(std::size_t i, Direction d) const {
    return inDesign(i, d) ? c_.block[at(i, d)] : kFalse;
  }

  void declare() {
    Aig& g = c_.aig;
    std::size_t bits = 1;
    while ((std::size_t{1} << bits) < n_) ++bits;
    for (std::size_t b = 0; b < bits; ++b) c_.siteInputs.push_back(g.addInput("site" + std::to_string(b)));
    c_.region.assign(n_, kFalse);
    for (std::size_t i = 0; i < n_; ++i) {
      tick(i);
      if (i != marker_ && !exterior_.seed[i]) c_.region[i] = g.addInput("region " + cellName(i));
    }
    for (std::size_t h = 0; h < exterior_.holes.size(); ++h)
      holeInputs_.push_back(g.addInput("hole" + std::to_string(h)));
    c_.block.assign(n_, kTrue);
    c_.cellLatch.assign(n_, -1);
    for (std::size_t i = 0; i < n_; ++i) {
      tick(i);
      if (i == marker_) continue;
      c_.cellLatch[i] = static_cast<int>(g.latchCount());
      c_.block[i] = g.addLatch(false, cellName(i));
    }
    c_.face.assign(n_, {});
    for (auto& f : c_.face)
      for (auto& bitsOf : f) bitsOf = {kFalse, kFalse};
    if (!c_.protocol) return;
    for (std::size_t i = 0; i < n_; ++i)
      for (Direction d : kDirections) {
        if (!inDesign(i, d)) continue;
        const std::string name = cellName(i) + " " + std::string(geometry::toString(d));
        // The marker's faces toward design cells start open (bit 0 set).
        c_.face[i][di(d)][0] = g.addLatch(i == marker_, name + " bit0");
        c_.face[i][di(d)][1] = g.addLatch(false, name + " bit1");
      }
  }

  void properties() {
    Aig& g = c_.aig;
    std::vector<Lit> all, anyAttachable, blockedSites;
    for (std::size_t i = 0; i < n_; ++i) {
      tick(i);
      all.push_back(c_.block[i]);
      anyAttachable.push_back(c_.attachable[i]);
      const Lit opposite = g.orOf(
          g.andOf(blockAt(i, Direction::East), blockAt(i, Direction::West)),
          g.andOf(blockAt(i, Direction::North), blockAt(i, Direction::South)));
      blockedSites.push_back(g.andOf(negate(c_.block[i]), opposite));
    }
    c_.deadEnd = g.andOf(negate(g.andAll(all)), negate(g.orAll(anyAttachable)));
    c_.blocked = g.orAll(blockedSites);
    c_.blockedSites = std::move(blockedSites);
    // Trapped: the region inputs name a closed set of empty cells away from the outside.
    std::vector<Lit> closed, some;
    std::vector<std::vector<std::size_t>> holesOf(n_);
    for (std::size_t h = 0; h < exterior_.holes.size(); ++h)
      for (std::size_t d : exterior_.holes[h]) holesOf[d].push_back(h);
    for (std::size_t i = 0; i < n_; ++i) {
      tick(i);
      const Lit r = c_.region[i];
      if (r == kFalse) continue;
      some.push_back(r);
      closed.push_back(g.orOf(negate(r), negate(c_.block[i])));
      for (Direction d : kDirections) {
        if (!inDesign(i, d)) continue;
        const std::size_t j = at(i, d);
        closed.push_back(g.orOf(negate(r), g.orOf(c_.block[j], c_.region[j])));
      }
      for (std::size_t h : holesOf[i]) closed.push_back(g.orOf(negate(r), holeInputs_[h]));
    }
    for (std::size_t h = 0; h < exterior_.holes.size(); ++h)
      for (std::size_t d : exterior_.holes[h])
        closed.push_back(g.orOf(negate(holeInputs_[h]), g.orOf(c_.block[d], c_.region[d])));
    c_.trapped = g.andOf(g.orAll(some), g.andAll(closed));
    c_.bad = g.orOf(c_.deadEnd, g.orOf(c_.blocked, c_.trapped));
  }

  bool coarse_;
  const geometry::ShapeMap& design_;
  std::size_t n_;
  std::vector<std::array<int, 4>> nbr_;
  Deadline* budget_;
  const RuleSetInfo& own_;
  std::string_view variant_;
  std::size_t marker_ = 0;
  Exterior exterior_;
  Circuit c_;
  std::vector<Lit> holeInputs_, go_;
};

}  // namespace

void SiteEncoding::poll(std::size_t step) const {
  if (budget != nullptr && (step & 0xff) == 0) budget->poll();
}

AdjacentTest adjacentTest(SiteEncoding& en, std::size_t i) {
  Aig& g = en.aig;
  const Lit e = en.blockAt(i, Direction::East), w = en.blockAt(i, Direction::West),
            nn = en.blockAt(i, Direction::North), s = en.blockAt(i, Direction::South);
  const Lit horizontal = g.orOf(e, w), vertical = g.orOf(nn, s);
  const Lit adjacent = g.andOf(negate(en.block[i]), g.orOf(horizontal, vertical));
  return {adjacent, horizontal, vertical};
}

Lit physicalTest(SiteEncoding& en, std::size_t i, const AdjacentTest& a) {
  Aig& g = en.aig;
  const Lit e = en.blockAt(i, Direction::East), w = en.blockAt(i, Direction::West),
            nn = en.blockAt(i, Direction::North), s = en.blockAt(i, Direction::South);
  const Lit opposite = g.orOf(g.andOf(e, w), g.andOf(nn, s));
  return g.andOf(a.adjacent, negate(opposite));
}

namespace {

// The rule set named by a circuit key ("alg1:1A" names alg1, variant 1A), when it has an
// encoder.
const RuleSetInfo* encoderOf(std::string_view key) {
  const std::size_t colon = key.find(':');
  const RuleSetInfo* info = findRuleSet(key.substr(0, colon));
  if (info == nullptr || info->encodeAttachable == nullptr) return nullptr;
  // Only a rule set with variants takes a key with one.
  return colon == std::string_view::npos || !info->variants.empty() ? info : nullptr;
}

}  // namespace

std::vector<std::string> circuitRuleSets() {
  std::vector<std::string> n;
  for (const RuleSetInfo* r : allRuleSets())
    if (r->encodeAttachable != nullptr) n.push_back(r->name);
  return n;
}

bool circuitSupports(std::string_view rules) { return encoderOf(rules) != nullptr; }

std::string circuitKey(std::string_view rules, std::string_view variant) {
  const RuleSetInfo* info = findRuleSet(rules);
  if (info == nullptr || info->variants.empty()) return std::string(rules);
  return std::string(rules) + ":" +
         std::string(variant.empty() ? std::string_view(info->defaultVariant) : variant);
}

std::string circuitObstacle(const geometry::ShapeMap& design, std::string_view rules) {
  const RuleSetInfo* own = encoderOf(rules);
  if (own == nullptr || own->circuitObstacle == nullptr) return "";
  const std::size_t colon = rules.find(':');
  const std::string key = circuitKey(
      own->name, colon == std::string_view::npos ? std::string_view{} : rules.substr(colon + 1));
  return own->circuitObstacle(design, std::string_view(key).substr(key.find(':') + 1));
}

Circuit buildCircuit(const geometry::ShapeMap& design, std::string_view rules, Deadline* budget) {
  return buildCircuit(design, rules, budget, false);
}

Circuit buildCircuit(const geometry::ShapeMap& design, std::string_view rules, Deadline* budget,
                     bool coarse) {
  const RuleSetInfo* own = encoderOf(rules);
  if (own == nullptr)
    throw std::invalid_argument("no circuit encoding for the rule set '" + std::string(rules) +
                                "'; encoded: " + alternatives(circuitRuleSets()));
  const std::size_t colon = rules.find(':');
  const std::string_view variant =
      colon == std::string_view::npos ? std::string_view{} : rules.substr(colon + 1);
  return Builder(design, circuitKey(own->name, variant), budget, *own, variant, coarse).build();
}

std::vector<bool> Circuit::latchValues(const std::vector<bool>& p,
                                       std::span<const std::uint8_t> protocolBytes) const {
  std::vector<bool> v(aig.latchCount(), false);
  for (std::size_t i = 0; i < cellLatch.size(); ++i)
    if (cellLatch[i] >= 0) v[static_cast<std::size_t>(cellLatch[i])] = p[i];
  if (protocol)
    for (std::size_t i = 0; i < face.size(); ++i)
      for (int d = 0; d < 4; ++d)
        for (int b = 0; b < 2; ++b) {
          const Lit l = face[i][d][b];
          if (l == kFalse) continue;
          v[varOf(l) - 1 - aig.inputCount()] = (protocolBytes[i] >> (2 * d + b)) & 1u;
        }
  return v;
}

std::vector<bool> Circuit::inputsChoosing(std::size_t site) const {
  std::vector<bool> in(aig.inputCount(), false);
  for (std::size_t b = 0; b < siteInputs.size(); ++b)
    in[varOf(siteInputs[b]) - 1] = (site >> b) & 1u;
  return in;
}

Exterior exteriorOf(const geometry::ShapeMap& design) {
  Exterior ex;
  const std::size_t n = design.size();
  ex.seed.assign(n, false);
  const geometry::Box box = design.bounds();
  const int w = box.width(), h = box.height();
  // Label the empty cells of the box by 4-connected component; those touching the box's edge
  // are outside, the others are holes.
  std::vector<int> label(static_cast<std::size_t>(w) * h, -1);
  const auto slot = [&](Cell c) -> int& {
    return label[static_cast<std::size_t>(c.y - box.minY) * w + (c.x - box.minX)];
  };
  std::vector<bool> outside;
  for (int y = box.minY; y <= box.maxY; ++y)
    for (int x = box.minX; x <= box.maxX; ++x) {
      if (design.contains({x, y}) || slot({x, y}) >= 0) continue;
      const int id = static_cast<int>(outside.size());
      bool out = false;
      std::vector<Cell> todo{{x, y}};
      slot({x, y}) = id;
      while (!todo.empty()) {
        const Cell c = todo.back();
        todo.pop_back();
        for (Direction d : kDirections) {
          const Cell m = geometry::neighbour(c, d);
          if (!box.contains(m)) {
            out = true;
          } else if (!design.contains(m) && slot(m) < 0) {
            slot(m) = id;
            todo.push_back(m);
          }
        }
      }
      outside.push_back(out);
    }
  std::vector<std::vector<std::size_t>> holes(outside.size());
  for (std::size_t i = 0; i < n; ++i)
    for (Direction d : kDirections) {
      const Cell m = geometry::neighbour(design.cells()[i], d);
      if (!box.contains(m)) {
        ex.seed[i] = true;
      } else if (!design.contains(m)) {
        const auto id = static_cast<std::size_t>(slot(m));
        if (outside[id])
          ex.seed[i] = true;
        else if (holes[id].empty() || holes[id].back() != i)
          holes[id].push_back(i);
      }
    }
  for (auto& hole : holes)
    if (!hole.empty()) ex.holes.push_back(std::move(hole));
  return ex;
}

}  // namespace cairn::verifier::symbolic
