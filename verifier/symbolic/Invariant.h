#pragma once
// A candidate or proved invariant over the cells of a design, and its certificate file.
//
// The invariant is a conjunction of clauses over terms; a term is a cell ("holds a block") or a
// defined name, possibly negated. A definition is the disjunction or the conjunction of earlier
// terms. Definitions are not assumptions: they are functions of the state, encoded as exact
// equivalences, so an invariant with definitions states no more than its clauses with every
// name expanded. They keep the interval templates linear in a run's length (see Induction.h).
//
// Certificate format, version 2 (text, one item a line; a line whose first word starts with `#`
// is a comment; words are separated by spaces or tabs):
//
//   cairn-certificate 2
//   design <16 hex digits: FNV-1a 64 of the cells, row-major, as "x,y;">
//   rules <rule set>
//   cells <number of design cells>
//   def <name> or|and <term> <term> ...
//   clause <term> <term> ...
//   end <number of defs> <number of clauses>
//
// The design, rules and cells lines come once each, before the first def or clause; the end line
// is the last item, so a truncated file is refused rather than read as a weaker invariant.
// A term is one of
//   x,y        the cell (x, y) holds a block; x and y are decimal integers relative to the
//              marker (0,0), as every coordinate cairn prints (so "-1,2" is the cell west of
//              the marker's column, two rows north);
//   x,y:DIR:B  bit B (0 or 1) of the state of that cell's face DIR (east, north, west or
//              south): closed 00, open 01, corner 10, done 11 as bit 1 bit 0; only alg2 and
//              alg2-fixed have face states, elsewhere (and toward a non-design cell) the bit is
//              the constant false;
//   name       a name defined on an earlier def line: [A-Za-z_][A-Za-z0-9_]*;
// each optionally prefixed by "!" (negation). No coordinate and no name starts with "!", and
// every cell term starts with a digit or "-", every name with a letter or "_": each word has
// one reading.
//
// Version 1 negated with "-", so that "-1,2" was both the cell (-1, 2) and "not (1, 2)". The
// reader still accepts it where the design decides: a term "-x,y" means the one of the two
// cells that is a design cell, and is refused (exit 2, naming the line) where both are. Version 1
// has no end line.
//
// `cairn check-certificate` checks, with CaDiCaL alone, that the marker-only state satisfies
// every clause, that one step of the rule set's circuit from any state satisfying all clauses
// satisfies each clause again, and that no state satisfying all clauses is bad (dead end,
// blocked or trapped; verifier/symbolic/Circuit.h). It needs nothing of how the clauses were
// found. It asks less than the prover does: each copy of the definitions is encoded only in the
// polarity its uses need (unless the circuit's encoder asks for full equivalences), and
// blocked is asked site by site (Invariant.cpp). Under alg1 it asks consecution of a coarser
// circuit first (buildCircuit's `coarse`: a shorter look back at the robot's flag, so more
// steps, which a valid certificate's clauses still survive at a fraction of the solver's work),
// and of the default circuit only where the coarse one finds a failing step.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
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
// The same with only the half of each equivalence that the definition's uses need (Plaisted and
// Greenbaum): `polarity[k]` says whether definition k is used true (kPositive: the literal
// implies the definition) and/or false (kNegative: the definition implies the literal); empty:
// both for every one. Every model then still gives each state variable a value under which
// every literal used true is true and every literal used false is false, so a question about
// the state variables has the same answer as with the full equivalences.
inline constexpr std::uint8_t kPositive = 1, kNegative = 2, kBothPolarities = 3;
std::vector<int> encodeDefinitions(Cnf& cnf, const Invariant& inv, const std::vector<int>& varLits,
                                   const std::vector<std::uint8_t>& polarity);
// How the definitions are used when every clause is asserted (clausesFalse: when terms of the
// clauses are asserted false, as a failing clause's are), through the definitions using them.
std::vector<std::uint8_t> definitionPolarities(const Invariant& inv, bool clausesFalse);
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
// Whether `clause` (a disjunction of terms) holds on an explicit state, defs its
// evaluateDefinitions.
bool clauseValue(const Invariant& inv, const std::vector<bool>& state,
                 const std::vector<bool>& defs, const std::vector<Term>& clause);
// The circuit's initial state as the invariant's state variables.
std::vector<bool> initialState(const Circuit& circuit, const Invariant& inv);
// Per clause of inv, whether the initial state (the marker alone) satisfies it.
std::vector<bool> clausesInitiallyTrue(const Circuit& circuit, const Invariant& inv);

// FNV-1a 64 of the design's cells (the certificate's `design` line).
std::string designHash(const geometry::ShapeMap& design);

std::string writeCertificate(const geometry::ShapeMap& design, const std::string& rules,
                             const Invariant& inv);
// The format version writeCertificate writes.
inline constexpr int kCertificateVersion = 2;

struct ParsedCertificate {
  int version = 0;
  std::string rules;
  std::size_t rulesLine = 0;
  Invariant invariant;
  std::vector<std::size_t> clauseLines;  // line of each clause, for messages
};
// Reads version 2 and version 1 (see above). Throws cairn::InputError naming `file`, the line
// and the column when the text is malformed or made for another design (its hash or cell count
// differ); the rule set is returned, not checked.
ParsedCertificate parseCertificate(const std::string& text, const geometry::ShapeMap& design,
                                   const std::string& file = "certificate");

struct CertificateCheck {
  bool holds = false;
  std::string failed;             // "initial", "step", "bad" when !holds
  std::optional<std::size_t> clause;  // the clause that fails (initial, step)
  std::vector<geometry::Cell> state;  // a structure where it fails (for step: before the step)
  std::optional<geometry::Cell> site; // step: the site attached
  std::string badKind;                // bad: dead_end, blocked or trapped
  // step: the SAT calls spent halving the failing chunk down to its first failing clause (0
  // when the first model already named it, as far as any earlier clause goes)
  std::size_t halvings = 0;
};

// The checker's halving (checkSteps in Invariant.cpp): no clause before `lo` fails and
// found.first (> lo, from an answer with found.res == 10) does; narrows [lo, found.first) until
// no clause before found.first fails, so that found names the first failing clause. `failsIn(a,
// b)` asks whether some clause of [a, b) fails: an answer like `found` (res 10 and `first` the
// clause in [a, b) that its model names, 20 none fails, 0 stopped). Each call adds one to
// `halvings`. False when a call stopped. A template so that a test can drive it with an oracle
// of its own.
template <class Answer, class FailsIn>
bool narrowToFirstFailing(std::size_t lo, Answer& found, FailsIn&& failsIn,
                          std::size_t& halvings) {
  while (lo < found.first) {
    const std::size_t mid = lo + (found.first - lo + 1) / 2;
    Answer half = failsIn(lo, mid);
    ++halvings;
    if (half.res == 0) return false;
    if (half.res == 10)
      found = std::move(half);
    else
      lo = mid;
  }
  return true;
}
// The cells of the design that a state holds (a state as initialState and the solvers' models
// give it: the design's cells first, in the design's order).
std::vector<geometry::Cell> heldCells(const geometry::ShapeMap& design, const std::vector<bool>& p);
// Initiation, the first of a check's three questions, asked the same way by every checker: false,
// with r naming the first clause the marker alone falsifies ("initial"), when some clause does.
bool holdsInitially(const Circuit& circuit, const geometry::ShapeMap& design, const Invariant& inv,
                    CertificateCheck& r);
// \pre the circuit was built for the design the invariant names
//
// With `coarse` (buildCircuit's coarse circuit of the same design and rule set, Circuit::
// coarser), consecution is asked of it first: where its steps preserve every clause, so do the
// circuit's, which are fewer. Only where it finds a failing step is consecution asked again of
// `circuit`, whose answer is the one reported, so the answer and the clause named are the same
// as without it. Initiation and the bad states are always asked of `circuit`.
CertificateCheck checkInvariant(const Circuit& circuit, const geometry::ShapeMap& design,
                                const Invariant& inv, Deadline& deadline,
                                const Circuit* coarse = nullptr);

// Whether some state satisfying every clause of `inv` is bad: "blocked", "trapped" or "dead_end"
// (the first of these, in that order, that one is), "" when none is; nullopt when the deadline
// stopped the search. The three questions are asked one at a time, each in a solver of its own
// holding only its cone of the circuit, as check-certificate asks them.
std::optional<std::string> badStateAllowed(const Circuit& circuit,
                                           const geometry::ShapeMap& design, const Invariant& inv,
                                           Deadline& deadline);

// The text of a term as the certificate writes it.
std::string termText(const geometry::ShapeMap& design, const Invariant& inv, Term t);

}  // namespace cairn::verifier::symbolic
