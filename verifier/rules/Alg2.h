#pragma once
// The `alg2` rule set (SPEC §3, "alg2, read literally"): the communicating-block protocol of the
// paper's Section IV-D, with the blocks' face states as protocol state.
//
// Protocol state: one byte per design cell, two bits per face (bits 2d..2d+1 for Direction d, in
// the order east, north, west, south). Cells not in P hold 0, so two states with the same P and
// the same faces of P's blocks compare equal byte for byte.
//
// The rules, per SPEC with the choices written down here and in docs/rules-alg1-alg2.md:
// - marker: each face `open`, or `closed` where the site beyond is not a design cell;
// - a site c of S \ P is attachable when it is adjacent to P, not blocked (blocks on two opposite
//   sides), and every adjacent block's face toward c is `open` or `corner` (the robot asks all);
// - the asking block: the robot asks every adjacent block, so every adjacent block whose face
//   toward c is `open` grants an attachment through an open face and sends the row lock along its
//   own line (both directions, perpendicular to that face): while the next cell is a block and the
//   site beyond its face on that side is a design cell, an `open` face there becomes `closed`
//   (other states are left alone and the message travels on);
// - then, with c attached: each adjacent block's face toward c becomes `done`; each of that
//   block's two side neighbours along its line, if a block whose site on that side is a design
//   site still empty, sets that face to `corner` (whatever it was);
// - the new block's faces: toward a block `done`; toward a design-empty site `closed`; a face next
//   to a `done` face takes f of the same face of the block behind that `done` face (f(done) =
//   corner, f(open) = open, f(corner) = f(closed) = closed), whatever that block's face borders;
//   the remaining face `open`. (Two `done` faces next to one face would be opposite each other,
//   which a non-blocked site cannot have, so the choice is unique.)
//
// Alg2Variant::Fixed is `alg2-fixed` (verifier/rules/Alg2Fixed.h): the same protocol, except that
// a face next to a `done` face whose block behind has its same face toward a design-empty site
// starts `open` instead of f(closed) = closed (argued in docs/rules-alg1-alg2.md).

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "verifier/RuleSet.h"

namespace cairn::verifier {

enum class FaceState : std::uint8_t { Closed = 0, Open = 1, Corner = 2, Done = 3 };

std::string_view toString(FaceState s);

// The state of face `d` of the block at design index `cell`. \pre cell < protocol.size()
inline FaceState faceState(std::span<const std::uint8_t> protocol, std::size_t cell,
                           geometry::Direction d) {
  return static_cast<FaceState>((protocol[cell] >> (2 * static_cast<int>(d))) & 3u);
}

enum class Alg2Variant { Literal, Fixed };

RuleSetInfo alg2RuleSet();

// Builds either variant for a design (what alg2RuleSet().make and alg2FixedRuleSet().make call).
std::unique_ptr<RuleSet> makeAlg2(const geometry::ShapeMap& design, Alg2Variant variant);

// The blocks a row-lock message from `asker` travels through when a robot asks to attach at its
// `face` (the walk of attach()'s step 1): from `asker` along its line in both directions
// (perpendicular to `face`), while the next cell is a block of P and the site beyond its `face` is
// a design cell. `asker` first, then the blocks on its left side (leftOf(face)) nearest first,
// then those on its right side. Each hop between consecutive blocks is one inter-block message.
// (Added for the multi-robot simulator, which counts the messages and detects two requests
// locking the same run.) \pre asker is a block of P
std::vector<std::size_t> rowLockPath(const geometry::ShapeMap& design, CellSetView p,
                                     std::size_t asker, geometry::Direction face);

}  // namespace cairn::verifier
