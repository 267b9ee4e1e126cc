#pragma once
// Tseitin encoding of an Aig into CaDiCaL, one copy per time frame, and the stop hook that lets
// a long SAT call honour --time-limit and interruption.

#include <cadical.hpp>

#include <chrono>
#include <cstdint>
#include <vector>

#include "verifier/symbolic/Aig.h"

namespace cairn::verifier::symbolic {

class Cnf {
 public:
  explicit Cnf(CaDiCaL::Solver& s);
  int fresh() { return ++vars_; }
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
  static bool isTrue(CaDiCaL::Solver& s, int l) { return (s.val(l < 0 ? -l : l) > 0) == (l > 0); }
  int orOf(int a, int b);
  int andOf(int a, int b);
  void clause(std::initializer_list<int> ls) {
    for (int l : ls) s_.add(l);
    s_.add(0);
  }

 private:
  CaDiCaL::Solver& s_;
  int vars_ = 0;
  int true_ = 0;
};

// Stops a solve() at a deadline (steady clock; none when zero) or on an interruption request.
class Deadline : public CaDiCaL::Terminator {
 public:
  explicit Deadline(double seconds);
  bool terminate() override;
  bool expired();
  double elapsed() const;
  double remaining() const;  // +inf without a deadline

 private:
  std::chrono::steady_clock::time_point start_;
  double seconds_;
};

}  // namespace cairn::verifier::symbolic
