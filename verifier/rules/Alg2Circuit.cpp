// The `alg2` and `alg2-fixed` circuits (verifier/rules/Alg2Circuit.h).

#include "verifier/rules/Alg2Circuit.h"

#include <cstddef>
#include <unordered_map>

#include "verifier/rules/Alg2.h"
#include "verifier/symbolic/SiteEncoding.h"

namespace cairn::verifier {
namespace {

using geometry::Direction;
using geometry::kDirections;
using symbolic::kFalse;
using symbolic::kTrue;
using symbolic::Lit;
using symbolic::negate;

constexpr int di(Direction d) { return static_cast<int>(d); }

struct Face2 {
  Lit b0, b1;
};

// FaceState numbering of verifier/rules/Alg2.h: closed 0, open 1, corner 2, done 3.
constexpr Face2 kClosed{kFalse, kFalse}, kOpen{kTrue, kFalse}, kCorner{kFalse, kTrue},
    kDone{kTrue, kTrue};

class Alg2Encoder {
 public:
  Alg2Encoder(symbolic::SiteEncoding& e, Alg2Variant variant)
      : e_(e), g_(e.aig), fixed_(variant == Alg2Variant::Fixed) {}

  void attachableSites() {
    e_.attachable.assign(e_.design.size(), kFalse);
    for (std::size_t i = 0; i < e_.design.size(); ++i) {
      e_.poll(i);
      if (i != e_.marker) e_.attachable[i] = attachable(i);
    }
  }

  // Alg2Protocol::attach as next-state functions of the face latches.
  void faceTransitions() {
    for (std::size_t q = 0; q < e_.design.size(); ++q)
      for (Direction f : kDirections) {
        if (f == Direction::East) e_.poll(q);
        if (!e_.inDesign(q, f)) continue;
        const Face2 old = faceOf(q, f);
        const Lit locked = g_.orOf(lockReaches(q, f, geometry::leftOf(f)),
                                   lockReaches(q, f, geometry::rightOf(f)));
        Face2 v = mux(g_.andOf(locked, isOpen(old)), kClosed, old);
        Lit corner = kFalse;
        for (Direction side : {geometry::leftOf(f), geometry::rightOf(f)}) {
          if (!e_.inDesign(q, side)) continue;
          const std::size_t b = e_.at(q, side);
          if (!e_.inDesign(b, f)) continue;
          corner = g_.orOf(corner, g_.andOf(e_.block[b], e_.go[e_.at(b, f)]));
        }
        corner = g_.andOf(corner, g_.andOf(e_.block[q], negate(e_.block[e_.at(q, f)])));
        v = mux(corner, kCorner, v);
        v = mux(g_.andOf(e_.block[q], e_.go[e_.at(q, f)]), kDone, v);
        v = mux(e_.go[q], newFace(q, f), v);
        const auto latchOf = [&](Lit l) { return symbolic::varOf(l) - 1 - g_.inputCount(); };
        g_.setNext(latchOf(old.b0), v.b0);
        g_.setNext(latchOf(old.b1), v.b1);
      }
  }

 private:
  Face2 faceOf(std::size_t i, Direction d) const {
    return {e_.face[i][di(d)][0], e_.face[i][di(d)][1]};
  }
  Lit isOpen(Face2 f) { return g_.andOf(f.b0, negate(f.b1)); }
  Lit openOrCorner(Face2 f) { return g_.xorOf(f.b0, f.b1); }
  Face2 mux(Lit s, Face2 t, Face2 e) { return {g_.mux(s, t.b0, e.b0), g_.mux(s, t.b1, e.b1)}; }
  // f(done) = corner, f(open) = open, f(corner) = f(closed) = closed.
  Face2 fOf(Face2 s) { return {g_.andOf(s.b0, negate(s.b1)), g_.andOf(s.b0, s.b1)}; }

  // Every adjacent block's face toward the site is open or corner.
  Lit attachable(std::size_t i) {
    const symbolic::AdjacentTest a = symbolic::adjacentTest(e_, i);
    const Lit physical = symbolic::physicalTest(e_, i, a);
    Lit granted = kTrue;
    for (Direction d : kDirections) {
      if (!e_.inDesign(i, d)) continue;
      const Lit ok = openOrCorner(faceOf(e_.at(i, d), geometry::opposite(d)));
      granted = g_.andOf(granted, g_.orOf(negate(e_.block[e_.at(i, d)]), ok));
    }
    return g_.andOf(physical, granted);
  }

  // The face d of a block newly attached at `site` (Alg2Protocol::newFace).
  Face2 newFace(std::size_t site, Direction d) {
    Face2 v = kOpen;
    // The first of left, right with a block wins: build from the last.
    for (Direction x : {geometry::rightOf(d), geometry::leftOf(d)}) {
      if (!e_.inDesign(site, x)) continue;
      const std::size_t behind = e_.at(site, x);
      const Face2 copied = fixed_ && !e_.inDesign(behind, d) ? kOpen : fOf(faceOf(behind, d));
      v = mux(e_.block[behind], copied, v);
    }
    return mux(e_.blockAt(site, d), kDone, v);
  }

  // Whether the row lock started by a request at face `f` reaches q walking along `along`
  // (Alg2Protocol::attach, step 1).
  Lit lockReaches(std::size_t q, Direction f, Direction along) {
    const std::size_t key = (q * 4 + di(f)) * 4 + di(along);
    if (auto it = lock_.find(key); it != lock_.end()) return it->second;
    Lit r = kFalse;
    const Direction back = geometry::opposite(along);
    if (e_.inDesign(q, f) && e_.inDesign(q, back)) {
      const std::size_t prev = e_.at(q, back);
      Lit start = kFalse;
      if (e_.inDesign(prev, f))
        start = g_.andOf(e_.block[prev], g_.andOf(isOpen(faceOf(prev, f)), e_.go[e_.at(prev, f)]));
      r = g_.andOf(e_.block[q], g_.orOf(start, lockReaches(prev, f, along)));
    }
    return lock_[key] = r;
  }

  symbolic::SiteEncoding& e_;
  symbolic::Aig& g_;
  bool fixed_;
  std::unordered_map<std::size_t, Lit> lock_;
};

}  // namespace

void encodeAlg2Attachable(symbolic::SiteEncoding& e) {
  Alg2Encoder(e, Alg2Variant::Literal).attachableSites();
}

void encodeAlg2LiteralFaces(symbolic::SiteEncoding& e) {
  Alg2Encoder(e, Alg2Variant::Literal).faceTransitions();
}

void encodeAlg2FixedFaces(symbolic::SiteEncoding& e) {
  Alg2Encoder(e, Alg2Variant::Fixed).faceTransitions();
}

}  // namespace cairn::verifier
