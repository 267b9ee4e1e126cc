#include "verifier/rules/Alg1.h"

#include <bit>
#include <stdexcept>
#include <string>
#include <vector>

#include "verifier/Alg1Step.h"
#include "verifier/rules/Alg1Circuit.h"

namespace cairn::verifier {

using geometry::Cell;
using geometry::Pose;

bool alg1StartOutsideEveryStructure(const geometry::ShapeMap& design, Cell site) {
  geometry::Box box = design.bounds();
  box = {box.minX - 1, box.minY - 1, box.maxX + 1, box.maxY + 1};
  if (!box.contains(site)) return true;
  const int w = box.width(), h = box.height();
  std::vector<char> seen(static_cast<std::size_t>(w) * h, 0);
  const auto at = [&](Cell c) -> char& {
    return seen[static_cast<std::size_t>(c.y - box.minY) * w + (c.x - box.minX)];
  };
  std::vector<Cell> stack{{box.minX, box.minY}};
  at(stack.back()) = 1;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    if (c == site) return true;
    for (geometry::Direction d : geometry::kDirections) {
      const Cell n = geometry::neighbour(c, d);
      if (!box.contains(n) || at(n) || design.contains(n)) continue;
      at(n) = 1;
      stack.push_back(n);
    }
  }
  return false;
}

namespace {

class Alg1Rules final : public RuleSet {
 public:
  // `start` is set for 1A only.
  Alg1Rules(const geometry::ShapeMap& design, std::optional<Pose> start)
      : design_(design), start_(start) {
    if (start_) startAlwaysOutside_ = alg1StartOutsideEveryStructure(design_, start_->site);
  }

  void attachable(CellSetView p, std::span<const std::uint8_t>, CellSetRef out) const override {
    out.clear();
    const DesignWorld world{design_, p};
    const auto occupied = [&world](Cell c) { return world.occupied(c); };
    const Pose anchor = geometry::outerPoseBelow(design_.cells()[lowestBlock(p)]);
    if (start_) {
      if (!startAlwaysOutside_ && !onContour(*start_, anchor, occupied)) return;
      const Alg1Run run = runAlg1(Alg1Robot{*start_, false}, world);
      if (run.attachedAt) out.set(static_cast<std::size_t>(design_.indexOf(run.attachedAt->site)));
      return;
    }
    anyStart(anchor, world, out);
  }

  // Cold path (replay): recomputes the robots' choice and names it.
  std::string refusal(CellSetView p, std::span<const std::uint8_t> protocol,
                      std::size_t site) const override {
    std::vector<Word> words(p.words.size(), 0);
    const CellSetRef chosen{words};
    attachable(p, protocol, chosen);
    std::string sites;
    for (std::size_t i = 0; i < design_.size(); ++i)
      if (CellSetView(chosen).test(i))
        sites += (sites.empty() ? "" : ", ") + geometry::toString(design_.cells()[i]);
    const std::string head =
        "no robot running Alg 1 attaches at " + geometry::toString(design_.cells()[site]) + ": ";
    if (start_)
      return head + (sites.empty()
                         ? "a robot entering at the marker's distinct edge circles "
                           "the structure without finding a site"
                         : "a robot entering at the marker's distinct edge attaches at " + sites);
    return head + (sites.empty()
                       ? "robots starting anywhere on the perimeter find no site"
                       : "robots starting anywhere on the perimeter attach only at " + sites);
  }

 private:
  static std::size_t lowestBlock(CellSetView p) {
    // Cells are row-major from the south, so the first block is a southmost one.
    for (std::size_t w = 0; w < p.words.size(); ++w)
      if (p.words[w]) return w * 64 + static_cast<std::size_t>(std::countr_zero(p.words[w]));
    throw std::logic_error("alg1: empty partial structure (the marker is always in P)");
  }

  template <class Occupied>
  static bool onContour(Pose pose, Pose anchor, const Occupied& occupied) {
    Pose q = anchor;
    do {
      if (q == pose) return true;
      q = geometry::nextPose(q, occupied);
    } while (q != anchor);
    return false;
  }

  // The union, over every start pose q of the outer contour, of the site where a robot started
  // at (q, seen-row-start = false) attaches. Running each start separately costs O(N²) steps on
  // a contour of N poses; instead, with A(q, flag) = alg1Step({q, flag}).attach:
  // - a robot started at q attaches at q when A(q, false);
  // - otherwise it moves on with flag false (and is then a robot started at the next pose, which
  //   the union covers anyway), or with the flag just set, and then attaches at the first pose
  //   r after q with A(r, true).
  // So the union is {q : A(q, false)} ∪ {first r after q with A(r, true) : q sets the flag},
  // found in at most two rounds of the contour.
  void anyStart(Pose anchor, const DesignWorld& world, CellSetRef out) const {
    const auto occupied = [&world](Cell c) { return world.occupied(c); };
    bool pending = false;  // some pose since the last A(r, true) set the flag
    Pose q = anchor;
    for (int round = 0; round < 2; ++round) {
      do {
        const Alg1Step flagged = alg1Step(Alg1Robot{q, true}, world);
        if (flagged.attach && pending) {
          out.set(siteIndex(q));
          pending = false;
        }
        if (round == 0) {
          const Alg1Step fresh = alg1Step(Alg1Robot{q, false}, world);
          if (fresh.attach)
            out.set(siteIndex(q));
          else if (fresh.next.seenRowStart)
            pending = true;
        } else if (!pending) {
          return;
        }
        q = geometry::nextPose(q, occupied);
      } while (q != anchor);
    }
  }

  std::size_t siteIndex(Pose q) const { return static_cast<std::size_t>(design_.indexOf(q.site)); }

  geometry::ShapeMap design_;
  std::optional<Pose> start_;
  bool startAlwaysOutside_ = true;
};

std::unique_ptr<RuleSet> makeAlg1(const geometry::ShapeMap& design, std::string_view variant) {
  if (variant == "1B" || variant == "1C" || variant.empty())
    return std::make_unique<Alg1Rules>(design, std::nullopt);
  if (variant != "1A")
    throw std::invalid_argument("alg1: unknown variant '" + std::string(variant) +
                                "'; expected 1A, 1B or 1C");
  const auto edge = design.markerEdge();
  if (!edge)
    throw std::invalid_argument(
        "alg1 variant 1A needs the design's `marker-edge` header: robots establish their "
        "position at the marker's distinct face");
  const Cell site = geometry::neighbour({0, 0}, *edge);
  if (design.contains(site))
    throw std::invalid_argument(
        "alg1 variant 1A: the site beyond the marker's " + std::string(geometry::toString(*edge)) +
        " face, " + geometry::toString(site) +
        ", is a design cell, so the distinct edge is not on the boundary of the final shape "
        "(SPEC §2 marker-edge); give a marker-edge that faces out of the design");
  // Standing beyond the face with the marker on the left: left(heading) points back at it.
  const Pose start{site, geometry::rightOf(geometry::opposite(*edge))};
  return std::make_unique<Alg1Rules>(design, start);
}

}  // namespace

RuleSetInfo alg1RuleSet() {
  return {"alg1",
          "where a robot running Alg 1 (lines 5-13) attaches; variant 1A enters at the marker's "
          "distinct edge, 1B/1C anywhere on the perimeter",
          "Section IV-A to IV-C, Alg. 1",
          &makeAlg1,
          {"1A", "1B", "1C"},
          "1B",
          false,
          &encodeAlg1Attachable};
}

}  // namespace cairn::verifier
