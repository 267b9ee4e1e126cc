#pragma once
// The shared frame of the rule sets that are functions of P alone and computed with DesignMasks
// (adjacent, physical, row): width dispatch, the design's tables, and the refusal reasons they
// have in common. A rule set derives from MaskRuleSet<Self> and provides
//
//   template <std::size_t K> CellBits<K> sites(const CellBits<K>& p) const;   // the hot path
//   std::string ruleRefusal(const CellBits<kMaxWords>& p, std::size_t site) const;  // own reasons
//
// and, when its sites follow from P's neighbour masks, may also provide
//
//   template <std::size_t K> CellBits<K> sites(const CellBits<K>& p, const Neighbours<K>& n) const;
//
// with n == masks().neighbours(p), which the explorer's model calls through SiteKernel
// (verifier/SiteKernel.h) with the masks it computed for its own checks.
// sites() must return a subset of S \ P adjacent to P. ruleRefusal() is asked only for sites that
// are adjacent to P and refused by sites(); the frame words "not adjacent" itself.

#include <algorithm>
#include <cstdlib>
#include <string>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/RuleSet.h"
#include "verifier/SiteKernel.h"
#include "verifier/search/KeyWidth.h"

namespace cairn::verifier {

template <class Self>
class MaskRuleSet : public RuleSet,
                    public SiteKernel<1>,
                    public SiteKernel<2>,
                    public SiteKernel<3>,
                    public SiteKernel<4>,
                    public SiteKernel<8> {
 public:
  explicit MaskRuleSet(const geometry::ShapeMap& design) : design_(design), masks_(design) {}

  // The widths withExactKeyWidth runs at (verifier/search/KeyWidth.h), for the explorer's model.
  CellBits<1> kernelSites(const CellBits<1>& p, const Neighbours<1>& n) const final {
    return sitesWith<1>(p, n);
  }
  CellBits<2> kernelSites(const CellBits<2>& p, const Neighbours<2>& n) const final {
    return sitesWith<2>(p, n);
  }
  CellBits<3> kernelSites(const CellBits<3>& p, const Neighbours<3>& n) const final {
    return sitesWith<3>(p, n);
  }
  CellBits<4> kernelSites(const CellBits<4>& p, const Neighbours<4>& n) const final {
    return sitesWith<4>(p, n);
  }
  CellBits<8> kernelSites(const CellBits<8>& p, const Neighbours<8>& n) const final {
    return sitesWith<8>(p, n);
  }

  void attachable(CellSetView p, std::span<const std::uint8_t>, CellSetRef out) const final {
    // The design's own width (1, 2, 3, 4 or 8 words, what the explorer passes) runs at that width;
    // any other (a caller using wordsFor(n) words): widen, compute, narrow.
    const auto wide = [&] {
      const CellBits<kMaxWords> r = self().template sites<kMaxWords>(widen(p));
      for (std::size_t i = 0; i < out.words.size(); ++i) out.words[i] = i < kMaxWords ? r.w[i] : 0;
    };
    if (p.words.size() != masks_.words()) return wide();
    search::withExactKeyWidth<kMaxWords>(
        p.words.size(),
        [&](auto width) {
          constexpr std::size_t K = decltype(width)::value;
          self().template sites<K>(CellBits<K>::fromView(p)).store(out);
        },
        wide);
  }

  std::string refusal(CellSetView p, std::span<const std::uint8_t>, std::size_t site) const final {
    const CellBits<kMaxWords> wide = widen(p);
    CellBits<kMaxWords> one;
    one.set(site);
    if (!masks_.adjacentTo(wide).intersects(one))
      return cellName(site) + " is not adjacent to the structure";
    return self().ruleRefusal(wide, site);
  }

  const DesignMasks& masks() const { return masks_; }
  const geometry::ShapeMap& design() const { return design_; }

 protected:
  std::string cellName(std::size_t i) const { return geometry::toString(design_.cells()[i]); }

  // "blocked: (1, 0) and (-1, 0) hold blocks on opposite sides of (0, 0)", or "" when `site`
  // is not blocked in p.
  std::string blockedReason(const CellBits<kMaxWords>& p, std::size_t site) const {
    using geometry::Direction;
    const geometry::Cell c = design_.cells()[site];
    for (auto [a, b] : {std::pair{Direction::West, Direction::East},
                        std::pair{Direction::South, Direction::North}}) {
      const int ia = design_.indexOf(geometry::neighbour(c, a));
      const int ib = design_.indexOf(geometry::neighbour(c, b));
      if (ia >= 0 && ib >= 0 && p.test(static_cast<std::size_t>(ia)) &&
          p.test(static_cast<std::size_t>(ib)))
        return cellName(site) + " is blocked: " + cellName(static_cast<std::size_t>(ia)) + " and " +
               cellName(static_cast<std::size_t>(ib)) +
               " hold blocks on opposite sides of it (Fig. 2A)";
    }
    return {};
  }

 private:
  const Self& self() const { return static_cast<const Self&>(*this); }

  // The rule with P's neighbour masks given, for a rule set that takes them; else without.
  template <std::size_t K>
  CellBits<K> sitesWith(const CellBits<K>& p, const Neighbours<K>& n) const {
    if constexpr (requires(const Self& r) { r.template sites<K>(p, n); })
      return self().template sites<K>(p, n);
    else
      return self().template sites<K>(p);
  }

  CellBits<kMaxWords> widen(CellSetView p) const {
    CellBits<kMaxWords> b;
    for (std::size_t i = 0; i < std::min(p.words.size(), kMaxWords); ++i) b.w[i] = p.words[i];
    return b;
  }

  geometry::ShapeMap design_;
  DesignMasks masks_;
};

}  // namespace cairn::verifier
