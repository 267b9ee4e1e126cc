#include "verifier/symbolic/Invariant.h"

#include <cadical.hpp>

#include <atomic>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <thread>

#include "geometry/InputError.h"

namespace cairn::verifier::symbolic {

Term Invariant::define(bool conjunction, std::vector<Term> args) {
  defs.push_back({conjunction, std::move(args)});
  return {static_cast<std::uint32_t>(vars() + defs.size() - 1), false};
}

Invariant Invariant::pruned() const {
  std::vector<bool> used(defs.size(), false);
  for (const auto& c : clauses)
    for (Term t : c)
      if (t.ref >= vars()) used[t.ref - vars()] = true;
  for (std::size_t d = defs.size(); d-- > 0;)
    if (used[d])
      for (Term t : defs[d].args)
        if (t.ref >= vars()) used[t.ref - vars()] = true;
  Invariant out;
  out.cells = cells;
  std::vector<std::uint32_t> renumber(defs.size(), 0);
  const auto map = [&](Term t) {
    if (t.ref >= vars()) t.ref = renumber[t.ref - vars()];
    return t;
  };
  for (std::size_t d = 0; d < defs.size(); ++d) {
    if (!used[d]) continue;
    std::vector<Term> args;
    for (Term t : defs[d].args) args.push_back(map(t));
    renumber[d] = out.define(defs[d].conjunction, std::move(args)).ref;
  }
  for (const auto& c : clauses) {
    std::vector<Term> mapped;
    for (Term t : c) mapped.push_back(map(t));
    out.clauses.push_back(std::move(mapped));
  }
  return out;
}

int termLit(const Invariant& inv, const std::vector<int>& varLits, const std::vector<int>& defLits,
            Term t) {
  const int l = t.ref < inv.vars() ? varLits[t.ref] : defLits[t.ref - inv.vars()];
  return t.negated ? -l : l;
}

std::vector<int> encodeDefinitions(Cnf& cnf, const Invariant& inv,
                                   const std::vector<int>& varLits) {
  return encodeDefinitions(cnf, inv, varLits, {});
}

std::vector<int> encodeDefinitions(Cnf& cnf, const Invariant& inv, const std::vector<int>& varLits,
                                   const std::vector<std::uint8_t>& polarity) {
  std::vector<int> defLits;
  defLits.reserve(inv.defs.size());
  CaDiCaL::Solver& s = cnf.solver();
  for (std::size_t k = 0; k < inv.defs.size(); ++k) {
    const Definition& d = inv.defs[k];
    const std::uint8_t used = polarity.empty() ? kBothPolarities : polarity[k];
    // o <-> OR(a): (-a | o) for each a, (-o | a1 | ... | ak). A conjunction is the same with
    // o and every a negated. With a polarity, only the half that its uses need: o true where
    // it is used true (o -> OR(a)), o false where it is used false (a -> o).
    const bool orSide = (used & (d.conjunction ? kNegative : kPositive)) != 0;
    const bool argSide = (used & (d.conjunction ? kPositive : kNegative)) != 0;
    const int sign = d.conjunction ? -1 : 1;
    const int o = cnf.fresh();
    if (argSide)
      for (Term t : d.args) {
        const int a = sign * termLit(inv, varLits, defLits, t);
        s.add(-a), s.add(sign * o), s.add(0);
      }
    if (orSide) {
      s.add(-sign * o);
      for (Term t : d.args) s.add(sign * termLit(inv, varLits, defLits, t));
      s.add(0);
    }
    defLits.push_back(o);
  }
  return defLits;
}

std::vector<std::uint8_t> definitionPolarities(const Invariant& inv, bool clausesFalse) {
  std::vector<std::uint8_t> pol(inv.defs.size(), 0);
  const auto use = [&](Term t, std::uint8_t as) {
    if (t.ref < inv.vars()) return;
    if (t.negated)
      as = static_cast<std::uint8_t>(((as & kPositive) ? kNegative : 0) |
                                     ((as & kNegative) ? kPositive : 0));
    pol[t.ref - inv.vars()] |= as;
  };
  for (const auto& c : inv.clauses)
    for (Term t : c) use(t, clausesFalse ? kNegative : kPositive);
  // A definition's arguments are defined before it: one pass from the last definition down.
  for (std::size_t k = inv.defs.size(); k-- > 0;)
    for (Term t : inv.defs[k].args) use(t, pol[k]);
  return pol;
}

std::vector<bool> evaluateDefinitions(const Invariant& inv, const std::vector<bool>& p) {
  // p: every state variable
  std::vector<bool> defs;
  defs.reserve(inv.defs.size());
  for (const Definition& d : inv.defs) {
    bool v = d.conjunction;
    for (Term t : d.args) {
      const bool a = termValue(inv, p, defs, t);
      v = d.conjunction ? (v && a) : (v || a);
    }
    defs.push_back(v);
  }
  return defs;
}

bool termValue(const Invariant& inv, const std::vector<bool>& p, const std::vector<bool>& defs,
               Term t) {
  const bool v = t.ref < inv.vars() ? p[t.ref] : defs[t.ref - inv.vars()];
  return v != t.negated;
}

bool clauseValue(const Invariant& inv, const std::vector<bool>& p, const std::vector<bool>& defs,
                 const std::vector<Term>& clause) {
  for (Term t : clause)
    if (termValue(inv, p, defs, t)) return true;
  return false;
}

std::vector<bool> clausesInitiallyTrue(const Circuit& circuit, const Invariant& inv) {
  const std::vector<bool> init = initialState(circuit, inv);
  const std::vector<bool> initDefs = evaluateDefinitions(inv, init);
  std::vector<bool> holds(inv.clauses.size());
  for (std::size_t j = 0; j < inv.clauses.size(); ++j)
    holds[j] = clauseValue(inv, init, initDefs, inv.clauses[j]);
  return holds;
}

std::string designHash(const geometry::ShapeMap& design) {
  std::uint64_t h = 1469598103934665603ull;
  for (const geometry::Cell c : design.cells())
    for (char ch : std::to_string(c.x) + "," + std::to_string(c.y) + ";") {
      h ^= static_cast<unsigned char>(ch);
      h *= 1099511628211ull;
    }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string termText(const geometry::ShapeMap& design, const Invariant& inv, Term t) {
  std::string s = t.negated ? "!" : "";
  const auto cellText = [&](std::size_t i) {
    const geometry::Cell c = design.cells()[i];
    return std::to_string(c.x) + "," + std::to_string(c.y);
  };
  if (t.ref < inv.cells) return s + cellText(t.ref);
  if (t.ref < inv.vars()) {
    const std::size_t f = t.ref - inv.cells;
    return s + cellText(f / 8) + ":" +
           std::string(geometry::toString(static_cast<geometry::Direction>((f % 8) / 2))) + ":" +
           std::to_string(f % 2);
  }
  return s + "d" + std::to_string(t.ref - inv.vars());
}

std::string writeCertificate(const geometry::ShapeMap& design, const std::string& rules,
                             const Invariant& inv) {
  std::ostringstream out;
  out << "cairn-certificate " << kCertificateVersion << "\n"
      << "# An inductive invariant of " << rules << " on this design: a cell is x,y relative to\n"
      << "# the marker, !t negates the term t, each def is the or/and of its terms.\n"
      << "# Check with: cairn check-certificate DESIGN --rules " << rules << " THIS\n"
      << "design " << designHash(design) << "\nrules " << rules << "\ncells " << design.size()
      << "\n";
  for (std::size_t d = 0; d < inv.defs.size(); ++d) {
    out << "def d" << d << (inv.defs[d].conjunction ? " and" : " or");
    for (Term t : inv.defs[d].args) out << " " << termText(design, inv, t);
    out << "\n";
  }
  for (const auto& c : inv.clauses) {
    out << "clause";
    for (Term t : c) out << " " << termText(design, inv, t);
    out << "\n";
  }
  out << "end " << inv.defs.size() << " " << inv.clauses.size() << "\n";
  return out.str();
}

namespace {

// One word of a line and its column (1-based).
struct Word {
  std::string_view text;
  int column = 0;
};

std::vector<Word> wordsOf(std::string_view line) {
  std::vector<Word> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back({line.substr(start, i - start), static_cast<int>(start + 1)});
  }
  return out;
}

// A decimal integer with an optional leading '-' (no '+', no spaces) that fits an int.
std::optional<long long> integerOf(std::string_view s, long long lo, long long hi) {
  std::size_t i = 0;
  const bool negative = !s.empty() && s[0] == '-';
  if (negative) ++i;
  if (i == s.size()) return std::nullopt;
  // The magnitude is gathered unsigned and stops before it passes 2^63, so that no digit string,
  // however long, overflows on the way to the range check.
  constexpr unsigned long long kMost = 1ULL << 63;
  unsigned long long m = 0;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return std::nullopt;
    const unsigned long long d = static_cast<unsigned long long>(s[i] - '0');
    if (m > kMost / 10) return std::nullopt;
    m *= 10;
    if (d > kMost - m) return std::nullopt;
    m += d;
  }
  if (!negative && m == kMost) return std::nullopt;
  const long long v = negative ? static_cast<long long>(0ULL - m) : static_cast<long long>(m);
  if (v < lo || v > hi) return std::nullopt;
  return v;
}

bool isNameStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }

bool isName(std::string_view s) {
  if (s.empty() || !isNameStart(s[0])) return false;
  for (char c : s)
    if (!isNameStart(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

// The cell or face bit `body` names ("x,y" or "x,y:DIR:B"), or why it names none.
struct CellReading {
  std::optional<Term> term;
  std::string error;
};

CellReading readCellTerm(std::string_view body, bool negated, const geometry::ShapeMap& design,
                         const Invariant& inv) {
  const std::size_t colon = body.find(':');
  const std::string_view cellPart = body.substr(0, colon);
  const std::size_t comma = cellPart.find(',');
  constexpr long long lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  const auto x =
      comma == std::string_view::npos ? std::nullopt : integerOf(cellPart.substr(0, comma), lo, hi);
  const auto y = comma == std::string_view::npos ? std::nullopt
                                                 : integerOf(cellPart.substr(comma + 1), lo, hi);
  if (!x || !y)
    return {std::nullopt, "malformed cell '" + std::string(cellPart) +
                              "' (expected x,y: two integers, marker-relative)"};
  const geometry::Cell cell{static_cast<int>(*x), static_cast<int>(*y)};
  const int i = design.indexOf(cell);
  if (i < 0)
    return {std::nullopt, "the cell " + std::string(cellPart) +
                              " is not a design cell (cells are relative to the marker, 0,0)"};
  if (colon == std::string_view::npos) return {inv.cell(static_cast<std::size_t>(i), negated), ""};
  const std::string_view rest = body.substr(colon + 1);
  const std::size_t second = rest.find(':');
  const std::string_view dir = rest.substr(0, second);
  const std::string_view bit =
      second == std::string_view::npos ? std::string_view() : rest.substr(second + 1);
  std::optional<geometry::Direction> d;
  for (geometry::Direction k : geometry::kDirections)
    if (geometry::toString(k) == dir) d = k;
  if (!d || (bit != "0" && bit != "1"))
    return {std::nullopt, "malformed face bit '" + std::string(body) +
                              "' (expected x,y:east|north|west|south:0|1)"};
  return {inv.faceBit(static_cast<std::size_t>(i), *d, bit == "1" ? 1 : 0, negated), ""};
}

}  // namespace

ParsedCertificate parseCertificate(const std::string& text, const geometry::ShapeMap& design,
                                   const std::string& file) {
  ParsedCertificate cert;
  Invariant& inv = cert.invariant;
  inv.cells = design.size();
  std::map<std::string, std::uint32_t, std::less<>> names;
  std::size_t lineNo = 0;
  std::size_t designLine = 0, cellsLine = 0;
  bool sawEnd = false;
  const auto error = [&](int column, const std::string& why) {
    return InputError(file, static_cast<int>(lineNo), column, why);
  };
  const auto term = [&](const Word& w) {
    std::string_view s = w.text;
    bool negated = false;
    if (cert.version >= 2) {
      if (s[0] == '!') negated = true, s.remove_prefix(1);
      if (s.empty()) throw error(w.column, "'!' must be followed by the term it negates");
      if (s[0] == '!') throw error(w.column, "'" + std::string(w.text) + "' negates twice");
    } else if (s[0] == '-' && s.size() > 1 && !(s[1] >= '0' && s[1] <= '9')) {
      // Version 1 wrote a negation as '-': "--1,2" is not (-1, 2), "-d3" is not d3.
      negated = true, s.remove_prefix(1);
    } else if (s[0] == '-') {
      // Version 1 wrote both the cell (-1, 2) and "not (1, 2)" as "-1,2". Where the design
      // holds only one of the two cells the term means that one; where it holds both, no
      // reading of the file is sure.
      // The writer printed x with std::to_string, so "-0,y" is not the cell (0, y).
      const CellReading cell = s[1] == '0' ? CellReading{} : readCellTerm(s, false, design, inv);
      const CellReading notCell = readCellTerm(s.substr(1), true, design, inv);
      if (cell.term && notCell.term) {
        const std::string_view cellPart = s.substr(0, s.find(':'));
        throw error(w.column, "version 1 wrote '" + std::string(w.text) + "' both for the cell " +
                                  std::string(cellPart) + " and for not " +
                                  std::string(cellPart.substr(1)) +
                                  ", and both are design cells; write the certificate again "
                                  "with cairn verify --certificate (version " +
                                  std::to_string(kCertificateVersion) + " negates with '!')");
      }
      if (cell.term) return *cell.term;
      if (notCell.term) return *notCell.term;
      throw error(w.column, cell.term || cell.error.empty() ? notCell.error : cell.error);
    }
    if (s[0] == '-' || (s[0] >= '0' && s[0] <= '9')) {
      const CellReading cell = readCellTerm(s, negated, design, inv);
      if (!cell.term) throw error(w.column, cell.error);
      return *cell.term;
    }
    const auto it = names.find(s);
    if (it == names.end()) {
      if (cert.version >= 2 && !isName(s))
        throw error(w.column, "expected a cell x,y, a face bit x,y:DIR:B or a defined name, not '" +
                                  std::string(w.text) + "'");
      throw error(w.column, "'" + std::string(s) + "' is used before it is defined");
    }
    Term t{it->second, negated};
    return t;
  };
  const auto expectWords = [&](const std::vector<Word>& words, std::size_t n, const char* form) {
    if (words.size() != n)
      throw error(words[0].column, std::string("expected '") + form + "' on this line");
  };
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t next = text.find('\n', pos);
    if (next == std::string::npos) next = text.size();
    std::string_view line(text.data() + pos, next - pos);
    pos = next + 1;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<Word> words = wordsOf(line);
    if (words.empty() || words[0].text[0] == '#') continue;
    if (sawEnd) throw error(words[0].column, "nothing but comments may follow the 'end' line");
    const std::string_view key = words[0].text;
    if (cert.version == 0) {
      if (key != "cairn-certificate")
        throw error(words[0].column, "expected 'cairn-certificate " +
                                         std::to_string(kCertificateVersion) +
                                         "' as the first line: this is not a cairn certificate");
      expectWords(words, 2, "cairn-certificate VERSION");
      if (words[1].text == "1" || words[1].text == "2")
        cert.version = words[1].text[0] - '0';
      else
        throw error(words[1].column, "the certificate format version '" +
                                         std::string(words[1].text) +
                                         "' is unknown: this cairn reads versions 1 and 2");
      continue;
    }
    const bool header = key == "design" || key == "rules" || key == "cells";
    if (header && (key == "design" ? designLine : key == "rules" ? cert.rulesLine : cellsLine))
      throw error(words[0].column, "a second '" + std::string(key) + "' line");
    if ((key == "def" || key == "clause" || key == "end") &&
        (designLine == 0 || cert.rulesLine == 0 || cellsLine == 0))
      throw error(words[0].column, std::string("the 'design', 'rules' and 'cells' lines must "
                                               "precede the first '") +
                                       std::string(key) + "' line");
    if (key == "design") {
      expectWords(words, 2, "design HASH");
      if (words[1].text != designHash(design))
        throw error(words[1].column, "the certificate was made for another design (hash " +
                                         std::string(words[1].text) + ", this design " +
                                         designHash(design) +
                                         "; a certificate of verify --marker X,Y needs the "
                                         "same --marker)");
      designLine = lineNo;
    } else if (key == "rules") {
      expectWords(words, 2, "rules NAME");
      cert.rules = words[1].text;
      cert.rulesLine = lineNo;
    } else if (key == "cells") {
      expectWords(words, 2, "cells N");
      const auto n = integerOf(words[1].text, 0, std::numeric_limits<int>::max());
      if (!n || static_cast<std::size_t>(*n) != design.size())
        throw error(words[1].column, "the certificate names " + std::string(words[1].text) +
                                         " cells, the design has " + std::to_string(design.size()));
      cellsLine = lineNo;
    } else if (key == "def") {
      if (words.size() < 3) throw error(words[0].column, "expected 'def NAME or|and TERM...'");
      const std::string_view name = words[1].text, kind = words[2].text;
      const bool nameOk = cert.version >= 2
                              ? isName(name)
                              : name.find(',') == std::string_view::npos && name[0] != '-';
      if (!nameOk)
        throw error(words[1].column,
                    "a definition's name is a letter or '_' and then letters, "
                    "digits or '_', not '" +
                        std::string(name) + "'");
      if (names.count(name))
        throw error(words[1].column, "'" + std::string(name) + "' is defined twice");
      if (kind != "or" && kind != "and")
        throw error(words[2].column,
                    "expected 'or' or 'and' after the name, not '" + std::string(kind) + "'");
      std::vector<Term> args;
      for (std::size_t k = 3; k < words.size(); ++k) args.push_back(term(words[k]));
      names.emplace(std::string(name), inv.define(kind == "and", std::move(args)).ref);
    } else if (key == "clause") {
      std::vector<Term> c;
      for (std::size_t k = 1; k < words.size(); ++k) c.push_back(term(words[k]));
      inv.clauses.push_back(std::move(c));
      cert.clauseLines.push_back(lineNo);
    } else if (key == "end" && cert.version >= 2) {
      expectWords(words, 3, "end DEFINITIONS CLAUSES");
      const auto defs = integerOf(words[1].text, 0, std::numeric_limits<long long>::max() - 1);
      const auto clauses = integerOf(words[2].text, 0, std::numeric_limits<long long>::max() - 1);
      if (!defs || static_cast<std::size_t>(*defs) != inv.defs.size() || !clauses ||
          static_cast<std::size_t>(*clauses) != inv.clauses.size())
        throw error(words[1].column, "the 'end' line counts " + std::string(words[1].text) +
                                         " definitions and " + std::string(words[2].text) +
                                         " clauses, the file holds " +
                                         std::to_string(inv.defs.size()) + " and " +
                                         std::to_string(inv.clauses.size()));
      sawEnd = true;
    } else {
      throw error(words[0].column, "unknown item '" + std::string(key) + "'");
    }
  }
  if (cert.version == 0)
    throw InputError(file, 0, 0, "not a cairn certificate: no 'cairn-certificate' line");
  if (designLine == 0 || cert.rulesLine == 0 || cellsLine == 0)
    throw InputError(file, static_cast<int>(lineNo), 0,
                     std::string("the certificate has no '") +
                         (designLine == 0       ? "design"
                          : cert.rulesLine == 0 ? "rules"
                                                : "cells") +
                         "' line");
  if (cert.version >= 2 && !sawEnd)
    throw InputError(file, static_cast<int>(lineNo), 0,
                     "the file ends without the 'end' line: the certificate is truncated");
  return cert;
}

StepEncoding encodeStep(Cnf& cnf, const Circuit& circuit, const Invariant& inv) {
  StepEncoding e;
  e.map = cnf.frame(circuit.aig, cnf.freshLatches(circuit.aig));
  for (std::size_t i = 0; i < circuit.block.size(); ++i) {
    e.cur.push_back(Cnf::lit(e.map, circuit.block[i]));
    e.nxt.push_back(Cnf::lit(e.map, circuit.next[i]));
  }
  // Face bits: the latch now and its next-state function; constant false where there is none.
  for (std::size_t i = 0; i < circuit.block.size(); ++i)
    for (int d = 0; d < 4; ++d)
      for (int b = 0; b < 2; ++b) {
        const Lit l = circuit.face.empty() ? kFalse : circuit.face[i][d][b];
        e.cur.push_back(Cnf::lit(e.map, l));
        e.nxt.push_back(Cnf::lit(
            e.map, l == kFalse ? kFalse
                               : circuit.aig.latch(varOf(l) - 1 - circuit.aig.inputCount()).next));
      }
  e.curDefs = encodeDefinitions(cnf, inv, e.cur);
  e.nxtDefs = encodeDefinitions(cnf, inv, e.nxt);
  return e;
}

std::vector<bool> initialState(const Circuit& circuit, const Invariant& inv) {
  std::vector<bool> state(inv.vars(), false);
  for (std::size_t i = 0; i < circuit.block.size(); ++i) {
    state[i] = circuit.block[i] == kTrue;
    if (circuit.face.empty()) continue;
    for (int d = 0; d < 4; ++d)
      for (int b = 0; b < 2; ++b) {
        const Lit l = circuit.face[i][d][b];
        if (l != kFalse)
          state[inv.cells + 8 * i + 2 * d + b] =
              circuit.aig.latch(varOf(l) - 1 - circuit.aig.inputCount()).init;
      }
  }
  return state;
}

std::vector<geometry::Cell> heldCells(const geometry::ShapeMap& design, const std::vector<bool>& p) {
  std::vector<geometry::Cell> out;
  for (std::size_t i = 0; i < design.size(); ++i)
    if (p[i]) out.push_back(design.cells()[i]);
  return out;
}

bool holdsInitially(const Circuit& circuit, const geometry::ShapeMap& design, const Invariant& inv,
                    CertificateCheck& r) {
  const std::vector<bool> initiallyTrue = clausesInitiallyTrue(circuit, inv);
  for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
    if (!initiallyTrue[j]) {
      r.failed = "initial";
      r.clause = j;
      r.state = heldCells(design, initialState(circuit, inv));
      return false;
    }
  }
  return true;
}

namespace {

// The state variables of one frame of the circuit in `cnf`, encoding only the cone of `roots`,
// and the invariant's definitions over them; with `next`, also the state after one step.
StepEncoding encodeCone(Cnf& cnf, const Circuit& circuit, const Invariant& inv,
                        std::vector<Lit> roots, bool next) {
  const auto faceLatchNext = [&](Lit l) {
    return l == kFalse ? kFalse : circuit.aig.latch(varOf(l) - 1 - circuit.aig.inputCount()).next;
  };
  if (next) {
    for (Lit l : circuit.next) roots.push_back(l);
    for (const auto& cellFaces : circuit.face)
      for (const auto& bits : cellFaces)
        for (Lit l : bits) roots.push_back(faceLatchNext(l));
  }
  StepEncoding e;
  e.map = cnf.frame(circuit.aig, cnf.freshLatches(circuit.aig), roots);
  for (std::size_t i = 0; i < circuit.block.size(); ++i) {
    e.cur.push_back(Cnf::lit(e.map, circuit.block[i]));
    if (next) e.nxt.push_back(Cnf::lit(e.map, circuit.next[i]));
  }
  for (std::size_t i = 0; i < circuit.block.size(); ++i)
    for (int d = 0; d < 4; ++d)
      for (int b = 0; b < 2; ++b) {
        const Lit l = circuit.face.empty() ? kFalse : circuit.face[i][d][b];
        e.cur.push_back(Cnf::lit(e.map, l));
        if (next) e.nxt.push_back(Cnf::lit(e.map, faceLatchNext(l)));
      }
  // The clauses hold before the step and a clause fails after it (f[j] implies each of its
  // terms false): each copy of the definitions needs only the half its uses do, unless the
  // circuit's encoder asks for the full equivalences (Circuit::fullDefinitions).
  if (circuit.fullDefinitions) {
    e.curDefs = encodeDefinitions(cnf, inv, e.cur);
    if (next) e.nxtDefs = encodeDefinitions(cnf, inv, e.nxt);
    return e;
  }
  e.curDefs = encodeDefinitions(cnf, inv, e.cur, definitionPolarities(inv, false));
  if (next) e.nxtDefs = encodeDefinitions(cnf, inv, e.nxt, definitionPolarities(inv, true));
  return e;
}

// Stops a solver at the deadline or when the other question has already failed.
class Stop : public CaDiCaL::Terminator {
 public:
  Stop(Deadline& deadline, const std::atomic<bool>& other) : deadline_(deadline), other_(other) {}
  bool terminate() override { return other_.load() || deadline_.terminate(); }

 private:
  Deadline& deadline_;
  const std::atomic<bool>& other_;
};

// One solver holding the invariant over the state before a step. solve() returns 0 when
// stopped.
// Building it polls `budget` (Deadline::poll: it may throw LimitReached), as the solver's
// terminator does while it solves: on a large design the encoding alone takes seconds.
struct Query {
  CaDiCaL::Solver solver;
  Cnf cnf;
  StepEncoding e;
  Query(const Circuit& circuit, const Invariant& inv, std::vector<Lit> roots, bool next, Stop& stop,
        Deadline& budget)
      : cnf(solver, &budget) {
    solver.connect_terminator(&stop);
    budget.poll();
    e = encodeCone(cnf, circuit, inv, std::move(roots), next);
    for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
      if ((j & 0xfff) == 0) budget.poll();
      for (Term t : inv.clauses[j]) solver.add(termLit(inv, e.cur, e.curDefs, t));
      solver.add(0);
    }
  }
  std::vector<bool> model(const std::vector<int>& lits, std::size_t n) {
    std::vector<bool> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = Cnf::isTrue(solver, lits[i]);
    return p;
  }
};

// Consecution: the first clause that a step from a state satisfying every clause can falsify.
// Fills r (failed "step") when there is one; false at the deadline.
//
// The clauses are asked in chunks, not one SAT call each: a literal f[j] implies that clause j
// is false after the step, and a constraint (CaDiCaL's clause for one call alone) asks for some
// f[j] of the chunk. UNSAT settles the whole chunk at once (every clause of it is preserved),
// and the chunk doubles, up to 256 clauses, while that keeps happening; a valid certificate
// costs one call per few hundred clauses, not one per clause, as Houdini's round in the prover
// does. Only a SAT answer, which a valid certificate never gives, costs more: the range before
// the first clause the model falsifies is halved until no earlier clause fails, so the clause
// reported is the first that fails, as when each is asked in turn.
bool checkSteps(const Circuit& circuit, const geometry::ShapeMap& design, const Invariant& inv,
                Stop& stop, Deadline& budget, CertificateCheck& r) {
  Query q(circuit, inv, {}, true, stop, budget);
  const std::size_t n = design.size(), m = inv.clauses.size();
  std::vector<int> f(m);
  for (std::size_t j = 0; j < m; ++j) {
    if ((j & 0xfff) == 0) budget.poll();
    f[j] = q.cnf.fresh();
    for (Term t : inv.clauses[j]) q.cnf.clause({-f[j], -termLit(inv, q.e.nxt, q.e.nxtDefs, t)});
  }
  // Some clause of [lo, hi) fails after a step: the answer (10 SAT, 20 UNSAT, 0 stopped) and,
  // when SAT, the first clause of the range whose f the model sets and the states before and
  // after the step.
  struct Answer {
    int res = 0;
    std::size_t first = 0;
    std::vector<bool> before, after;
  };
  const auto failsIn = [&](std::size_t lo, std::size_t hi) {
    Answer a;
    for (std::size_t j = lo; j < hi; ++j) q.solver.constrain(f[j]);
    q.solver.constrain(0);
    a.res = q.solver.solve();
    if (a.res == 10) {
      a.before = q.model(q.e.cur, n), a.after = q.model(q.e.nxt, n);
      a.first = lo;
      while (!Cnf::isTrue(q.solver, f[a.first])) ++a.first;
    }
    return a;
  };
  constexpr std::size_t kMaxChunk = 256;
  std::size_t chunk = 16;
  for (std::size_t lo = 0; lo < m;) {
    const std::size_t hi = std::min(m, lo + chunk);
    Answer found = failsIn(lo, hi);
    if (found.res == 0) return false;
    if (found.res == 20) {
      lo = hi;
      chunk = std::min(2 * chunk, kMaxChunk);
      continue;
    }
    // Every clause before lo is preserved, and found.first is not: halve [lo, found.first)
    // until no earlier clause fails.
    if (!narrowToFirstFailing(lo, found, failsIn, r.halvings)) return false;
    r.failed = "step";
    r.clause = found.first;
    r.state = heldCells(design, found.before);
    for (std::size_t i = 0; i < n; ++i)
      if (found.after[i] && !found.before[i]) r.site = design.cells()[i];
    return true;
  }
  return true;
}

// Safety: a state satisfying every clause that is bad. Fills r (failed "bad") when there is one.
// Bad is blocked, trapped or dead end (Circuit.h), asked one at a time, each with its own cone:
// three narrow questions are far easier for the solver than their disjunction (on the 40 x 40
// square 3.5 s of CPU against 17 s), and a state both blocked and trapped is reported blocked.
//
// Blocked is asked site by site in one solver (an assumption per call): a blocked site is
// excluded by the clauses about its own row and column, which propagation finds at once when
// the site is fixed, where the disjunction over every site had the solver search (on the 40 x 40
// square under `row`, 2.9 s of CPU, the largest of the three questions).
bool checkBad(const Circuit& circuit, const geometry::ShapeMap& design, const Invariant& inv,
              Stop& stop, Deadline& budget, CertificateCheck& r) {
  const std::pair<Lit, const char*> kinds[] = {
      {circuit.blocked, "blocked"}, {circuit.trapped, "trapped"}, {circuit.deadEnd, "dead_end"}};
  for (const auto& [root, kind] : kinds) {
    Query q(circuit, inv, {root}, false, stop, budget);
    int res = 20;
    if (root == circuit.blocked && circuit.blockedSites.size() == design.size()) {
      for (std::size_t i = 0; i < design.size() && res == 20; ++i) {
        if (circuit.blockedSites[i] == kFalse) continue;
        if (budget.expired()) return false;
        q.solver.assume(Cnf::lit(q.e.map, circuit.blockedSites[i]));
        res = q.solver.solve();
      }
    } else {
      q.solver.assume(Cnf::lit(q.e.map, root));
      res = q.solver.solve();
    }
    if (res == 0) return false;
    if (res == 20) continue;
    r.failed = "bad";
    r.state = heldCells(design, q.model(q.e.cur, design.size()));
    r.badKind = kind;
    return true;
  }
  return true;
}

// checkBad, false also when a limit stopped it while it built its encodings.
bool checkBadStopping(const Circuit& circuit, const geometry::ShapeMap& design,
                      const Invariant& inv, Stop& stop, Deadline& budget, CertificateCheck& r) {
  try {
    return checkBad(circuit, design, inv, stop, budget, r);
  } catch (const LimitReached&) {
    return false;
  }
}

}  // namespace

std::optional<std::string> badStateAllowed(const Circuit& circuit,
                                           const geometry::ShapeMap& design, const Invariant& inv,
                                           Deadline& deadline) {
  const std::atomic<bool> never{false};
  Stop stop(deadline, never);
  CertificateCheck bad;
  try {
    if (!checkBad(circuit, design, inv, stop, deadline, bad)) return std::nullopt;
  } catch (const LimitReached&) {
    return std::nullopt;
  }
  return bad.badKind;
}

CertificateCheck checkInvariant(const Circuit& circuit, const geometry::ShapeMap& design,
                                const Invariant& inv, Deadline& deadline, const Circuit* coarse) {
  CertificateCheck r;
  if (!holdsInitially(circuit, design, inv, r)) return r;
  // Consecution and safety are independent questions, each in its own solver with only its cone
  // of the circuit: they run side by side (the second in a thread, when one can be made), and a
  // failing step is reported before a bad state, as when they run one after the other.
  CertificateCheck steps, bad;
  bool stepsDone = false, badDone = false;
  std::atomic<bool> stepFailed{false}, never{false};
  Stop stopBad(deadline, stepFailed), stopSteps(deadline, never);
  std::thread second;
  try {
    second = std::thread(
        [&] { badDone = checkBadStopping(circuit, design, inv, stopBad, deadline, bad); });
  } catch (const std::system_error&) {
    // No thread: the same questions in turn.
  }
  try {
    stepsDone =
        checkSteps(coarse != nullptr ? *coarse : circuit, design, inv, stopSteps, deadline, steps);
    if (coarse != nullptr && stepsDone && !steps.failed.empty()) {
      // Maybe a step only the coarse circuit takes: the circuit's own answer decides.
      steps = CertificateCheck{};
      stepsDone = checkSteps(circuit, design, inv, stopSteps, deadline, steps);
    }
  } catch (const LimitReached&) {
    stepsDone = false;
  }
  if (stepsDone && !steps.failed.empty()) stepFailed = true;  // the bad state is not needed
  if (second.joinable())
    second.join();
  else if (stepsDone && steps.failed.empty())
    badDone = checkBadStopping(circuit, design, inv, stopBad, deadline, bad);
  if (stepsDone && !steps.failed.empty()) return steps;
  if (!stepsDone || !badDone) throw std::runtime_error("time-limit");
  if (!bad.failed.empty()) return bad;
  r.holds = true;
  return r;
}

}  // namespace cairn::verifier::symbolic
