#pragma once
// The structure model (verifier/StructureModel.h) reduced by a group of the design's symmetries
// (verifier/DesignSymmetry.h): a model for the layered search whose states are canonical
// representatives, one per orbit. Every successor is replaced by the least key (in the engine's
// word-by-word order) among its images under the group; predecessor projections likewise. Since
// the rule set is invariant under the group and the group maps the design onto itself, a state's
// successors, its violations and its number of attachable sites are those of every member of its
// orbit, moved by the symmetry; so the layers are the orbits of the unreduced layers, the first
// violating layer is the same, and counting each canonical state with the size of its orbit
// (StateCheck::orbit, structureOrbit()) gives the unreduced counts exactly.
//
// Canonical keys: for keys with protocol state, the projection is canonicalised first, and only
// the symmetries that reach the least projection have their protocol state mapped and compared;
// so a canonical key's projection is the canonical projection, and predecessors() can name
// projections alone. Cell sets of one word are permuted with byte tables (eight lookups per
// symmetry), wider ones bit by bit. Without protocol state, expand() permutes each state once per
// symmetry and derives its successors' images from those (one bit more each).

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "verifier/DesignSymmetry.h"
#include "verifier/StructureModel.h"

namespace cairn::verifier {

template <std::size_t K>
class SymmetricModel {
 public:
  using Base = StructureModel<K>;
  static constexpr std::size_t kKeyWords = K;
  using Key = typename Base::Key;

  // \pre as StructureModel's; symmetry was computed for this design, and rules is invariant under
  //      it and maps its protocol state (symmetryFor()); all three outlive the model.
  SymmetricModel(const DesignMasks& masks, const RuleSet& rules, const DesignSymmetry& symmetry)
      : base_(masks, rules), rules_(rules), symmetry_(symmetry), w_(masks.words()) {
    if (w_ == 1) {
      tables_.resize(symmetry.order());
      for (std::size_t g = 0; g < symmetry.order(); ++g) {
        const auto& image = symmetry.cellImage[g];
        for (std::size_t byte = 0; byte < 8; ++byte)
          for (unsigned v = 0; v < 256; ++v) {
            Word out = 0;
            for (unsigned b = 0; b < 8; ++b) {
              const std::size_t cell = 8 * byte + b;
              if ((v >> b & 1u) && cell < image.size()) out |= Word{1} << image[cell];
            }
            tables_[g][byte][v] = out;
          }
      }
    }
    const Key init = base_.initial();
    if (!keyEqual(canonical(init).first, init))
      throw std::logic_error("cairn internal error: the initial state is not canonical");
  }

  std::size_t structureWords() const { return w_; }
  const Base& base() const { return base_; }

  Key initial() const { return base_.initial(); }

  template <class Emit>
  StateCheck expand(const Key& s, bool successors, Emit&& emit) const {
    if (base_.protocolBytes() != 0) {
      StateCheck c = base_.expand(s, successors, [&](const Key& n) {
        const Key k = canonical(n).first;
        emit(static_cast<const Key&>(k));
      });
      c.orbit = static_cast<std::uint32_t>(symmetry_.order() / stabilizerSize(s, false));
      return c;
    }
    // Without protocol state a successor is s plus one cell, so its image under g is g(s) plus
    // that cell's image: the images of s are computed once, and each successor costs one OR
    // and one comparison per symmetry.
    std::array<Key, 8> images;
    std::size_t fixed = 1;
    for (std::size_t g = 1; g < symmetry_.order(); ++g) {
      images[g] = Key{};
      imageStructure(g, s, images[g]);
      if (keyEqual(images[g], s)) ++fixed;
    }
    StateCheck c = base_.expand(s, successors, [&](const Key& n) {
      std::size_t site = 0;
      for (std::size_t i = 0; i < w_; ++i)
        if (const Word d = n[i] ^ s[i]; d != 0) {
          site = i * 64 + static_cast<std::size_t>(std::countr_zero(d));
          break;
        }
      Key best = n;
      for (std::size_t g = 1; g < symmetry_.order(); ++g) {
        Key t = images[g];
        const std::uint32_t j = symmetry_.cellImage[g][site];
        t[j >> 6] |= Word{1} << (j & 63);
        if (keyLess(t, best)) best = t;
      }
      emit(static_cast<const Key&>(best));
    });
    c.orbit = static_cast<std::uint32_t>(symmetry_.order() / fixed);
    return c;
  }

  template <class F>
  void predecessors(const Key& s, F&& f) const {
    base_.predecessors(s, [&](const Key& q) {
      const Key c = canonicalStructure(q);
      return f(static_cast<const Key&>(c));
    });
  }

  std::uint64_t structureOrbit(const Key& s) const {
    return symmetry_.order() / stabilizerSize(s, true);
  }

  // The image of `k` under group element g: P moved cell by cell, the protocol state mapped.
  Key image(std::size_t g, const Key& k) const {
    Key out{};
    imageStructure(g, k, out);
    if (base_.protocolBytes() != 0)
      rules_.mapProtocol(symmetry_.group[g], symmetry_.cellImage[g], base_.protocol(k),
                         base_.protocol(out));
    return out;
  }

  // The canonical representative of k's orbit and a group element g with image(g, k) == it.
  std::pair<Key, std::size_t> canonical(const Key& k) const {
    Key best = k;
    std::size_t bestG = 0;
    Key t{};
    for (std::size_t g = 1; g < symmetry_.order(); ++g) {
      t = Key{};
      imageStructure(g, k, t);
      const int cmp = compareStructure(t, best);
      if (cmp > 0) continue;
      if (base_.protocolBytes() != 0) {
        rules_.mapProtocol(symmetry_.group[g], symmetry_.cellImage[g], base_.protocol(k),
                           base_.protocol(t));
        if (cmp == 0 && !keyLess(t, best)) continue;
      } else if (cmp == 0) {
        continue;
      }
      best = t;
      bestG = g;
    }
    return {best, bestG};
  }

  static bool keyEqual(const Key& a, const Key& b) {
    for (std::size_t i = 0; i < K; ++i)
      if (a[i] != b[i]) return false;
    return true;
  }

 private:
  static bool keyLess(const Key& a, const Key& b) {
    for (std::size_t i = 0; i + 1 < K; ++i)
      if (a[i] != b[i]) return a[i] < b[i];
    return a[K - 1] < b[K - 1];
  }
  int compareStructure(const Key& a, const Key& b) const {
    for (std::size_t i = 0; i < w_; ++i)
      if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
    return 0;
  }

  // Writes g(P) into the first w_ words of out. \pre those words are zero
  void imageStructure(std::size_t g, const Key& k, Key& out) const {
    if (w_ == 1) {
      const auto& t = tables_[g];
      const Word p = k[0];
      out[0] = t[0][p & 0xff] | t[1][(p >> 8) & 0xff] | t[2][(p >> 16) & 0xff] |
               t[3][(p >> 24) & 0xff] | t[4][(p >> 32) & 0xff] | t[5][(p >> 40) & 0xff] |
               t[6][(p >> 48) & 0xff] | t[7][(p >> 56) & 0xff];
      return;
    }
    const auto& image = symmetry_.cellImage[g];
    for (std::size_t i = 0; i < w_; ++i)
      for (Word v = k[i]; v != 0; v &= v - 1) {
        const std::uint32_t j = image[i * 64 + static_cast<std::size_t>(std::countr_zero(v))];
        out[j >> 6] |= Word{1} << (j & 63);
      }
  }

  Key canonicalStructure(const Key& q) const {
    Key best{};
    for (std::size_t i = 0; i < w_; ++i) best[i] = q[i];
    Key t{};
    for (std::size_t g = 1; g < symmetry_.order(); ++g) {
      t = Key{};
      imageStructure(g, q, t);
      if (compareStructure(t, best) < 0) best = t;
    }
    return best;
  }

  // The group elements fixing s (its projection alone when `structureOnly`).
  std::size_t stabilizerSize(const Key& s, bool structureOnly) const {
    std::size_t n = 1;
    Key t{};
    for (std::size_t g = 1; g < symmetry_.order(); ++g) {
      t = Key{};
      imageStructure(g, s, t);
      if (compareStructure(t, s) != 0) continue;
      if (!structureOnly && base_.protocolBytes() != 0) {
        rules_.mapProtocol(symmetry_.group[g], symmetry_.cellImage[g], base_.protocol(s),
                           base_.protocol(t));
        if (!keyEqual(t, s)) continue;
      }
      ++n;
    }
    return n;
  }

  Base base_;
  const RuleSet& rules_;
  const DesignSymmetry& symmetry_;
  std::size_t w_;
  std::vector<std::array<std::array<Word, 256>, 8>> tables_;  // per element, one-word sets only
};

}  // namespace cairn::verifier
