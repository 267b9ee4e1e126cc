#pragma once
// The model of SPEC §3 (verifier/Model.h): a state is a partial structure P, plus the rule set's
// protocol state when it has one, and a transition attaches one block at a site the rule set
// permits. The three properties are checked with the design's masks, independently of the rule
// set, so every rule set is held to the same definition of dead end, blocked and trapped.
//
// Key layout: words [0, W) are P (W = paddedWordsFor(cells)); the protocol bytes follow from
// word W on, zero-padded to the key width K. Without protocol state K == W.
//
// Rule is void (any rule set, the kernel called through SiteKernel), or a final mask rule set
// (verifier/rules/MaskRuleSet.h) without protocol state whose kernel the model then calls
// directly, inlined into expand(): the instantiation a rule set makes of its own search
// (verifier/InlinedSearch.h). Both count, emit and check alike.

#include <array>
#include <cstddef>
#include <cstring>
#include <span>
#include <stdexcept>
#include <type_traits>

#include "verifier/CellBits.h"
#include "verifier/DesignMasks.h"
#include "verifier/Model.h"
#include "verifier/RuleSet.h"
#include "verifier/SiteKernel.h"

namespace cairn::verifier {

template <std::size_t K, class Rule = void>
class StructureModel {
 public:
  static constexpr std::size_t kKeyWords = K;
  using Key = std::array<Word, K>;
  // The width of the bit operations: the key width without protocol state, at most the widest
  // design otherwise.
  static constexpr std::size_t kBits = K < kMaxWords ? K : kMaxWords;
  using Bits = CellBits<kBits>;

  // \pre masks and rules describe the same design and outlive the model;
  //      words(K) >= masks.words() + protocol words (see keyWordsFor()).
  StructureModel(const DesignMasks& masks, const RuleSet& rules)
      : masks_(masks),
        rules_(rules),
        w_(masks.words()),
        protocolBytes_(rules.protocolBytes()),
        all_(masks.all<kBits>()) {
    // A rule set of P alone at the design's own width may be called directly (SiteKernel.h).
    if (protocolBytes_ == 0 && w_ == kBits)
      kernel_ = dynamic_cast<const SiteKernel<kBits>*>(&rules_);
    if constexpr (!std::is_void_v<Rule>) {
      if (kernel_ == nullptr || dynamic_cast<const Rule*>(&rules_) == nullptr)
        throw std::logic_error(
            "StructureModel: the rule set is not the model's own kernel at the design's width");
    }
  }

  // The key width a design of `cells` cells needs under a rule set with `protocolBytes` bytes of
  // protocol state: paddedWordsFor(cells) without protocol state, else the next power of two
  // that holds both parts.
  static std::size_t keyWordsFor(std::size_t cells, std::size_t protocolBytes) {
    const std::size_t w = paddedWordsFor(cells);
    if (protocolBytes == 0) return w;
    std::size_t k = 1;
    while (k < w + (protocolBytes + 7) / 8) k *= 2;
    return k;
  }

  std::size_t structureWords() const { return w_; }
  std::size_t cells() const { return masks_.cells(); }
  std::size_t markerIndex() const { return masks_.markerIndex(); }
  std::size_t protocolBytes() const { return protocolBytes_; }

  Key initial() const {
    Key k{};
    k[masks_.markerIndex() >> 6] |= Word{1} << (masks_.markerIndex() & 63);
    if (protocolBytes_ != 0) rules_.initialProtocol(protocol(k));
    return k;
  }

  Bits structure(const Key& s) const {
    Bits p;
    if constexpr (kBits == K) {
      if (protocolBytes_ == 0) {
        p.w = s;
        return p;
      }
    }
    for (std::size_t i = 0; i < w_; ++i) p.w[i] = s[i];
    return p;
  }

  // The optional site-set part of the model concept (verifier/Model.h): without protocol state
  // a successor is its parent with the site's bit set, nothing else.
  bool successorsBySite() const { return protocolBytes_ == 0; }
  // \pre successorsBySite()
  StateCheck expandSites(const Key& s, Key& sites) const { return expand(s, true, SiteSet{sites}); }

  template <class Emit>
  StateCheck expand(const Key& s, bool successors, Emit&& emit) const {
    const Bits p = structure(s);
    Bits a, blocked;
    bool trapped;
    if (!std::is_void_v<Rule> || kernel_ != nullptr) {
      // One computation of the neighbour masks for the rule, the blocked check (which is
      // DesignMasks::blockedSites(p) written out on them) and the trapped check. P is
      // 4-connected: it grew from the marker by sites of a kernel rule set, which all border P
      // (MaskRuleSet.h; alg1's robots attach beside a block), so the trapped flood runs only
      // when P may enclose a region.
      const Neighbours<kBits> n = masks_.neighbours(p);
      a = kernelSites(p, n);
      blocked = andNot(n.opposite(), p);
      trapped = masks_.anyUnreachableConnected(p, n);
    } else {
      rules_.attachable(view(s), protocol(s), CellSetRef{std::span<Word>(a.w.data(), w_)});
      blocked = masks_.blockedSites(p);
      trapped = masks_.unreachable(p).any();
    }
    StateCheck c;
    c.transitions = static_cast<std::uint32_t>(a.count());
    if (blocked.any()) c.violations |= bitOf(Property::Blocked);
    if (trapped) c.violations |= bitOf(Property::Trapped);
    if (a.none() && p != all_) c.violations |= bitOf(Property::DeadEnd);
    if constexpr (std::is_same_v<std::remove_cvref_t<Emit>, SiteSet>) {
      for (std::size_t i = 0; i < K; ++i) emit.sites[i] = i < kBits ? a.w[i] : 0;
    } else if (successors && protocolBytes_ == 0) {
      // Without protocol state the successor's address is taken by nobody, so it stays in
      // registers through the caller's (inlined) emit instead of being stored and reloaded.
      a.forEach([&](std::size_t site) {
        Key n = s;
        n[site >> 6] |= Word{1} << (site & 63);
        emit(static_cast<const Key&>(n));
      });
    } else if (successors) {
      a.forEach([&](std::size_t site) {
        Key n = s;
        n[site >> 6] |= Word{1} << (site & 63);
        rules_.attach(view(s), protocol(s), site, protocol(n));
        emit(static_cast<const Key&>(n));
      });
    }
    return c;
  }

  template <class F>
  void predecessors(const Key& s, F&& f) const {
    const Bits p = structure(s);
    bool stop = false;
    p.forEach([&](std::size_t c) {
      if (stop || c == masks_.markerIndex()) return;
      Key q{};
      for (std::size_t i = 0; i < w_; ++i) q[i] = s[i];
      q[c >> 6] &= ~(Word{1} << (c & 63));
      stop = f(static_cast<const Key&>(q));
    });
  }

  CellSetView view(const Key& s) const { return {std::span<const Word>(s.data(), w_)}; }
  std::span<const std::uint8_t> protocol(const Key& s) const {
    return {reinterpret_cast<const std::uint8_t*>(s.data() + w_), protocolBytes_};
  }
  std::span<std::uint8_t> protocol(Key& s) const {
    return {reinterpret_cast<std::uint8_t*>(s.data() + w_), protocolBytes_};
  }

 private:
  // \pre kernel_ != nullptr
  Bits kernelSites(const Bits& p, const Neighbours<kBits>& n) const {
    if constexpr (std::is_void_v<Rule>)
      return kernel_->kernelSites(p, n);
    else  // Rule is final: a direct call, inlined; the constructor checked the type
      return static_cast<const Rule&>(rules_).kernelSites(p, n);
  }

  struct SiteSet {  // expand()'s emitter for expandSites(): the sites, not their successors
    Key& sites;
  };

  const DesignMasks& masks_;
  const RuleSet& rules_;
  const SiteKernel<kBits>* kernel_ = nullptr;  // rules_ itself, when it offers one
  std::size_t w_;
  std::size_t protocolBytes_;
  Bits all_;
};

}  // namespace cairn::verifier
