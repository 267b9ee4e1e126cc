#pragma once
// The contract between an attachment rule set (SPEC §3) and the explorer. One rule set per file
// (verifier/rules/<Name>.{h,cpp}, each exposing `RuleSetInfo <name>RuleSet()`), listed by name in
// verifier/rules/RuleSets.cpp; adding one touches that list, never the explorer. Everything else
// about a rule set travels in its RuleSetInfo, so no caller compares its name: its variants and
// their properties, its symmetry group, its circuit encoding (verifier/symbolic/SiteEncoding.h)
// and its Promela guard (verifier/PromelaGuards.h). A rule set defined outside verifier/ (the
// tests' own) joins with addTestRuleSet.
//
// A rule set answers, for a reachable state, which design sites may take the next block. Most rule
// sets are functions of the partial structure P alone. Some (alg2: the blocks' face states) carry
// protocol state that depends on the order of attachment; they declare its size in bytes and
// update it on every attachment. The explorer stores (P, protocol state) per state and treats two
// states as equal when both parts are equal.
//
// Thread safety: a RuleSet is immutable after construction; attachable() and attach() are called
// concurrently from several explorer threads and must not mutate shared data.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/SquareSymmetry.h"
#include "verifier/PartialStructure.h"

namespace cairn::verifier {

namespace symbolic {
struct SiteEncoding;  // verifier/symbolic/SiteEncoding.h
}

class RuleSet {
 public:
  virtual ~RuleSet() = default;

  // Bytes of protocol state beyond P; 0 for rule sets that depend on P only.
  virtual std::size_t protocolBytes() const { return 0; }

  // The protocol state of the marker-only structure. \pre out.size() == protocolBytes()
  virtual void initialProtocol(std::span<std::uint8_t> out) const { (void)out; }

  // Writes into `out` the set of sites of S \ P where a block may be attached next.
  // \pre every returned site is adjacent to P (SPEC §3: every rule set requires it).
  // \pre out has as many words as p. The explorer passes paddedWordsFor(cells) words
  // (verifier/DesignMasks.h: 1, 2, 4 or 8); bits at and beyond the cell count are zero in p and
  // must be left zero in out.
  virtual void attachable(CellSetView p, std::span<const std::uint8_t> protocol,
                          CellSetRef out) const = 0;

  // Why no block may be attached at `site` (for `cairn replay`): one sentence naming the cells
  // involved, marker-relative, e.g. "blocked: (1, 0) and (-1, 0) hold blocks on opposite sides".
  // Called only for sites of S \ P that attachable() does not list. The default says nothing
  // (""); replay then reports the refusal without a reason beyond adjacency.
  virtual std::string refusal(CellSetView p, std::span<const std::uint8_t> protocol,
                              std::size_t site) const {
    (void)p, (void)protocol, (void)site;
    return {};
  }

  // Updates the protocol state for attaching at `site` (P is given before the attachment).
  // Rule sets without protocol state need not override it.
  virtual void attach(CellSetView p, std::span<const std::uint8_t> protocol, std::size_t site,
                      std::span<std::uint8_t> next) const {
    (void)p, (void)protocol, (void)site, (void)next;
  }

  // Symmetry reduction (verifier/DesignSymmetry.h) maps a state (P, protocol) to (g(P),
  // g(protocol)) for a symmetry g of the design about the marker. Rule sets without protocol
  // state need nothing; one with protocol state says whether it can map it, and maps it:
  // `cellImage[i]` is the design index of g(cell i), `out` receives the protocol state of g(P)
  // (every byte written). \pre mapsProtocol(); out.size() == in.size() == protocolBytes()
  virtual bool mapsProtocol() const { return protocolBytes() == 0; }
  virtual void mapProtocol(geometry::Symmetry g, std::span<const std::uint32_t> cellImage,
                           std::span<const std::uint8_t> in, std::span<std::uint8_t> out) const {
    (void)g, (void)cellImage, (void)in, (void)out;
  }
};

// One variant of a rule set (RuleSetInfo::variants), with the properties callers ask about, so
// that no caller compares variant names.
struct RuleSetVariant {
  std::string name;  // as --variant and "rules:variant" spell it, e.g. "1A"
  // The variant reads the marker's distinct edge (SPEC §2 `marker-edge`): a sweep tries every
  // free face of the marker as that edge, and symmetry reduction on one design does not apply
  // (no symmetry but the identity fixes the edge).
  bool needsMarkerEdge = false;

  friend bool operator==(const RuleSetVariant& v, std::string_view name) { return v.name == name; }
};

// The symmetries of the square, for RuleSetInfo::symmetries: the identity alone, the four
// rotations, all eight. Identity first, then in Symmetry index order.
std::vector<geometry::Symmetry> identitySymmetry();
std::vector<geometry::Symmetry> rotationSymmetries();
std::vector<geometry::Symmetry> allSymmetries();

// Writes the Promela guard of one design cell (verifier/PromelaGuards.h).
class PromelaGuards;

// What `cairn rules` lists and how a rule set is built for a design.
struct RuleSetInfo {
  std::string name;         // e.g. "row"
  std::string description;  // one line
  std::string source;       // where in the paper, e.g. "Section IV, Fig. 2A"
  // Builds the rule set for a design. `variant` is one of `variants` by name, or "" for the
  // default, and ignored by rule sets without variants. Throws std::invalid_argument when the
  // design cannot be used with this rule set (e.g. 1A without marker-edge); the CLI reports it.
  std::unique_ptr<RuleSet> (*make)(const geometry::ShapeMap& design, std::string_view variant);
  // The variants `make` takes (alg1: 1A, 1B, 1C); empty when it takes none.
  std::vector<RuleSetVariant> variants = {};
  // The variant `make` builds when given none (alg1: "1B"); what reports name as in force.
  std::string defaultVariant = {};
  // A known-unsafe reference rule set (SPEC §4.2: physical, adjacent, the literal alg2): kept to
  // show what the paper's rules add, expected to have counterexamples on most designs. Reports
  // show it as a baseline, do not count its counterexamples as failures and never plan under it.
  bool baseline = false;
  // The rule set's circuit encoding (verifier/symbolic/SiteEncoding.h), nullptr for a rule set
  // without one. `encodeAttachable` gives each cell's attachable literal; a rule set with protocol
  // state in the circuit also gives `encodeFaces`, the next-state functions of the face latches
  // that the circuit then declares (two per face toward a design cell, as alg2 stores them).
  void (*encodeAttachable)(symbolic::SiteEncoding&) = nullptr;
  void (*encodeFaces)(symbolic::SiteEncoding&) = nullptr;
  // Why encodeAttachable refuses `design` under `variant` ("" when it takes it), known without
  // building the circuit, so that `--engine auto` searches such a design explicitly instead of
  // failing; nullptr: it refuses no design.
  std::string (*circuitObstacle)(const geometry::ShapeMap& design, std::string_view variant) =
      nullptr;
  // Gates per design cell the encoding builds at least (what the symbolic engines' memory
  // estimate reads before building it).
  unsigned circuitGatesPerCell = 11;
  // The rule set's Promela guard for design cell `cell` (verifier/PromelaExport.h), nullptr for a
  // rule set the Promela export does not encode.
  std::string (*promelaAttachable)(const PromelaGuards&, int cell) = nullptr;
  // The symmetries of the square under which the rule set is invariant (verifier/
  // DesignSymmetry.h: what it may reduce by), identity first. Each rule set states its own; the
  // default, the identity alone, is what a chiral or unexamined rule set must have. Variants
  // share the group (a marker-edge variant is refused where the edge would have to stay put).
  std::vector<geometry::Symmetry> symmetries = identitySymmetry();

  // The variant called `name` ("" is the default), nullptr when there is none.
  const RuleSetVariant* findVariant(std::string_view name) const;
  std::vector<std::string> variantNames() const;
};

// "a", "a or b", "a, b or c": a list of alternatives in a message.
std::string alternatives(const std::vector<std::string>& names);
std::string alternatives(const std::vector<RuleSetVariant>& variants);
// The rule sets that take variants, as alternatives: "alg1".
std::string ruleSetsWithVariants();

// All built-in rule sets, in the order `cairn rules` prints them.
const std::vector<RuleSetInfo>& ruleSets();
// nullptr when unknown.
const RuleSetInfo* findRuleSet(std::string_view name);
// Adds a rule set that the built-ins do not list, for tests (a test-only rule set and its own
// files). findRuleSet, ruleSetNamed and the circuit and Promela look-ups find it; ruleSets() and
// `cairn rules` do not. Returns a reference that stays valid. Call it before any search starts
// (it is not synchronised with look-ups).
const RuleSetInfo& addTestRuleSet(RuleSetInfo info);
// The built-ins and then the test rule sets.
std::vector<const RuleSetInfo*> allRuleSets();
// The rule set called `name`. Throws std::invalid_argument("unknown rule set 'x'; the rule sets
// are: adjacent, physical, ...") otherwise.
const RuleSetInfo& ruleSetNamed(std::string_view name);

}  // namespace cairn::verifier
