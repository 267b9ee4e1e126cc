// The `alg1` circuit (verifier/rules/Alg1Circuit.h).
//
// Alg 1's attachment test at a pose q with flag f (verifier/Alg1Step.h) is local:
//   A(q, f) = site(q) ∈ S ∧ (ahead(q) holds a block ∨ (f ∧ endOfRow(q))),
//   endOfRow(q) = the next move rounds an outer corner ∨ ahead(q) ∉ S.
// What is not local is the flag: a robot stands at q with the flag set only when some robot
// walked to q from a pose that set it without attaching in between, and the walk runs along the
// whole contour. The exact 1B/1C set is {q : A(q, false)} ∪ {q : A(q, true) ∧ flag(q)} over the
// poses of the outer contour, where flag(q) says a robot can stand at q with the flag set.
//
// The encoding replaces flag(q) by a bounded look back. With p the pose before q (the inverse of
// the perimeter step, which is local: it depends on the two cells behind q), a robot stands at q
// with the flag set only when it stood at p and did not attach there, and either the flag was
// already set at p or p set it:
//   flag(q) ⇒ (¬A(p, true) ∧ flag(p)) ∨ (¬A(p, false) ∧ endOfRow(p)).
// Unrolled back along walls (straight steps, which move one way and so end, at the latest beyond
// the design's box, where the unrolling stops) and round at most kAlg1FlagCorners corners, with
// flag taken as true where it stops, this is implied by the exact flag. The walk back usually
// stops earlier by itself: at a corner on a design site a robot attaches or sets the flag,
// whatever it carried, so there the value is exact. So attachable(c) = c empty ∧ ∃ heading h with a
// block on the left of (c, h): A((c,h), false) ∨ (A((c,h), true) ∧ flag_k(c,h)) holds at every site
// where some alg1 robot attaches, for 1B and 1C (any start pose) and for 1A (its start pose is one
// of 1B's when it lies on the outer contour, and otherwise it attaches nowhere). It also admits
// poses on the contours of enclosed empty regions, which only adds behaviours. So the circuit
// over-approximates alg1: an invariant of the circuit that excludes blocked and trapped holds in
// alg1's reachable states.
//
// Dead ends need the converse direction, which holds without the circuit: in a state with no
// trapped site where some empty design site borders P (where none does, no site passes the
// circuit's test either, so its dead end is alg1's), that site lies in the unbounded empty
// region and is on the outer contour; a robot walking that contour with its flag
// set attaches at the end of the first stretch of design-site poses it meets, and it meets one
// within a round (docs/rules-alg1-alg2.md, "When does a robot circle forever?"). So every alg1
// state that is neither trapped nor complete has a successor, for 1B and 1C, and for 1A when its
// start site is outside every partial structure; 1A designs where it is not are refused.

#include "verifier/rules/Alg1Circuit.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "geometry/Perimeter.h"
#include "verifier/rules/Alg1.h"
#include "verifier/symbolic/Cnf.h"
#include "verifier/symbolic/SiteEncoding.h"

namespace cairn::verifier {

namespace {
using geometry::Cell;
using geometry::Direction;
using geometry::Pose;
using symbolic::kFalse;
using symbolic::kTrue;
using symbolic::Lit;
using symbolic::negate;

class Encoder {
 public:
  Encoder(symbolic::SiteEncoding& e, std::size_t corners) : e_(e), g_(e.aig), corners_(corners) {
    const geometry::Box b = e.design.bounds();
    near_ = {b.minX - 2, b.minY - 2, b.maxX + 2, b.maxY + 2};
  }

  void run() {
    const std::size_t n = e_.design.size();
    e_.attachable.assign(n, kFalse);
    for (std::size_t i = 0; i < n; ++i) {
      if (e_.budget != nullptr && (i & 0xff) == 0) e_.budget->poll();
      if (e_.block[i] == kTrue) continue;  // the marker
      const Cell c = e_.design.cells()[i];
      Lit any = kFalse;
      for (Direction h : geometry::kDirections) {
        const Pose q{c, h};
        const Lit here = g_.orOf(attach(q, false), g_.andOf(attach(q, true), flag(q, corners_)));
        any = g_.orOf(any, g_.andOf(occupied(geometry::leftCell(q)), here));
      }
      e_.attachable[i] = g_.andOf(negate(e_.block[i]), any);
    }
  }

 private:
  Lit occupied(Cell c) const {
    const int i = e_.design.indexOf(c);
    return i < 0 ? kFalse : e_.block[static_cast<std::size_t>(i)];
  }
  bool inDesign(Cell c) const { return e_.design.indexOf(c) >= 0; }

  // \pre (in the states where the value is used) q is a perimeter pose.
  Lit endOfRow(Pose q) {
    const Cell ahead = geometry::aheadCell(q);
    if (!inDesign(ahead)) return kTrue;
    const Lit aheadLeft = occupied(geometry::neighbour(ahead, geometry::leftOf(q.heading)));
    return g_.andOf(negate(occupied(ahead)), negate(aheadLeft));
  }
  Lit attach(Pose q, bool flagSet) {
    if (!inDesign(q.site)) return kFalse;
    const Lit turn = occupied(geometry::aheadCell(q));
    return flagSet ? g_.orOf(turn, endOfRow(q)) : turn;
  }

  // Implied by "a robot can stand at q with seen-row-start set", following the walk back
  // along walls as far as they go and round at most `turns` more corners. The walk back ends at
  // the first corner on a design site (a robot there attaches or sets the flag, whatever it
  // carried), so the cut is rarely reached; poses beyond the design's box (by 2) are cut too.
  // \pre (where used) q is a perimeter pose; then so is each predecessor chosen.
  Lit flag(Pose q, std::size_t turns) {
    if (!near_.contains(q.site)) return kTrue;
    // Exact key: coordinates within ±2^23 (designs are far smaller), 2 bits of heading, the
    // turns below 2^14.
    const std::uint64_t key = (static_cast<std::uint64_t>(q.site.x + (1 << 23)) << 40) |
                              (static_cast<std::uint64_t>(q.site.y + (1 << 23)) << 16) |
                              (static_cast<std::uint64_t>(q.heading) << 14) | turns;
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    // The pose before q (the perimeter step is a bijection; its inverse looks behind q).
    const Direction h = q.heading, left = geometry::leftOf(h);
    const Cell back = geometry::neighbour(q.site, geometry::opposite(h));
    const Cell backLeft = geometry::neighbour(back, left);
    const Pose turned{q.site, left};                     // it turned right at q's site
    const Pose straight{back, h};                        // it walked along a wall
    const Pose rounded{backLeft, geometry::rightOf(h)};  // it rounded an outer corner
    const Lit v = g_.mux(occupied(back), turns == 0 ? kTrue : through(turned, turns - 1),
                         g_.mux(occupied(backLeft), through(straight, turns),
                                turns == 0 ? kTrue : through(rounded, turns - 1)));
    memo_.emplace(key, v);
    return v;
  }
  // A robot leaves p, not attaching there, with the flag set.
  Lit through(Pose p, std::size_t depth) {
    return g_.orOf(g_.andOf(negate(attach(p, true)), flag(p, depth)),
                   g_.andOf(negate(attach(p, false)), endOfRow(p)));
  }

  symbolic::SiteEncoding& e_;
  symbolic::Aig& g_;
  std::size_t corners_;
  geometry::Box near_;
  std::unordered_map<std::uint64_t, Lit> memo_;
};

}  // namespace

std::string alg1CircuitObstacle(const geometry::ShapeMap& design, std::string_view variant) {
  if (variant != "1A" || !design.markerEdge()) return "";
  const Cell site = geometry::neighbour({0, 0}, *design.markerEdge());
  if (alg1StartOutsideEveryStructure(design, site)) return "";
  return "alg1 variant 1A has no circuit for this design: the start site " +
         geometry::toString(site) +
         " lies in a hole of the design, so some partial structures enclose it and the robot "
         "cannot reach its start there, which the circuit's local tests do not see; use "
         "--engine explicit";
}

void encodeAlg1Attachable(symbolic::SiteEncoding& e) {
  // The variant's own checks (1A needs an outward marker-edge), with make()'s messages.
  (void)alg1RuleSet().make(e.design, e.variant);
  if (const std::string why = alg1CircuitObstacle(e.design, e.variant); !why.empty())
    throw std::invalid_argument(why);
  // A coarse circuit looks back round fewer corners (Alg1Circuit.h): flag(q, k) is implied by
  // flag(q, k + 1), as each cut is "true" and every gate above a cut is monotone in it.
  e.coarser = e.coarse && kAlg1CoarseFlagCorners < kAlg1FlagCorners;
  Encoder(e, e.coarser ? kAlg1CoarseFlagCorners : kAlg1FlagCorners).run();
  e.overApproximate = true;  // the bounded look back at the flag (above)
  // The perimeter walk's long chains of definitions cost the checker's solver more in halves
  // than whole (the 40 x 40 square's 1C certificate: 106 s of CPU with the halves, 82 s
  // without; bench/RESULTS.md), where under `row` the halves save a few per cent.
  e.fullDefinitions = true;
}

}  // namespace cairn::verifier
