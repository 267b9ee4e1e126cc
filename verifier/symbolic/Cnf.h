#pragma once
// Tseitin encoding of an Aig into CaDiCaL, one copy per time frame, and the budget that lets the
// symbolic engines honour --time-limit, --max-memory and an interruption: inside a long SAT call
// (CaDiCaL's terminator) and while they build their encodings (Deadline::poll).
//
// A firewall: the solver is named, never defined here, so that <cadical.hpp> reaches only the
// .cpp files that call the solver (verifier/symbolic/), never a header that reports/, service/,
// tools/ or the Python module include.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <vector>

#include "verifier/SearchLimits.h"
#include "verifier/symbolic/Aig.h"

namespace CaDiCaL {
class Solver;
class Terminator;
}  // namespace CaDiCaL

namespace cairn::verifier::symbolic {

class Deadline;

class Cnf {
 public:
  // With a budget, every 4096th fresh variable polls it (Deadline::poll, which may throw
  // LimitReached): a frame or the definitions of a large design add millions of clauses, for
  // seconds, and stop at a limit all the same.
  explicit Cnf(CaDiCaL::Solver& s, Deadline* budget = nullptr);
  int fresh() {
    if (budget_ != nullptr && (vars_ & 0xfff) == 0) pollBudget();
    return ++vars_;
  }
  int trueLit() const { return true_; }
  CaDiCaL::Solver& solver() { return s_; }

  // One copy of `aig` whose latches are the given solver literals (fresh inputs): the solver
  // literal of every AIG variable, indexed by variable (index 0 is the constant true).
  std::vector<int> frame(const Aig& aig, const std::vector<int>& latches);
  // The same with only the gates in the cone of `roots` (every input and latch is mapped; a
  // gate outside the cone maps to 0, which no caller may use): a query about a few outputs
  // leaves the rest of the circuit out of the solver.
  std::vector<int> frame(const Aig& aig, const std::vector<int>& latches,
                         const std::vector<Lit>& roots);
  // Fresh latch variables.
  std::vector<int> freshLatches(const Aig& aig);
  // The latches' initial values as constants.
  std::vector<int> initialLatches(const Aig& aig) const;

  static int lit(const std::vector<int>& map, Lit l) {
    const int v = map[varOf(l)];
    return isNegated(l) ? -v : v;
  }
  // Whether solver literal l is true in the solver's model. \pre the last solve() was SAT
  static bool isTrue(CaDiCaL::Solver& s, int l);
  int orOf(int a, int b);
  int andOf(int a, int b);
  void clause(std::initializer_list<int> ls);

  int vars() const { return vars_; }
  // Makes room in the solver for `more` variables past vars(), in one step: CaDiCaL doubles its
  // per-variable tables whenever a new variable exceeds them, a spike of twice the tables' size
  // (about 150 bytes a variable) that the memory limit would only see afterwards.
  void reserve(std::size_t more);

 private:
  void pollBudget();
  // The gates v with needed[v], in ascending order (operands before the gates that use them).
  std::vector<int> encodeFrame(const Aig& aig, const std::vector<int>& latches,
                               const std::vector<bool>& needed);

  CaDiCaL::Solver& s_;
  Deadline* budget_;
  int vars_ = 0;
  int true_ = 0;
};

// Thrown by Deadline::poll() when a limit is reached while an encoding is being built; the
// engine that started the building catches it and ends incomplete with `limit`.
class LimitReached : public std::runtime_error {
 public:
  explicit LimitReached(Limit l) : std::runtime_error("a limit was reached"), limit(l) {}
  Limit limit;
};

// The budget of a symbolic run: a deadline (steady clock; none when zero), an interruption
// request, and the resident memory of the whole process (verifier/MemoryBudget.h; none when
// zero), read at most every 10 ms. It is CaDiCaL's terminator in every SAT call of the engines,
// and their constructions poll it. The first limit reached is kept: every later call answers
// the same, with the same limit(). Thread-safe (the PDR/BMC portfolio polls it from two threads).
class Deadline {
 public:
  // `cancel` (not owned; null: none) ends the run as an interruption does, but for this run
  // alone: a portfolio sets it when another engine has answered.
  explicit Deadline(double seconds, std::uint64_t maxMemoryBytes = 0,
                    const std::atomic<bool>* cancel = nullptr);
  ~Deadline();
  Deadline(const Deadline&) = delete;
  Deadline& operator=(const Deadline&) = delete;
  // Whether a SAT call should stop now: expired().
  bool terminate();
  // The deadline as CaDiCaL's terminator (solver.connect_terminator(&d.terminator())): it asks
  // terminate(). Lives as long as this Deadline.
  CaDiCaL::Terminator& terminator() { return *terminator_; }
  bool expired();
  // Throws LimitReached when expired().
  void poll() {
    if (expired()) throw LimitReached(limit());
  }
  // Interrupted, Time or Memory once expired(); None before.
  Limit limit() const { return static_cast<Limit>(limit_.load()); }
  double elapsed() const;
  double remaining() const;  // +inf without a deadline
  std::uint64_t memoryLimit() const { return maxMemory_.load(); }
  // From now on, a lower memory limit (memory set aside for a child process); 0 stays "none".
  void setMemoryLimit(std::uint64_t bytes) { maxMemory_.store(bytes); }
  const std::atomic<bool>* cancel() const { return cancel_; }

 private:
  std::chrono::steady_clock::time_point start_;
  double seconds_;
  std::atomic<std::uint64_t> maxMemory_;
  std::atomic<std::int64_t> nextMemoryRead_{0};  // nanoseconds after start_
  std::atomic<int> limit_{0};
  const std::atomic<bool>* cancel_;
  std::unique_ptr<CaDiCaL::Terminator> terminator_;
};

}  // namespace cairn::verifier::symbolic
