#include "verifier/rules/Alg2.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "geometry/EnumNames.h"
#include "geometry/ShapeMap.h"
#include "verifier/rules/Alg2Circuit.h"

namespace cairn::verifier {
namespace {

using geometry::Direction;
using geometry::kDirections;

constexpr int dirIndex(Direction d) { return static_cast<int>(d); }

FaceState f(FaceState s) {
  switch (s) {
    case FaceState::Done:
      return FaceState::Corner;
    case FaceState::Open:
      return FaceState::Open;
    case FaceState::Corner:
    case FaceState::Closed:
      return FaceState::Closed;
  }
  return FaceState::Closed;
}

void setFace(std::span<std::uint8_t> protocol, std::size_t cell, Direction d, FaceState s) {
  const int shift = 2 * dirIndex(d);
  protocol[cell] = static_cast<std::uint8_t>((protocol[cell] & ~(3u << shift)) |
                                             (static_cast<unsigned>(s) << shift));
}

class Alg2Protocol final : public RuleSet {
 public:
  Alg2Protocol(const geometry::ShapeMap& design, Alg2Variant variant)
      : variant_(variant), size_(design.size()), cells_(design.cells()), nbr_(design.size()) {
    for (std::size_t i = 0; i < size_; ++i)
      for (Direction d : kDirections)
        nbr_[i][dirIndex(d)] = design.indexOf(geometry::neighbour(design.cells()[i], d));
    marker_ = static_cast<std::size_t>(design.indexOf({0, 0}));
  }

  std::size_t protocolBytes() const override { return size_; }

  void initialProtocol(std::span<std::uint8_t> out) const override {
    std::fill(out.begin(), out.end(), std::uint8_t{0});
    for (Direction d : kDirections)
      setFace(out, marker_, d, design(marker_, d) ? FaceState::Open : FaceState::Closed);
  }

  void attachable(CellSetView p, std::span<const std::uint8_t> protocol,
                  CellSetRef out) const override {
    out.clear();
    for (std::size_t c = 0; c < size_; ++c) {
      if (p.test(c)) continue;
      std::array<bool, 4> block{};
      bool any = false;
      for (Direction d : kDirections) any |= block[dirIndex(d)] = isBlock(p, c, d);
      if (!any || (block[0] && block[2]) || (block[1] && block[3])) continue;
      bool granted = true;
      for (Direction d : kDirections) {
        if (!block[dirIndex(d)]) continue;
        const FaceState s = faceState(protocol, nbrOf(c, d), geometry::opposite(d));
        granted &= s == FaceState::Open || s == FaceState::Corner;
      }
      if (granted) out.set(c);
    }
  }

  std::string refusal(CellSetView p, std::span<const std::uint8_t> protocol,
                      std::size_t site) const override {
    const auto name = [&](std::size_t i) { return geometry::toString(cells_[i]); };
    for (Direction d : {Direction::East, Direction::North})
      if (isBlock(p, site, d) && isBlock(p, site, geometry::opposite(d)))
        return "blocked: " + name(nbrOf(site, d)) + " and " +
               name(nbrOf(site, geometry::opposite(d))) + " hold blocks on opposite sides";
    for (Direction d : kDirections) {
      if (!isBlock(p, site, d)) continue;
      const Direction face = geometry::opposite(d);
      const FaceState s = faceState(protocol, nbrOf(site, d), face);
      if (s == FaceState::Open || s == FaceState::Corner) continue;
      return "the block at " + name(nbrOf(site, d)) + " refuses: its " +
             std::string(geometry::toString(face)) + " face, toward " + name(site) + ", is " +
             std::string(toString(s)) + " (Alg 2 grants attachment only at open or corner faces)";
    }
    return {};
  }

  // A block's byte moves with the block, and each face's two bits to the image of that face.
  bool mapsProtocol() const override { return true; }
  void mapProtocol(geometry::Symmetry g, std::span<const std::uint32_t> cellImage,
                   std::span<const std::uint8_t> in, std::span<std::uint8_t> out) const override {
    for (std::size_t i = 0; i < size_; ++i) {
      std::uint8_t b = 0;
      for (Direction d : kDirections)
        b = static_cast<std::uint8_t>(
            b | (((in[i] >> (2 * dirIndex(d))) & 3u) << (2 * dirIndex(g.apply(d)))));
      out[cellImage[i]] = b;
    }
  }

  void attach(CellSetView p, std::span<const std::uint8_t> protocol, std::size_t site,
              std::span<std::uint8_t> next) const override {
    std::copy(protocol.begin(), protocol.end(), next.begin());
    // 1. Row locks, before the attachment, from every block granting through an open face.
    for (Direction d : kDirections) {
      if (!isBlock(p, site, d)) continue;
      const std::size_t asker = nbrOf(site, d);
      const Direction face = geometry::opposite(d);
      if (faceState(protocol, asker, face) != FaceState::Open) continue;
      for (Direction along : {geometry::leftOf(face), geometry::rightOf(face)})
        for (int q = nbr_[asker][dirIndex(along)]; q >= 0 && p.test(q) && design(q, face);
             q = nbr_[q][dirIndex(along)])
          if (faceState(next, q, face) == FaceState::Open)
            setFace(next, q, face, FaceState::Closed);
    }
    // 2. The attachment: neighbours' faces toward the site become done, their side neighbours'
    //    faces on that side corner.
    for (Direction d : kDirections) {
      if (!isBlock(p, site, d)) continue;
      const std::size_t b = nbrOf(site, d);
      const Direction face = geometry::opposite(d);
      setFace(next, b, face, FaceState::Done);
      for (Direction side : {geometry::leftOf(face), geometry::rightOf(face)}) {
        const int n = nbr_[b][dirIndex(side)];
        if (n < 0 || !p.test(n)) continue;
        const int beyond = nbr_[n][dirIndex(face)];
        if (beyond >= 0 && !p.test(beyond)) setFace(next, n, face, FaceState::Corner);
      }
    }
    // 3. The new block's own faces, from the state before this attachment's messages: they
    //    change no face the new block reads (those are perpendicular to the face toward it).
    next[site] = 0;
    for (Direction g : kDirections) setFace(next, site, g, newFace(p, protocol, site, g));
  }

 private:
  bool design(std::size_t cell, Direction d) const { return nbr_[cell][dirIndex(d)] >= 0; }
  std::size_t nbrOf(std::size_t cell, Direction d) const {
    return static_cast<std::size_t>(nbr_[cell][dirIndex(d)]);
  }
  bool isBlock(CellSetView p, std::size_t cell, Direction d) const {
    const int n = nbr_[cell][dirIndex(d)];
    return n >= 0 && p.test(static_cast<std::size_t>(n));
  }

  FaceState newFace(CellSetView p, std::span<const std::uint8_t> protocol, std::size_t site,
                    Direction g) const {
    if (!design(site, g)) return FaceState::Closed;
    if (isBlock(p, site, g)) return FaceState::Done;
    for (Direction x : {geometry::leftOf(g), geometry::rightOf(g)}) {
      if (!isBlock(p, site, x)) continue;
      const std::size_t behind = nbrOf(site, x);
      if (variant_ == Alg2Variant::Fixed && !design(behind, g)) {
        // The behind block's face is closed only because the site beyond it is not in the
        // design; it says nothing about the run that starts at site + g. In a hole-free design
        // that run holds no block yet (docs/rules-alg1-alg2.md, "alg2-fixed").
        return FaceState::Open;
      }
      return f(faceState(protocol, behind, g));
    }
    return FaceState::Open;
  }

  Alg2Variant variant_;
  std::size_t size_;
  std::vector<geometry::Cell> cells_;
  std::vector<std::array<int, 4>> nbr_;  // design index of each neighbour, -1 outside S
  std::size_t marker_ = 0;
};

std::unique_ptr<RuleSet> makeLiteral(const geometry::ShapeMap& design, std::string_view) {
  return makeAlg2(design, Alg2Variant::Literal);
}

}  // namespace

std::string_view toString(FaceState s) {
  static constexpr geometry::EnumNames<FaceState, 4> kNames({"closed", "open", "corner", "done"});
  return kNames[s];
}

std::unique_ptr<RuleSet> makeAlg2(const geometry::ShapeMap& design, Alg2Variant variant) {
  return std::make_unique<Alg2Protocol>(design, variant);
}

std::vector<std::size_t> rowLockPath(const geometry::ShapeMap& design, CellSetView p,
                                     std::size_t asker, Direction face) {
  const auto indexAt = [&](std::size_t cell, Direction d) {
    return design.indexOf(geometry::neighbour(design.cells()[cell], d));
  };
  std::vector<std::size_t> path{asker};
  for (Direction along : {geometry::leftOf(face), geometry::rightOf(face)})
    for (int q = indexAt(asker, along); q >= 0 && p.test(static_cast<std::size_t>(q)) &&
                                        indexAt(static_cast<std::size_t>(q), face) >= 0;
         q = indexAt(static_cast<std::size_t>(q), along))
      path.push_back(static_cast<std::size_t>(q));
  return path;
}

RuleSetInfo alg2RuleSet() {
  RuleSetInfo info{
      "alg2",
      "the communicating-block protocol read literally: face states open/closed/corner/done, "
      "row-lock messages and the f function",
      "Section IV-D, Alg. 2, Figs. 4-5", &makeLiteral};
  // The protocol as written has counterexamples (alg2-fixed corrects it): a baseline.
  info.baseline = true;
  info.encodeAttachable = &encodeAlg2Attachable;
  info.encodeFaces = &encodeAlg2LiteralFaces;
  info.circuitGatesPerCell = 42;
  // The faces map block by block and face by face (mapProtocol); the row lock travels both ways.
  info.symmetries = allSymmetries();
  return info;
}

}  // namespace cairn::verifier
