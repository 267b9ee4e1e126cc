#include "verifier/symbolic/Cnf.h"

#include <limits>

#include "verifier/Interrupt.h"

namespace cairn::verifier::symbolic {

Cnf::Cnf(CaDiCaL::Solver& s) : s_(s) {
  true_ = fresh();
  clause({true_});
}

std::vector<int> Cnf::freshLatches(const Aig& aig) {
  std::vector<int> l(aig.latchCount());
  for (int& v : l) v = fresh();
  return l;
}

std::vector<int> Cnf::initialLatches(const Aig& aig) const {
  std::vector<int> l(aig.latchCount());
  for (std::size_t i = 0; i < l.size(); ++i) l[i] = aig.latch(i).init ? true_ : -true_;
  return l;
}

std::vector<int> Cnf::frame(const Aig& aig, const std::vector<int>& latches) {
  std::vector<int> map(aig.maxVar() + 1, 0);
  map[0] = -true_;  // variable 0 is the constant false: literal 0 false, 1 true
  for (std::size_t i = 0; i < aig.inputCount(); ++i) map[1 + i] = fresh();
  for (std::size_t i = 0; i < aig.latchCount(); ++i) map[1 + aig.inputCount() + i] = latches[i];
  for (std::uint32_t v = static_cast<std::uint32_t>(1 + aig.inputCount() + aig.latchCount());
       v <= aig.maxVar(); ++v) {
    const Aig::Gate& g = aig.gateOf(v);
    const int a = lit(map, g.a), b = lit(map, g.b), o = fresh();
    map[v] = o;
    clause({-o, a});
    clause({-o, b});
    clause({o, -a, -b});
  }
  return map;
}

std::vector<int> Cnf::frame(const Aig& aig, const std::vector<int>& latches,
                            const std::vector<Lit>& roots) {
  std::vector<bool> needed(aig.maxVar() + 1, false);
  std::vector<std::uint32_t> todo;
  for (Lit l : roots) todo.push_back(varOf(l));
  while (!todo.empty()) {
    const std::uint32_t v = todo.back();
    todo.pop_back();
    if (needed[v]) continue;
    needed[v] = true;
    if (!aig.isGate(v)) continue;
    const Aig::Gate& g = aig.gateOf(v);
    todo.push_back(varOf(g.a));
    todo.push_back(varOf(g.b));
  }
  std::vector<int> map(aig.maxVar() + 1, 0);
  map[0] = -true_;
  for (std::size_t i = 0; i < aig.inputCount(); ++i) map[1 + i] = fresh();
  for (std::size_t i = 0; i < aig.latchCount(); ++i) map[1 + aig.inputCount() + i] = latches[i];
  // Gates are numbered above their operands, so one ascending pass encodes the cone in order.
  for (std::uint32_t v = static_cast<std::uint32_t>(1 + aig.inputCount() + aig.latchCount());
       v <= aig.maxVar(); ++v) {
    if (!needed[v]) continue;
    const Aig::Gate& g = aig.gateOf(v);
    const int a = lit(map, g.a), b = lit(map, g.b), o = fresh();
    map[v] = o;
    clause({-o, a});
    clause({-o, b});
    clause({o, -a, -b});
  }
  return map;
}

int Cnf::andOf(int a, int b) {
  const int o = fresh();
  clause({-o, a});
  clause({-o, b});
  clause({o, -a, -b});
  return o;
}

int Cnf::orOf(int a, int b) { return -andOf(-a, -b); }

Deadline::Deadline(double seconds) : start_(std::chrono::steady_clock::now()), seconds_(seconds) {}

double Deadline::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Deadline::remaining() const {
  return seconds_ > 0 ? seconds_ - elapsed() : std::numeric_limits<double>::infinity();
}

bool Deadline::expired() { return interruptRequested() || (seconds_ > 0 && elapsed() > seconds_); }

bool Deadline::terminate() { return expired(); }

}  // namespace cairn::verifier::symbolic
