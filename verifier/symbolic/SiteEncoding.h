#pragma once
// What a rule set's circuit encoder (RuleSetInfo::encodeAttachable and encodeFaces, verifier/
// RuleSet.h) is given and what it returns: the design, the variant, the Aig being built and each
// design cell's block literal; encodeAttachable fills `attachable` with one literal per design
// cell. Circuit.cpp builds everything else (the site choice, the cells' next-state functions,
// dead end, blocked, trapped) and, for a rule set with encodeFaces, declares the face latches.
//
// Contract of encodeAttachable. attachable[i] must hold in every state where the rule set lists
// cell i (an over-approximation is allowed, and the encoder then sets `overApproximate`: the
// circuit has more behaviours than the rule set, so an invariant of the circuit covers the rule
// set's reachable states, but a counterexample must replay before it is reported; see
// Circuit.h). It must be false for the marker and for cells holding a block. The encoder may only
// add and gates (the inputs and latches are declared before it runs), and throws
// std::invalid_argument when the design or variant cannot be encoded soundly (the message says
// why).
//
// Contract of encodeFaces (after encodeAttachable, with `go` set). The circuit has
// declared two latches per face toward a design cell, in alg2's layout (verifier/rules/Alg2.h:
// FaceState's numbering, bit 0 and bit 1), all starting 0 except the marker's, which start 01
// (open). The encoder sets every one of those latches' next-state function (Aig::setNext) and
// otherwise only adds and gates.

#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/symbolic/Aig.h"

namespace cairn::verifier::symbolic {

class Deadline;  // verifier/symbolic/Cnf.h

struct SiteEncoding {
  const geometry::ShapeMap& design;
  std::string_view variant;  // as RuleSetInfo::make takes it ("" for the default)
  Aig& aig;
  std::span<const Lit> block;        // per design cell; kTrue for the marker
  Deadline* budget = nullptr;        // polled every few hundred cells when set
  std::vector<Lit> attachable = {};  // the result, per design cell
  bool overApproximate = false;      // the result: attachable over-approximates the rule set
  // The result: invariant checks keep the definitions' full equivalences (Circuit::
  // fullDefinitions), for an encoding whose solver they cost less than the polarity halves.
  bool fullDefinitions = false;
  // The request: a coarser over-approximation is welcome where it is cheaper to solve (more
  // attachable sites in some states, never fewer than the default encoding allows). The result:
  // `coarser`, set by an encoder that took the offer.
  bool coarse = false;
  bool coarser = false;
  // The design index of each cell's neighbour per Direction (east, north, west, south), -1 where
  // that neighbour is not a design cell.
  std::span<const std::array<int, 4>> neighbours = {};
  std::size_t marker = 0;  // the marker's design index
  // For a rule set with encodeFaces, both of its encoders see face[cell][direction] = the two face
  // latches (kFalse for faces without); encodeFaces also go[cell] = this step attaches at cell
  // (the site chosen and attachable).
  std::span<const std::array<std::array<Lit, 2>, 4>> face = {};
  std::span<const Lit> go = {};

  bool inDesign(std::size_t i, geometry::Direction d) const {
    return neighbours[i][static_cast<int>(d)] >= 0;
  }
  // \pre inDesign(i, d)
  std::size_t at(std::size_t i, geometry::Direction d) const {
    return static_cast<std::size_t>(neighbours[i][static_cast<int>(d)]);
  }
  Lit blockAt(std::size_t i, geometry::Direction d) const {
    return inDesign(i, d) ? block[at(i, d)] : kFalse;
  }
  // Polls the budget every 256 steps of a loop over cells (a few thousand gates).
  void poll(std::size_t step) const;
};

// SPEC §3's two local tests at a cell other than the marker, which several rule sets start from.
// `adjacent`: empty and next to a block; `physical` adds: not between blocks on opposite sides.
struct AdjacentTest {
  Lit adjacent, horizontal, vertical;  // horizontal: a block east or west; vertical: north, south
};
AdjacentTest adjacentTest(SiteEncoding& e, std::size_t i);
Lit physicalTest(SiteEncoding& e, std::size_t i, const AdjacentTest& a);

}  // namespace cairn::verifier::symbolic
