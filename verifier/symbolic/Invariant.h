#pragma once
// A candidate or proved invariant over the cells of a design, and its certificate file.
//
// The invariant is a conjunction of clauses over terms; a term is a cell ("holds a block") or a
// defined name, possibly negated. A definition is the disjunction or the conjunction of earlier
// terms. Definitions are not assumptions: they are functions of the state, encoded as exact
// equivalences, so an invariant with definitions states no more than its clauses with every
// name expanded. They keep the interval templates linear in a run's length (see Induction.h).
//
// Certificate format (text, one item a line, `#` starts a comment line):
//
//   cairn-certificate 1
//   design <16 hex digits: FNV-1a 64 of the cells, row-major, as "x,y;">
//   rules <rule set>
//   cells <number of design cells>
//   def <name> or|and <term> <term> ...
//   clause <term> <term> ...
//
// A term is a marker-relative cell "x,y", a face bit "x,y:DIR:B" (DIR east, north, west or
// south, B 0 or 1: bit B of that face's state, closed 00, open 01, corner 10, done 11 as bit 1
// bit 0; only alg2 and alg2-fixed have face states) or a name defined above, each optionally
// prefixed by "-" (negation). Names are [A-Za-z_][A-Za-z0-9_]*; every definition precedes its first use.
// `cairn check-certificate` checks, with CaDiCaL alone, that the marker-only state satisfies
// every clause, that one step of the rule set's circuit from any state satisfying all clauses
// satisfies each clause again, and that no state satisfying all clauses is bad (dead end,
// blocked or trapped; verifier/symbolic/Circuit.h).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Cnf.h"

namespace cairn::verifier::symbolic {

// State variables: the design cells (index i: cell i holds a block), then two bits of each face
// of each cell (index cells + 8 i + 2 d + b: bit b of face d of cell i, FaceState's numbering,
// Direction's order), which only the protocol rule sets have; elsewhere, and for faces toward a
// non-design cell, a face bit is the constant false.
struct Term {
  std::uint32_t ref = 0;  // < vars(): a state variable; otherwise definition ref - vars()
  bool negated = false;
};

struct Definition {
  bool conjunction = false;  // false: disjunction
  std::vector<Term> args;
};

struct Invariant {
  std::size_t cells = 0;
  std::vector<Definition> defs;
  std::vector<std::vector<Term>> clauses;

  std::size_t vars() const { return cells * 9; }
  Term cell(std::size_t i, bool negated = false) const {
    return {static_cast<std::uint32_t>(i), negated};
  }
  Term faceBit(std::size_t i, geometry::Direction d, int bit, bool negated = false) const {
    return {static_cast<std::uint32_t>(cells + 8 * i + 2 * static_cast<std::size_t>(d) +
                                       static_cast<std::size_t>(bit)),
            negated};
  }
  Term define(bool conjunction, std::vector<Term> args);
  // The same clauses with only the definitions they use (renumbered).
  Invariant pruned() const;
};

// The solver literals of every definition for one frame whose state variables are `varLits`.
std::vector<int> encodeDefinitions(Cnf& cnf, const Invariant& inv, const std::vector<int>& varLits);
int termLit(const Invariant& inv, const std::vector<int>& varLits, const std::vector<int>& defLits,
            Term t);

// One step of the circuit in CNF (fresh latches, so any state) with the invariant's definitions
// over the state variables before (cur) and after (nxt) it; map is the frame's literal of each
// AIG variable.
struct StepEncoding {
  std::vector<int> map, cur, nxt, curDefs, nxtDefs;
};
StepEncoding encodeStep(Cnf& cnf, const Circuit& circuit, const Invariant& inv);

// The value of every definition on an explicit state (every state variable, as vars() orders
// them).
std::vector<bool> evaluateDefinitions(const Invariant& inv, const std::vector<bool>& state);
bool termValue(const Invariant& inv, const std::vector<bool>& state, const std::vector<bool>& defs,
               Term t);
// The circuit's initial state as the invariant's state variables.
std::vector<bool> initialState(const Circuit& circuit, const Invariant& inv);

// FNV-1a 64 of the design's cells (the certificate's `design` line).
std::string designHash(const geometry::ShapeMap& design);

std::string writeCertificate(const geometry::ShapeMap& design, const std::string& rules,
                             const Invariant& inv);
struct ParsedCertificate {
  std::string rules;
  Invariant invariant;
  std::vector<std::size_t> clauseLines;  // line of each clause, for messages
};
// Throws std::invalid_argument("line N: ...") when malformed or made for another design.
ParsedCertificate parseCertificate(const std::string& text, const geometry::ShapeMap& design);

struct CertificateCheck {
  bool holds = false;
  std::string failed;             // "initial", "step", "bad" when !holds
  std::optional<std::size_t> clause;  // the clause that fails (initial, step)
  std::vector<geometry::Cell> state;  // a structure where it fails (for step: before the step)
  std::optional<geometry::Cell> site; // step: the site attached
  std::string badKind;                // bad: dead_end, blocked or trapped
};
// \pre the circuit was built for the design the invariant names
CertificateCheck checkInvariant(const Circuit& circuit, const geometry::ShapeMap& design,
                                const Invariant& inv, Deadline& deadline);

// The text of a term as the certificate writes it.
std::string termText(const geometry::ShapeMap& design, const Invariant& inv, Term t);

}  // namespace cairn::verifier::symbolic
