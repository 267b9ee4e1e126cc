#include "verifier/symbolic/SiteSplit.h"

#include <algorithm>
#include <atomic>
#include <cadical.hpp>
#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "verifier/Interrupt.h"
#include "verifier/symbolic/Disposal.h"

namespace cairn::verifier::symbolic {

namespace {

// A step that falsifies a clause: the clause, and the structure before and after it.
struct StepFailure {
  std::size_t clause = 0;
  std::vector<bool> before, after;  // per design cell
};

// The circuit's gates cofactored on one site code (SiteSplit.h): every gate that reads a site
// input, simplified by constant propagation and a∧1 = a, a∧a = a, a∧¬a = 0 over the simplified
// operands. A gate that survives keeps its variable, with the simplified operands.
class Cofactor {
 public:
  explicit Cofactor(const Aig& g, const std::vector<Lit>& siteInputs) : g_(g), site_(siteInputs) {
    const std::size_t vars = g.maxVar() + 1;
    dep_.assign(vars, false);
    simp_.assign(vars, kFalse);
    keptA_.assign(vars, kFalse);
    keptB_.assign(vars, kFalse);
    for (Lit s : site_) dep_[varOf(s)] = true;
    for (std::uint32_t v = static_cast<std::uint32_t>(1 + g.inputCount() + g.latchCount());
         v <= g.maxVar(); ++v) {
      const Aig::Gate& gate = g.gateOf(v);
      if (dep_[varOf(gate.a)] || dep_[varOf(gate.b)]) dep_[v] = true, gates_.push_back(v);
    }
  }

  std::size_t codes() const { return std::size_t{1} << site_.size(); }

  // With `refused`, also that literal (one that reads no site input) taken as false: what the
  // step does when the site is not attachable.
  void simplify(std::size_t code, Lit refused = kFalse) {
    for (std::size_t b = 0; b < site_.size(); ++b)
      simp_[varOf(site_[b])] = ((code >> b) & 1u) ? kTrue : kFalse;
    const auto operand = [&](Lit l) {
      if (varOf(refused) != 0 && varOf(l) == varOf(refused)) return kFalse ^ ((l ^ refused) & 1u);
      return of(l);
    };
    for (const std::uint32_t v : gates_) {
      const Aig::Gate& gate = g_.gateOf(v);
      Lit a = operand(gate.a), b = operand(gate.b);
      if (a < b) std::swap(a, b);
      Lit r;
      if (b == kFalse || a == negate(b)) {
        r = kFalse;
      } else if (b == kTrue || a == b) {
        r = a;
      } else {
        r = 2 * v;
        keptA_[v] = a, keptB_[v] = b;
      }
      simp_[v] = r;
    }
  }

  // The simplified literal (for the code last simplified): a constant, a literal of a variable
  // that reads no site input, or of a gate that survived.
  Lit of(Lit l) const { return dep_[varOf(l)] ? simp_[varOf(l)] ^ (l & 1u) : l; }
  bool readsSite(std::uint32_t v) const { return dep_[v]; }
  // The simplified operands of a gate that reads the site and survived.
  std::pair<Lit, Lit> operands(std::uint32_t v) const { return {keptA_[v], keptB_[v]}; }

 private:
  const Aig& g_;
  std::vector<Lit> site_;
  std::vector<bool> dep_;
  std::vector<std::uint32_t> gates_;  // the gates that read a site input, ascending
  std::vector<Lit> simp_, keptA_, keptB_;
};

// What the invariant says of the circuit: each state variable's circuit literal, and the face
// bits that the hypothesis (the clauses assumed before the step) makes equal to a term over the
// cells: (¬b ∨ u) and (b ∨ ¬u) with u a cell or a definition over cells alone.
struct Reading {
  Reading(const Circuit& c, const Invariant& inv, const std::vector<bool>& holds)
      : inv(inv), holds(holds) {
    const std::size_t cells = inv.cells, vars = inv.vars();
    stateAig.assign(vars, kFalse);
    cellOf.assign(vars, 0);
    for (std::size_t i = 0; i < cells; ++i) {
      stateAig[i] = c.block[i];
      cellOf[i] = i;
      for (int d = 0; d < 4; ++d)
        for (int b = 0; b < 2; ++b) {
          const std::size_t k = cells + 8 * i + 2 * d + b;
          cellOf[k] = i;
          if (!c.face.empty()) stateAig[k] = c.face[i][d][b];
        }
    }
    latchState.assign(c.aig.latchCount(), 0);
    for (std::size_t k = 0; k < vars; ++k)
      if (stateAig[k] != kFalse && stateAig[k] != kTrue)
        latchState[varOf(stateAig[k]) - 1 - c.aig.inputCount()] = k;
    const std::size_t defs = inv.defs.size();
    std::vector<bool> cellOnly(defs, false);
    const auto onCells = [&](Term t) {
      return t.ref < cells || (t.ref >= vars && cellOnly[t.ref - vars]);
    };
    for (std::size_t d = 0; d < defs; ++d)
      cellOnly[d] = std::all_of(inv.defs[d].args.begin(), inv.defs[d].args.end(), onCells);
    // For a two-term clause of a face bit (with a latch) and a term over cells: which is which.
    const auto split = [&](const std::vector<Term>& cl, Term& b, Term& u) {
      if (cl.size() != 2) return false;
      for (int k = 0; k < 2; ++k) {
        b = cl[k], u = cl[1 - k];
        if (b.ref >= cells && b.ref < vars && stateAig[b.ref] != kFalse && onCells(u)) return true;
      }
      return false;
    };
    std::vector<std::vector<Term>> implied(vars);  // per face bit b: the u of (¬b ∨ u)
    for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
      Term b, u;
      if (holds[j] && split(inv.clauses[j], b, u) && b.negated) implied[b.ref].push_back(u);
    }
    equal.assign(vars, std::nullopt);
    for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
      Term b, u;
      if (!holds[j] || !split(inv.clauses[j], b, u) || b.negated || equal[b.ref]) continue;
      for (const Term w : implied[b.ref])
        if (w.ref == u.ref && w.negated != u.negated) {
          equal[b.ref] = w;  // (¬b ∨ w) and (b ∨ ¬w)
          break;
        }
    }
    // The two clauses of each equality: tautologies once b is its term.
    defining.assign(inv.clauses.size(), false);
    definingBit.assign(inv.clauses.size(), 0);
    for (std::size_t j = 0; j < inv.clauses.size(); ++j) {
      Term b, u;
      if (holds[j] && split(inv.clauses[j], b, u) && equal[b.ref] && equal[b.ref]->ref == u.ref &&
          (u.negated == equal[b.ref]->negated) == b.negated)
        defining[j] = true, definingBit[j] = b.ref;
    }
  }

  const Invariant& inv;
  const std::vector<bool>& holds;
  std::vector<Lit> stateAig;               // per state variable; kFalse/kTrue: a constant
  std::vector<std::size_t> cellOf;         // per state variable: its cell
  std::vector<std::size_t> latchState;     // per latch: its state variable
  std::vector<std::optional<Term>> equal;  // per state variable: the term over cells it equals
  std::vector<bool> defining;              // per clause: one of the two clauses of an equality
  std::vector<std::size_t> definingBit;    // ... and the face bit it is of
};

// One solver's encoding of the state before a step and of one code's step after it, over a
// scope of cells. With every cell in scope it is exact: the hypothesis, every definition, the
// circuit. With fewer, only definitions whose state variables are in scope are encoded, and
// only hypothesis clauses all of whose state variables are; every other definition and every
// state variable outside is a free variable. That is a weakening (fewer constraints, never
// other ones): an UNSAT answer holds for the exact question, a SAT one must be asked again
// exactly.
class Frame {
 public:
  Frame(const Circuit& c, const Reading& r, const Cofactor& cof)
      : c_(c), g_(c.aig), r_(r), inv_(r.inv), cof_(cof) {
    const std::size_t vars = g_.maxVar() + 1;
    aigLit_.assign(vars, 0), aigStamp_.assign(vars, 0);
    codeLit_.assign(vars, 0), codeStamp_.assign(vars, 0);
    stateLit_.assign(inv_.vars(), 0), stateStamp_.assign(inv_.vars(), 0);
    defLit_.assign(inv_.defs.size(), 0), defStamp_.assign(inv_.defs.size(), 0);
  }

  // A new solver and scope (nullptr: every cell) for the frame before the step; forgets every
  // literal.
  void rescope(CaDiCaL::Solver& s, Cnf& cnf, const std::vector<bool>* scope) {
    s_ = &s, cnf_ = &cnf;
    scope_ = scope;
    ++frame_;
    ++code_;
  }
  // The next code's step (after Cofactor::simplify): forgets the step's literals.
  void nextCode() { ++code_; }

  bool inScope(std::size_t stateVar) const {
    return scope_ == nullptr || (*scope_)[r_.cellOf[stateVar]];
  }
  bool defined(std::size_t d) const {
    if (scope_ == nullptr) return true;
    for (Term t : inv_.defs[d].args)
      if (t.ref < inv_.vars() && !inScope(t.ref)) return false;
    return true;
  }

  int state(std::size_t k) {
    if (stateStamp_[k] == frame_) return stateLit_[k];
    const Lit l = r_.stateAig[k];
    int x;
    if (l == kTrue || l == kFalse) {
      x = l == kTrue ? cnf_->trueLit() : -cnf_->trueLit();
    } else if (k >= inv_.cells && r_.equal[k] && inScope(k)) {
      x = term(*r_.equal[k]);
    } else {
      x = cnf_->fresh();
    }
    stateStamp_[k] = frame_, stateLit_[k] = x;
    return x;
  }

  int term(Term t) {
    const int x = t.ref < inv_.vars() ? state(t.ref) : def(t.ref - inv_.vars());
    return t.negated ? -x : x;
  }

  // A literal of the frame before the step or, simplified, of the current code's step.
  int lit(Lit l) {
    const std::uint32_t root = varOf(l);
    if (!ready(root)) {
      stack_.assign(1, root);
      while (!stack_.empty()) {
        const std::uint32_t u = stack_.back();
        if (ready(u)) {
          stack_.pop_back();
          continue;
        }
        if (!g_.isGate(u)) {
          if (cof_.readsSite(u))
            throw std::logic_error("site split: a site input outside its code");
          const bool latch = u > g_.inputCount();
          set(u, latch ? state(r_.latchState[u - 1 - g_.inputCount()]) : cnf_->fresh());
          stack_.pop_back();
          continue;
        }
        const auto [a, b] =
            cof_.readsSite(u) ? cof_.operands(u) : std::pair{g_.gateOf(u).a, g_.gateOf(u).b};
        const bool waitA = !ready(varOf(a)), waitB = !ready(varOf(b));
        if (waitA) stack_.push_back(varOf(a));
        if (waitB) stack_.push_back(varOf(b));
        if (waitA || waitB) continue;
        set(u, gate(true, {readyLit(a), readyLit(b)}, cof_.readsSite(u)));
        stack_.pop_back();
      }
    }
    return readyLit(l);
  }

  // Adds the hypothesis clauses in scope (all of whose state variables are in scope, and one at
  // least a state variable or an encoded definition), tautologies left out.
  void addHypothesis() {
    std::vector<int> lits;
    for (std::size_t j = 0; j < inv_.clauses.size(); ++j) {
      if (!r_.holds[j] || r_.defining[j]) continue;
      bool in = true, anchored = scope_ == nullptr;
      for (Term t : inv_.clauses[j]) {
        if (t.ref < inv_.vars()) {
          in = in && inScope(t.ref);
          anchored = true;
        } else {
          anchored = anchored || defined(t.ref - inv_.vars());
        }
      }
      if (!in || !anchored) continue;
      lits.clear();
      for (Term t : inv_.clauses[j]) lits.push_back(term(t));
      bool tautology = false;
      for (int a : lits)
        for (int b : lits) tautology = tautology || a == -b;
      if (tautology) continue;
      for (int a : lits) s_->add(a);
      s_->add(0);
    }
  }

 private:
  int def(std::size_t root) {
    if (defStamp_[root] == frame_) return defLit_[root];
    // Arguments first, without recursion (the interval chains are as deep as a run is long).
    std::vector<std::size_t> stack{root};
    while (!stack.empty()) {
      const std::size_t d = stack.back();
      if (defStamp_[d] == frame_) {
        stack.pop_back();
        continue;
      }
      int x;
      if (!defined(d)) {
        x = cnf_->fresh();
      } else {
        bool wait = false;
        for (Term t : inv_.defs[d].args)
          if (t.ref >= inv_.vars() && defStamp_[t.ref - inv_.vars()] != frame_)
            stack.push_back(t.ref - inv_.vars()), wait = true;
        if (wait) continue;
        x = tseitin(inv_.defs[d], [&](Term t) { return term(t); });
      }
      defStamp_[d] = frame_, defLit_[d] = x;
      stack.pop_back();
    }
    return defLit_[root];
  }

 public:
  // A definition's Tseitin encoding over the given literals of its arguments.
  template <class TermLit>
  int tseitin(const Definition& d, TermLit&& lit) {
    // The arguments first: encoding one may encode further definitions.
    std::vector<int> args;
    args.reserve(d.args.size());
    for (Term t : d.args) args.push_back(lit(t));
    return gate(d.conjunction, args);
  }
  // A fresh literal equal to the disjunction (or the conjunction) of `args`; with `step`, its
  // clauses are the current code's (under its guard).
  int gate(bool conjunction, const std::vector<int>& args, bool step = false) {
    const int sign = conjunction ? -1 : 1;
    const int o = cnf_->fresh();
    const int g = step ? guard_ : 0;
    for (int a : args) {
      if (g) s_->add(-g);
      s_->add(-sign * a), s_->add(sign * o), s_->add(0);
    }
    if (g) s_->add(-g);
    s_->add(-sign * o);
    for (int a : args) s_->add(sign * a);
    s_->add(0);
    return o;
  }
  void clause(const std::vector<int>& lits) {
    for (int a : lits) s_->add(a);
    s_->add(0);
  }
  // A clause of the current code's step (under its guard).
  void stepClause(const std::vector<int>& lits) {
    if (guard_) s_->add(-guard_);
    for (int a : lits) s_->add(a);
    s_->add(0);
  }
  // The literal that the current code's step clauses are conditioned on (0: none). A solver
  // that asks one code after another assumes the guard of the code it asks and then makes it
  // false for good, so that the clauses of codes done are satisfied and collected.
  void setGuard(int g) { guard_ = g; }

 private:
  bool ready(std::uint32_t v) const {
    return v == 0 || (cof_.readsSite(v) ? codeStamp_[v] == code_ : aigStamp_[v] == frame_);
  }
  void set(std::uint32_t v, int x) {
    if (cof_.readsSite(v))
      codeStamp_[v] = code_, codeLit_[v] = x;
    else
      aigStamp_[v] = frame_, aigLit_[v] = x;
  }
  int readyLit(Lit l) const {
    const std::uint32_t v = varOf(l);
    const int x = v == 0 ? -cnf_->trueLit() : cof_.readsSite(v) ? codeLit_[v] : aigLit_[v];
    return isNegated(l) ? -x : x;
  }

  const Circuit& c_;
  const Aig& g_;
  const Reading& r_;
  const Invariant& inv_;
  const Cofactor& cof_;
  CaDiCaL::Solver* s_ = nullptr;
  Cnf* cnf_ = nullptr;
  const std::vector<bool>* scope_ = nullptr;
  std::uint32_t frame_ = 1, code_ = 1;
  int guard_ = 0;
  std::vector<int> aigLit_, codeLit_, stateLit_, defLit_;
  std::vector<std::uint32_t> aigStamp_, codeStamp_, stateStamp_, defStamp_;
  std::vector<std::uint32_t> stack_;
};

// A solver and its Cnf, with a Frame for it: the exact question's own, or one shared by the
// small solvers of one code after another (its tables are as large as the circuit, and are
// forgotten by stamps rather than cleared). A small solver is freed at once, even when the
// engines' objects are kept until the exit (verifier/symbolic/Disposal.h): a few hundred of
// them are made one after another.
struct Query {
  Query(Frame& fr, Deadline& deadline, CaDiCaL::Terminator& terminator,
        const std::vector<bool>* scope, bool keep)
      : owner(keep ? makeDisposable<CaDiCaL::Solver>() : nullptr),
        small(keep ? nullptr : std::make_unique<CaDiCaL::Solver>()),
        solver(keep ? *owner : *small),
        cnf(solver, &deadline),
        frame(fr) {
    solver.connect_terminator(&terminator);
    // Nothing on stdout (the CLI's JSON is there): a unit that the root falsifies, which a
    // small solver may be given, is otherwise reported there.
    solver.set("quiet", 1);
    frame.rescope(solver, cnf, scope);
  }
  Disposable<CaDiCaL::Solver> owner;
  std::unique_ptr<CaDiCaL::Solver> small;
  CaDiCaL::Solver& solver;
  Cnf cnf;
  Frame& frame;
};

// The deadline, or another thread's request to stop (set when its answer is no longer needed),
// as one terminator.
class StopOrDeadline : public CaDiCaL::Terminator {
 public:
  StopOrDeadline(Deadline& deadline, const std::atomic<bool>& stop)
      : deadline_(deadline), stop_(stop) {}
  bool terminate() override { return stop_.load() || deadline_.terminate(); }

 private:
  Deadline& deadline_;
  const std::atomic<bool>& stop_;
};

// The site-by-site questions about one invariant and one hypothesis (SiteSplit.h). Each code's
// step is asked first in a small solver whose scope is the lines through the site and its four
// neighbours (where an attachment changes what a protocol's faces and the cell templates say),
// and only when that finds a step, again in the exact solver (built on first use), which holds
// the whole frame before the step once for every code.
class SiteQuestions {
 public:
  // With `terminator`, every SAT call stops when it says so (it must also honour the deadline);
  // without, when the deadline does.
  SiteQuestions(const Circuit& c, const geometry::ShapeMap& design, const Invariant& inv,
                const std::vector<bool>& hypothesis, Deadline& deadline,
                CaDiCaL::Terminator* terminator = nullptr)
      : c_(c),
        design_(design),
        inv_(inv),
        deadline_(deadline),
        terminator_(terminator != nullptr ? *terminator : deadline.terminator()),
        reading_(c, inv, hypothesis),
        cof_(c.aig, c.siteInputs),
        localFrame_(c, reading_, cof_) {}

  std::size_t satCalls() const { return satCalls_; }
  std::size_t exactCodes() const { return exactCodes_; }

  // Every clause j with asked[j] that a step from a state satisfying the hypothesis falsifies,
  // each with one such step, appended to `failures`. False when stopped. Only the codes first,
  // first + stride, ... are asked (the others are other threads' share, SiteSplit.h).
  // With `stop`, also ends (true) as soon as that is set, by another thread; with
  // `endAtFailure`, sets it once a code of its own has a failing step (the failures of that code
  // are all in `failures`). With `next`, the codes asked are instead those it hands out
  // (fetch_add, shared with other threads), until it hands out one past the last.
  bool failingSteps(std::vector<bool> asked, std::vector<StepFailure>& failures,
                    std::size_t first = 0, std::size_t stride = 1,
                    std::atomic<bool>* stop = nullptr, bool endAtFailure = false,
                    std::atomic<std::size_t>* next = nullptr) {
    const std::size_t vars = inv_.vars(), defs = inv_.defs.size();
    std::vector<Lit> nextOf(vars);
    std::vector<bool> stateChanged(vars), defChanged(defs);
    std::vector<std::size_t> touched;
    std::vector<bool> scope(design_.size());
    const auto handOut = [&](std::size_t code) {
      return next ? next->fetch_add(1) : code + stride;
    };
    for (std::size_t code = next ? handOut(0) : first; code < cof_.codes(); code = handOut(code)) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) return true;
      deadline_.poll();
      const Lit attaches = attachesOnly(code);
      cof_.simplify(code);
      for (std::size_t k = 0; k < vars; ++k) {
        const Lit now = reading_.stateAig[k];
        stateChanged[k] = false;
        if (now == kFalse || now == kTrue) continue;
        nextOf[k] = cof_.of(c_.aig.latch(varOf(now) - 1 - c_.aig.inputCount()).next);
        stateChanged[k] = nextOf[k] != now;
      }
      const auto changed = [&](Term t) {
        return t.ref < vars ? bool(stateChanged[t.ref]) : bool(defChanged[t.ref - vars]);
      };
      for (std::size_t d = 0; d < defs; ++d)
        defChanged[d] = std::any_of(inv_.defs[d].args.begin(), inv_.defs[d].args.end(), changed);
      touched.clear();
      for (std::size_t j = 0; j < inv_.clauses.size(); ++j)
        if (asked[j] && std::any_of(inv_.clauses[j].begin(), inv_.clauses[j].end(), changed))
          touched.push_back(j);
      if (touched.empty()) continue;
      // The scope: the lines (rows and columns of the design) through the site and its
      // neighbours.
      if (code < design_.size()) {
        const geometry::Cell at = design_.cells()[code];
        for (std::size_t i = 0; i < design_.size(); ++i) {
          const geometry::Cell x = design_.cells()[i];
          scope[i] = std::abs(x.x - at.x) <= 1 || std::abs(x.y - at.y) <= 1;
        }
        Query local(localFrame_, deadline_, terminator_, &scope, false);
        const int res =
            ask(local, touched, stateChanged, defChanged, nextOf, attaches, nullptr, nullptr);
        if (res == 0) return false;
        if (res == 20) continue;
      }
      ++exactCodes_;
      if (!exact_) {
        exactFrame_.emplace(c_, reading_, cof_);
        exact_.emplace(*exactFrame_, deadline_, terminator_, nullptr, true);
        exact_->frame.addHypothesis();
      }
      exact_->frame.nextCode();
      const int res =
          ask(*exact_, touched, stateChanged, defChanged, nextOf, attaches, &asked, &failures);
      if (res == 0) return false;
      if (endAtFailure && !failures.empty()) {
        if (stop != nullptr) stop->store(true);
        return true;
      }
    }
    return true;
  }

  // Whether a state satisfying the hypothesis is blocked, trapped or a dead end (the first of
  // these that one is, in that order), "" when none is; nullopt when stopped. `state` receives
  // that state's cells. Each in a solver of its own, with the frame of its cone.
  std::optional<std::string> badAllowed(std::vector<bool>& state) {
    const std::pair<Lit, const char*> kinds[] = {
        {c_.blocked, "blocked"}, {c_.trapped, "trapped"}, {c_.deadEnd, "dead_end"}};
    for (const auto& [root, kind] : kinds) {
      if (cof_.readsSite(varOf(root)))
        throw std::logic_error("site split: a property reads the site");
      Query q(localFrame_, deadline_, terminator_, nullptr, true);
      const int l = q.frame.lit(root);
      q.frame.addHypothesis();
      q.solver.assume(l);
      ++satCalls_;
      const int res = q.solver.solve();
      if (res == 0) return std::nullopt;
      if (res == 20) continue;
      state.assign(inv_.cells, false);
      for (std::size_t i = 0; i < inv_.cells; ++i)
        state[i] = Cnf::isTrue(q.solver, q.frame.state(i));
      return std::string(kind);
    }
    return std::string();
  }

 private:
  // Asks whether a step of the current code falsifies a clause of `touched` (0 stopped, 10 a
  // step found, 20 none). With `asked`, finds them all: every clause a step falsifies is
  // recorded in `failures` and left out of `asked`, and the rest asked again.
  // With `attaches` (not kFalse), only the steps in which that literal of the state before
  // holds are asked (attachesOnly: the others change nothing).
  int ask(Query& q, std::vector<std::size_t> touched, const std::vector<bool>& stateChanged,
          const std::vector<bool>& defChanged, const std::vector<Lit>& nextOf, Lit attaches,
          std::vector<bool>* asked, std::vector<StepFailure>* failures, bool persistent = false) {
    Frame& fr = q.frame;
    // A single-use solver takes it as a unit, so that what it implies is propagated once at the
    // root and not again for every clause asked (as an assumption it cost twice the time on a
    // 2 x 200 rectangle); the exact solver, which asks one code after another, assumes it.
    const int condition = attaches == kFalse ? 0 : fr.lit(attaches);
    if (condition != 0 && asked == nullptr) fr.clause({condition});
    const std::size_t vars = inv_.vars(), defs = inv_.defs.size();
    // The state after the step: what changed, as the code's simplified next states.
    nxtState_.assign(vars, 0);
    nxtDef_.assign(defs, 0);
    const auto nxtTerm = [&](Term t) -> int {
      int x;
      if (t.ref < vars) {
        if (!stateChanged[t.ref]) {
          x = fr.state(t.ref);
        } else {
          if (nxtState_[t.ref] == 0) nxtState_[t.ref] = fr.lit(nextOf[t.ref]);
          x = nxtState_[t.ref];
        }
      } else {
        const std::size_t d = t.ref - vars;
        x = defChanged[d] ? nxtDef_[d] : fr.term({t.ref, false});
      }
      return t.negated ? -x : x;
    };
    // A definition some of whose arguments change is, after the step, the same gate over the
    // arguments that keep their value (R, over their literals before the step) and the changed
    // ones after it. R is tied to the definition before the step by the two clauses that hold
    // of it (for an or: R implies it, and it implies R or a changed argument before the step),
    // so that the solver meets the unchanged part of a long run as one literal, not as a case
    // split over its cells.
    std::vector<int> same, before, after;
    for (std::size_t d = 0; d < defs; ++d) {
      if (!defChanged[d]) continue;
      const Definition& def = inv_.defs[d];
      same.clear(), before.clear(), after.clear();
      for (Term t : def.args)
        if (t.ref < vars ? stateChanged[t.ref] : defChanged[t.ref - vars])
          before.push_back(fr.term(t)), after.push_back(nxtTerm(t));
        else
          same.push_back(fr.term(t));
      if (same.size() < 2) {
        same.insert(same.end(), after.begin(), after.end());
        nxtDef_[d] = fr.gate(def.conjunction, same, true);
        continue;
      }
      const int sign = def.conjunction ? -1 : 1;
      const int r = fr.gate(def.conjunction, same, true);
      const int was = fr.term({static_cast<std::uint32_t>(vars + d), false});
      fr.stepClause({-sign * r, sign * was});
      std::vector<int> back{-sign * was, sign * r};
      for (int b : before) back.push_back(sign * b);
      fr.stepClause(back);
      after.push_back(r);
      nxtDef_[d] = fr.gate(def.conjunction, after, true);
    }
    std::vector<int> f(touched.size());
    for (std::size_t k = 0; k < touched.size(); ++k) {
      const std::size_t j = touched[k];
      f[k] = q.cnf.fresh();
      for (Term t : inv_.clauses[j]) fr.stepClause({-f[k], -nxtTerm(t)});
    }
    if (asked == nullptr) {
      // The hypothesis in scope, and the touched clauses before the step in any case: a clause
      // whose terms keep their value holds after the step only because it held before.
      if (!persistent) fr.addHypothesis();
      for (const std::size_t j : touched) {
        // The literals first: encoding a term may add a definition's clauses.
        std::vector<int> lits;
        for (Term t : inv_.clauses[j]) lits.push_back(fr.term(t));
        fr.clause(lits);
      }
    }
    for (;;) {
      for (const int x : f) q.solver.constrain(x);
      q.solver.constrain(0);
      if (condition != 0 && asked != nullptr) q.solver.assume(condition);
      ++satCalls_;
      const int res = q.solver.solve();
      if (res != 10 || asked == nullptr) return res;
      std::vector<bool> before(inv_.cells), after(inv_.cells);
      for (std::size_t i = 0; i < inv_.cells; ++i)
        before[i] = Cnf::isTrue(q.solver, fr.state(i)),
        after[i] = Cnf::isTrue(q.solver, nxtTerm(inv_.cell(i)));
      std::size_t kept = 0;
      for (std::size_t k = 0; k < touched.size(); ++k) {
        const std::size_t j = touched[k];
        const bool holds = std::any_of(inv_.clauses[j].begin(), inv_.clauses[j].end(),
                                       [&](Term t) { return Cnf::isTrue(q.solver, nxtTerm(t)); });
        if (holds) {
          touched[kept] = j, f[kept] = f[k], ++kept;
        } else {
          (*asked)[j] = false;
          failures->push_back({j, before, after});
        }
      }
      if (kept == touched.size())
        throw std::logic_error("site split: a failing step falsified no clause");
      touched.resize(kept), f.resize(kept);
      if (touched.empty()) return 10;
    }
  }

  // The literal attachable(site) of `code`'s site when the step of that code changes no state
  // variable wherever it is false, which the cofactor with it taken as false shows (every
  // latch's next state simplifies to the latch); kFalse where that is not shown (the code
  // names no cell, the literal is a constant or reads the site, or some next state is not the
  // latch). The steps it excludes falsify no clause that held before them, so asking only the
  // steps in which it holds gives the same answers: a shortcut, never a weakening.
  Lit attachesOnly(std::size_t code) {
    if (code >= design_.size() || code >= c_.attachable.size()) return kFalse;
    const Lit a = c_.attachable[code];
    if (varOf(a) == 0 || cof_.readsSite(varOf(a))) return kFalse;
    cof_.simplify(code, a);
    const Aig& g = c_.aig;
    for (std::size_t l = 0; l < g.latchCount(); ++l)
      if (cof_.of(g.latch(l).next) != g.latchLit(l)) return kFalse;
    return a;
  }

  const Circuit& c_;
  const geometry::ShapeMap& design_;
  const Invariant& inv_;
  Deadline& deadline_;
  CaDiCaL::Terminator& terminator_;
  Reading reading_;
  Cofactor cof_;
  Frame localFrame_;
  std::optional<Frame> exactFrame_;
  std::optional<Query> exact_;
  std::vector<int> nxtState_, nxtDef_;
  std::size_t satCalls_ = 0, exactCodes_ = 0;
};

// Runs work(0) on the calling thread and work(1) ... work(n - 1) on threads of their own, then
// rethrows the first exception a share recorded in `thrown` (the shares catch their own, so that
// one share's limit can stop the others through `stop`). A thread the system refuses ends the
// round with that error, after `stop` has ended the shares already running: every share must be
// asked, none is left out.
void onThreads(std::size_t n, std::atomic<bool>& stop, const std::function<void(std::size_t)>& work,
               const std::vector<std::exception_ptr>& thrown) {
  std::vector<std::thread> helpers;
  try {
    for (std::size_t t = 1; t < n; ++t) helpers.emplace_back(work, t);
  } catch (...) {
    stop = true;
    for (std::thread& h : helpers) h.join();
    throw;
  }
  work(0);
  for (std::thread& h : helpers) h.join();
  for (const std::exception_ptr& e : thrown)
    if (e) std::rethrow_exception(e);
}

// One round of the site-by-site questions, asked by `threads` SiteQuestions at once, thread t
// on the codes t, t + threads, ... (sites near the marker and far from it differ tenfold in
// cost; interleaved, each thread gets both alike). Which clauses fail does not depend on the
// threads: each code's step falsifies a clause or not, and every thread records every failing
// clause of its codes that an earlier code of its own has not (the steps recorded may differ).
// With firstFailure, the round ends at the first code with a failing step that any thread
// finds. An exception of one thread (a limit, memory) stops the others and is rethrown here.
struct Round {
  std::vector<std::unique_ptr<SiteQuestions>> questions;  // [0]: the calling thread's
  std::vector<StepFailure> failures;
  bool done = false;  // false: a limit stopped it
  std::size_t satCalls = 0, exactCodes = 0;
};

Round askRound(const Circuit& circuit, const geometry::ShapeMap& design, const Invariant& inv,
               const std::vector<bool>& active, Deadline& deadline, unsigned threads,
               bool firstFailure) {
  const std::size_t codes = std::size_t{1} << circuit.siteInputs.size();
  const std::size_t n = std::clamp<std::size_t>(threads, 1, codes);
  Round r;
  r.questions.resize(n);
  std::vector<std::vector<StepFailure>> found(n);
  std::vector<char> done(n, 0);
  std::vector<std::exception_ptr> thrown(n);
  std::atomic<bool> stop{false};
  const auto work = [&](std::size_t t) {
    try {
      r.questions[t] = std::make_unique<SiteQuestions>(circuit, design, inv, active, deadline);
      done[t] = r.questions[t]->failingSteps(active, found[t], t, n, n > 1 ? &stop : nullptr,
                                             firstFailure);
    } catch (...) {
      thrown[t] = std::current_exception();
    }
    if (!done[t]) stop = true;  // a limit or an exception: the others end too
  };
  onThreads(n, stop, work, thrown);
  r.done = std::all_of(done.begin(), done.end(), [](char d) { return d != 0; });
  for (std::size_t t = 0; t < n; ++t) {
    r.satCalls += r.questions[t]->satCalls();
    r.exactCodes += r.questions[t]->exactCodes();
    for (StepFailure& f : found[t]) r.failures.push_back(std::move(f));
  }
  // A clause that fails in the codes of two threads is recorded by both: once (the first
  // thread's step), so that the count is the same for any number of threads.
  std::stable_sort(r.failures.begin(), r.failures.end(),
                   [](const StepFailure& a, const StepFailure& b) { return a.clause < b.clause; });
  r.failures.erase(std::unique(r.failures.begin(), r.failures.end(),
                               [](const StepFailure& a, const StepFailure& b) {
                                 return a.clause == b.clause;
                               }),
                   r.failures.end());
  return r;
}

Limit limitOf(const Deadline& deadline) {
  if (deadline.limit() != Limit::None) return deadline.limit();
  return interruptRequested() ? Limit::Interrupted : Limit::Time;
}

// A check's step question and bad-state questions on `threads` threads at once
// (checkInvariantSiteBySite): the threads take the site codes one at a time from a shared
// counter, and the first to start asks blocked, trapped and dead end before its codes, in
// solvers that a failing step stops. Which thread asks what depends on their pace; whether some
// step fails, and the bad-state answer where none does, do not.
struct CheckRound {
  bool stepFails = false;
  bool done = false;               // false: a limit stopped it
  std::optional<std::string> bad;  // where no step fails: badAllowed's answer (nullopt: stopped)
  std::vector<bool> badState;
};

CheckRound askCheckRound(const Circuit& circuit, const geometry::ShapeMap& design,
                         const Invariant& inv, const std::vector<bool>& all, Deadline& deadline,
                         unsigned threads) {
  const std::size_t n = std::max<std::size_t>(threads, 1);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false}, badTaken{false};
  StopOrDeadline stopOrDeadline(deadline, stop);
  CheckRound r;
  std::vector<char> done(n, 0), failed(n, 0);
  std::vector<std::exception_ptr> thrown(n);
  std::exception_ptr badThrown;
  const auto work = [&](std::size_t t) {
    try {
      if (!badTaken.exchange(true)) {
        try {
          // Its own solvers, so that a failing step found by another thread stops them.
          SiteQuestions q(circuit, design, inv, all, deadline, &stopOrDeadline);
          r.bad = q.badAllowed(r.badState);
        } catch (const LimitReached&) {
          badThrown = std::current_exception();
        }
      }
      SiteQuestions q(circuit, design, inv, all, deadline);
      std::vector<StepFailure> failures;
      done[t] = q.failingSteps(all, failures, 0, 1, &stop, true, &next);
      failed[t] = !failures.empty();
    } catch (...) {
      thrown[t] = std::current_exception();
    }
    if (!done[t] || failed[t]) stop = true;  // a failing step, a limit or an error: all end
  };
  onThreads(n, stop, work, thrown);
  r.stepFails = std::any_of(failed.begin(), failed.end(), [](char f) { return f != 0; });
  r.done = std::all_of(done.begin(), done.end(), [](char d) { return d != 0; });
  if (!r.stepFails && badThrown) std::rethrow_exception(badThrown);
  return r;
}

}  // namespace

CertificateCheck checkInvariantSiteBySite(const Circuit& circuit, const geometry::ShapeMap& design,
                                          const Invariant& inv, Deadline& deadline,
                                          unsigned threads) {
  CertificateCheck r;
  if (!holdsInitially(circuit, design, inv, r)) return r;
  try {
    const std::vector<bool> all(inv.clauses.size(), true);
    // Safety does not depend on consecution: its hypothesis is every clause, known before any
    // step is asked. So with more than one thread it is asked at once, by the first thread
    // while the others take the site codes (askCheckRound), and stopped unanswered when a step
    // fails (that failure is the answer, as when the two are asked in turn). The prover's final
    // questions cannot start this early: their hypothesis is what survives its step questions.
    std::unique_ptr<SiteQuestions> shared;
    std::optional<std::string> bad;
    std::vector<bool> state;
    bool badAsked = false;
    if (threads > 1) {
      CheckRound round = askCheckRound(circuit, design, inv, all, deadline, threads);
      if (!round.stepFails) {
        if (!round.done) throw std::runtime_error("time-limit");
        bad = std::move(round.bad);
        state = std::move(round.badState);
        badAsked = true;
      }
    }
    std::vector<StepFailure> failures;
    if (!badAsked) {
      shared = std::make_unique<SiteQuestions>(circuit, design, inv, all, deadline);
      if (!shared->failingSteps(all, failures)) throw std::runtime_error("time-limit");
    }
    if (!failures.empty()) {
      // Every failing clause was found: the first of them is the one asked first in turn.
      const StepFailure& first = *std::min_element(
          failures.begin(), failures.end(),
          [](const StepFailure& a, const StepFailure& b) { return a.clause < b.clause; });
      r.failed = "step";
      r.clause = first.clause;
      r.state = heldCells(design, first.before);
      for (std::size_t i = 0; i < design.size(); ++i)
        if (first.after[i] && !first.before[i]) r.site = design.cells()[i];
      return r;
    }
    if (!badAsked) bad = shared->badAllowed(state);
    if (!bad) throw std::runtime_error("time-limit");
    if (!bad->empty()) {
      r.failed = "bad";
      r.badKind = *bad;
      r.state = heldCells(design, state);
      return r;
    }
  } catch (const LimitReached&) {
    throw std::runtime_error("time-limit");
  }
  r.holds = true;
  return r;
}

namespace {

InductionResult siteBySite(const Circuit& circuit, const geometry::ShapeMap& design,
                           const Invariant& candidates, Deadline& deadline,
                           const std::function<void(const std::string&)>& progress,
                           std::size_t maxRounds, unsigned threads, bool firstFailure) {
  InductionResult result;
  result.candidates = candidates.clauses.size();
  try {
    std::vector<bool> active = clausesInitiallyTrue(circuit, candidates);
    for (;;) {
      ++result.rounds;
      Round round = askRound(circuit, design, candidates, active, deadline, threads, firstFailure);
      result.satCalls += round.satCalls;
      if (!round.done) {
        result.status = InductionResult::Status::Limit;
        result.limit = limitOf(deadline);
        return result;
      }
      const std::vector<StepFailure>& failures = round.failures;
      const std::size_t standing =
          static_cast<std::size_t>(std::count(active.begin(), active.end(), true));
      if (firstFailure && !failures.empty()) {
        // Where the codes ended depends on the threads' pace: no counts but the candidates'.
        if (progress)
          progress("induction site by site, round " + std::to_string(result.rounds) + ": " +
                   std::to_string(standing) +
                   " candidates, a step falsifies one: stopped at the first such step");
        result.status = InductionResult::Status::NotProved;
        result.reason = "a step falsifies one of the " + std::to_string(standing) + " candidates";
        return result;
      }
      if (progress)
        progress("induction site by site, round " + std::to_string(result.rounds) + ": " +
                 std::to_string(standing) + " candidates, " + std::to_string(failures.size()) +
                 " dropped (" + std::to_string(round.exactCodes) + " of the " +
                 std::to_string(std::size_t{1} << circuit.siteInputs.size()) +
                 " site codes asked on the whole frame)");
      if (!failures.empty()) {
        for (const StepFailure& f : failures) active[f.clause] = false;
        if (maxRounds != 0 && result.rounds >= maxRounds) {
          result.status = InductionResult::Status::NotProved;
          result.reason = std::to_string(failures.size()) + " of the " + std::to_string(standing) +
                          " candidates are not inductive";
          return result;
        }
        continue;
      }
      Invariant survivors;
      survivors.cells = candidates.cells;
      survivors.defs = candidates.defs;
      for (std::size_t j = 0; j < candidates.clauses.size(); ++j)
        if (active[j]) survivors.clauses.push_back(candidates.clauses[j]);
      result.invariant = survivors.pruned();
      SiteQuestions& q = *round.questions.front();
      std::vector<bool> state;
      const std::size_t before = q.satCalls();
      const std::optional<std::string> bad = q.badAllowed(state);
      result.satCalls += q.satCalls() - before;
      if (!bad) {
        result.status = InductionResult::Status::Limit;
        result.limit = limitOf(deadline);
        return result;
      }
      if (bad->empty()) {
        result.status = InductionResult::Status::Proved;
      } else {
        const char* kind = *bad == "blocked"   ? "a blocked site"
                           : *bad == "trapped" ? "a trapped site"
                                               : "a dead end";
        result.status = InductionResult::Status::NotProved;
        result.reason = "the " + std::to_string(survivors.clauses.size()) +
                        " inductive clauses allow a state with " + kind + " (maybe unreachable)";
      }
      return result;
    }
  } catch (const LimitReached& e) {
    result.limit = e.limit;
  } catch (const std::bad_alloc&) {
    result.limit = Limit::Memory;
  }
  result.status = InductionResult::Status::Limit;
  return result;
}

}  // namespace

InductionResult proveSiteBySite(const Circuit& circuit, const geometry::ShapeMap& design,
                                const Invariant& candidates, Deadline& deadline,
                                const std::function<void(const std::string&)>& progress,
                                std::size_t maxRounds, unsigned threads) {
  return siteBySite(circuit, design, candidates, deadline, progress, maxRounds, threads, false);
}

InductionResult proveFaceRelation(const Circuit& circuit, const geometry::ShapeMap& design,
                                  Deadline& deadline,
                                  const std::function<void(const std::string&)>& progress,
                                  unsigned threads) {
  if (!circuit.protocol) {
    InductionResult none;
    none.reason = "the circuit has no face latches";
    return none;
  }
  Invariant all;
  try {
    all = candidateInvariant(design, &deadline);
    addFaceFunctionCandidates(all, circuit, design, deadline);
  } catch (const LimitReached& e) {
    InductionResult stopped;
    stopped.status = InductionResult::Status::Limit;
    stopped.limit = e.limit;
    return stopped;
  }
  return siteBySite(circuit, design, all, deadline, progress, 1, threads, true);
}

}  // namespace cairn::verifier::symbolic
