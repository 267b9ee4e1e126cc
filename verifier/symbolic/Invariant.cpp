#include "verifier/symbolic/Invariant.h"

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "verifier/Replay.h"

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
  std::vector<int> defLits;
  defLits.reserve(inv.defs.size());
  CaDiCaL::Solver& s = cnf.solver();
  for (const Definition& d : inv.defs) {
    // o <-> OR(a): (-a | o) for each a, (-o | a1 | ... | ak). A conjunction is the same with
    // o and every a negated.
    const int sign = d.conjunction ? -1 : 1;
    const int o = cnf.fresh();
    for (Term t : d.args) {
      const int a = sign * termLit(inv, varLits, defLits, t);
      s.add(-a), s.add(sign * o), s.add(0);
    }
    s.add(-sign * o);
    for (Term t : d.args) s.add(sign * termLit(inv, varLits, defLits, t));
    s.add(0);
    defLits.push_back(o);
  }
  return defLits;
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
  std::string s = t.negated ? "-" : "";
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
  out << "cairn-certificate 1\n"
      << "# An inductive invariant: cells are marker-relative x,y; -t negates; each def is the\n"
      << "# or/and of its terms. Check with: cairn check-certificate DESIGN --rules " << rules
      << " THIS\n"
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
  return out.str();
}

ParsedCertificate parseCertificate(const std::string& text, const geometry::ShapeMap& design) {
  ParsedCertificate cert;
  cert.invariant.cells = design.size();
  std::map<std::string, std::uint32_t> names;
  std::istringstream in(text);
  std::string line;
  std::size_t lineNo = 0;
  bool sawHeader = false, sawDesign = false;
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("line " + std::to_string(lineNo) + ": " + why);
  };
  const auto term = [&](std::string w) {
    Term t;
    if (!w.empty() && w[0] == '-') t.negated = true, w.erase(0, 1);
    if (w.find(',') != std::string::npos) {
      const std::size_t colon = w.find(':');
      const std::string cellPart = w.substr(0, colon);
      const auto cell = parseCell(cellPart);
      if (!cell) fail("malformed cell '" + cellPart + "'");
      const int i = design.indexOf(*cell);
      if (i < 0) fail("the cell " + cellPart + " is not a design cell");
      t.ref = static_cast<std::uint32_t>(i);
      if (colon != std::string::npos) {
        const std::string rest = w.substr(colon + 1);
        const std::size_t second = rest.find(':');
        const std::string dir = rest.substr(0, second);
        const std::string bit = second == std::string::npos ? "" : rest.substr(second + 1);
        std::optional<geometry::Direction> d;
        for (geometry::Direction x : geometry::kDirections)
          if (geometry::toString(x) == dir) d = x;
        if (!d || (bit != "0" && bit != "1"))
          fail("malformed face bit '" + w + "' (expected x,y:east|north|west|south:0|1)");
        t = cert.invariant.faceBit(static_cast<std::size_t>(i), *d, bit == "1" ? 1 : 0, t.negated);
      }
    } else {
      const auto it = names.find(w);
      if (it == names.end()) fail("'" + w + "' is used before it is defined");
      t.ref = it->second;
    }
    return t;
  };
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (!sawHeader) {
      std::string version;
      words >> version;
      if (key != "cairn-certificate" || version != "1")
        fail("expected 'cairn-certificate 1' as the first line");
      sawHeader = true;
      continue;
    }
    if (key == "design") {
      std::string h;
      words >> h;
      if (h != designHash(design))
        fail("the certificate was made for another design (hash " + h + ", this design " +
             designHash(design) + ")");
      sawDesign = true;
    } else if (key == "rules") {
      words >> cert.rules;
    } else if (key == "cells") {
      std::size_t n = 0;
      words >> n;
      if (n != design.size()) fail("the certificate names " + std::to_string(n) + " cells");
    } else if (key == "def") {
      std::string name, kind, w;
      words >> name >> kind;
      if (kind != "or" && kind != "and") fail("expected 'or' or 'and' after the name");
      if (name.empty() || name.find(',') != std::string::npos || name[0] == '-' ||
          names.count(name))
        fail("bad or repeated definition name '" + name + "'");
      std::vector<Term> args;
      while (words >> w) args.push_back(term(w));
      names[name] = cert.invariant.define(kind == "and", std::move(args)).ref;
    } else if (key == "clause") {
      std::vector<Term> c;
      std::string w;
      while (words >> w) c.push_back(term(w));
      cert.invariant.clauses.push_back(std::move(c));
      cert.clauseLines.push_back(lineNo);
    } else {
      fail("unknown item '" + key + "'");
    }
  }
  if (!sawHeader) throw std::invalid_argument("not a cairn certificate (empty)");
  if (!sawDesign) throw std::invalid_argument("the certificate has no 'design' line");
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
            e.map, l == kFalse ? kFalse : circuit.aig.latch(varOf(l) - 1 - circuit.aig.inputCount()).next));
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

namespace {

std::vector<geometry::Cell> structureOf(const geometry::ShapeMap& design,
                                        const std::vector<bool>& p) {
  std::vector<geometry::Cell> out;
  for (std::size_t i = 0; i < design.size(); ++i)
    if (p[i]) out.push_back(design.cells()[i]);
  return out;
}

}  // namespace

CertificateCheck checkInvariant(const Circuit& circuit, const geometry::ShapeMap& design,
                                const Invariant& inv, Deadline& deadline) {
  CertificateCheck r;
  const std::size_t n = design.size();
  // Initial state: the marker alone.
  const std::vector<bool> init = initialState(circuit, inv);
  const std::vector<bool> initDefs = evaluateDefinitions(inv, init);
  for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
    bool sat = false;
    for (Term t : inv.clauses[j]) sat = sat || termValue(inv, init, initDefs, t);
    if (!sat) {
      r.failed = "initial";
      r.clause = j;
      r.state = structureOf(design, init);
      return r;
    }
  }
  CaDiCaL::Solver solver;
  solver.connect_terminator(&deadline);
  Cnf cnf(solver);
  const StepEncoding step = encodeStep(cnf, circuit, inv);
  // Named references, not a structured binding: clang 14 cannot capture those in a lambda.
  const auto& map = step.map;
  const auto& cur = step.cur;
  const auto& nxt = step.nxt;
  const auto& curDefs = step.curDefs;
  const auto& nxtDefs = step.nxtDefs;
  for (const auto& c : inv.clauses) {
    for (Term t : c) solver.add(termLit(inv, cur, curDefs, t));
    solver.add(0);
  }
  const auto model = [&](const std::vector<int>& lits) {
    std::vector<bool> p(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = Cnf::isTrue(solver, lits[i]);
    return p;
  };
  const auto solve = [&]() {
    const int res = solver.solve();
    if (res == 0) throw std::runtime_error("time-limit");
    return res == 10;
  };
  for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
    for (Term t : inv.clauses[j]) solver.assume(-termLit(inv, nxt, nxtDefs, t));
    if (solve()) {
      r.failed = "step";
      r.clause = j;
      const auto before = model(cur), after = model(nxt);
      r.state = structureOf(design, before);
      for (std::size_t i = 0; i < n; ++i)
        if (after[i] && !before[i]) r.site = design.cells()[i];
      return r;
    }
  }
  solver.assume(Cnf::lit(map, circuit.bad));
  if (solve()) {
    r.failed = "bad";
    r.state = structureOf(design, model(cur));
    r.badKind = Cnf::isTrue(solver, Cnf::lit(map, circuit.blocked))   ? "blocked"
                : Cnf::isTrue(solver, Cnf::lit(map, circuit.trapped)) ? "trapped"
                                                                 : "dead_end";
    return r;
  }
  r.holds = true;
  return r;
}

}  // namespace cairn::verifier::symbolic
