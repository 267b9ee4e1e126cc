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
// A term is a marker-relative cell "x,y" or a name defined above, each optionally prefixed by
// "-" (negation). Names are [A-Za-z_][A-Za-z0-9_]*; every definition precedes its first use.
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

struct Term {
  std::uint32_t ref = 0;  // < cells: a design cell index; otherwise definition ref - cells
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

  Term cell(std::size_t i, bool negated = false) const {
    return {static_cast<std::uint32_t>(i), negated};
  }
  Term define(bool conjunction, std::vector<Term> args);
  // The same clauses with only the definitions they use (renumbered).
  Invariant pruned() const;
};

// The solver literals of every definition for one frame whose cells are `cellLits`.
std::vector<int> encodeDefinitions(Cnf& cnf, const Invariant& inv, const std::vector<int>& cellLits);
int termLit(const Invariant& inv, const std::vector<int>& cellLits, const std::vector<int>& defLits,
            Term t);

// One step of the circuit in CNF (fresh latches, so any state) with the invariant's definitions
// over the cells before (cur) and after (nxt) it; map is the frame's literal of each AIG variable.
struct StepEncoding {
  std::vector<int> map, cur, nxt, curDefs, nxtDefs;
};
StepEncoding encodeStep(Cnf& cnf, const Circuit& circuit, const Invariant& inv);

// The value of every definition on an explicit structure.
std::vector<bool> evaluateDefinitions(const Invariant& inv, const std::vector<bool>& p);
bool termValue(const Invariant& inv, const std::vector<bool>& p, const std::vector<bool>& defs,
               Term t);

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
