#include "verifier/symbolic/Cnf.h"

#include <cadical.hpp>

#include <limits>

#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"

namespace cairn::verifier::symbolic {

Cnf::Cnf(CaDiCaL::Solver& s, Deadline* budget) : s_(s), budget_(budget) {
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
  return encodeFrame(aig, latches, std::vector<bool>(aig.maxVar() + 1, true));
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
  return encodeFrame(aig, latches, needed);
}

std::vector<int> Cnf::encodeFrame(const Aig& aig, const std::vector<int>& latches,
                                  const std::vector<bool>& needed) {
  std::vector<int> map(aig.maxVar() + 1, 0);
  map[0] = -true_;  // variable 0 is the constant false: literal 0 false, 1 true
  for (std::size_t i = 0; i < aig.inputCount(); ++i) map[1 + i] = fresh();
  for (std::size_t i = 0; i < aig.latchCount(); ++i) map[1 + aig.inputCount() + i] = latches[i];
  // Gates are numbered above their operands, so one ascending pass encodes them in order.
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

bool Cnf::isTrue(CaDiCaL::Solver& s, int l) { return (s.val(l < 0 ? -l : l) > 0) == (l > 0); }

void Cnf::clause(std::initializer_list<int> ls) {
  for (int l : ls) s_.add(l);
  s_.add(0);
}

void Cnf::pollBudget() { budget_->poll(); }

void Cnf::reserve(std::size_t more) {
  if (more > static_cast<std::size_t>(std::numeric_limits<int>::max() - vars_))
    throw LimitReached(Limit::Memory);  // more variables than CaDiCaL can number
  if (budget_ != nullptr) budget_->poll();
  s_.reserve(vars_ + static_cast<int>(more));
  if (budget_ != nullptr) budget_->poll();
}

namespace {

// CaDiCaL's view of a Deadline (Cnf.h keeps the solver's header out of its includers).
class DeadlineTerminator final : public CaDiCaL::Terminator {
 public:
  explicit DeadlineTerminator(Deadline& deadline) : deadline_(deadline) {}
  bool terminate() override { return deadline_.terminate(); }

 private:
  Deadline& deadline_;
};

}  // namespace

Deadline::Deadline(double seconds, std::uint64_t maxMemoryBytes, const std::atomic<bool>* cancel)
    : start_(std::chrono::steady_clock::now()),
      seconds_(seconds),
      maxMemory_(maxMemoryBytes),
      cancel_(cancel),
      terminator_(std::make_unique<DeadlineTerminator>(*this)) {}

Deadline::~Deadline() = default;

double Deadline::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Deadline::remaining() const {
  return seconds_ > 0 ? seconds_ - elapsed() : std::numeric_limits<double>::infinity();
}

bool Deadline::expired() {
  if (limit_.load() != 0) return true;
  Limit reached = Limit::None;
  if (interruptRequested() || (cancel_ != nullptr && cancel_->load())) {
    reached = Limit::Interrupted;
  } else {
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now() - start_)
                                 .count();
    if (seconds_ > 0 && static_cast<double>(now) > seconds_ * 1e9) {
      reached = Limit::Time;
    } else if (const std::uint64_t cap = maxMemory_.load(); cap != 0) {
      // /proc/self/statm costs a few microseconds; CaDiCaL asks thousands of times a second.
      std::int64_t due = nextMemoryRead_.load();
      if (now >= due && nextMemoryRead_.compare_exchange_strong(due, now + 10'000'000) &&
          residentAtLeast(cap))
        reached = Limit::Memory;
    }
  }
  if (reached == Limit::None) return false;
  int none = 0;
  limit_.compare_exchange_strong(none, static_cast<int>(reached));
  return true;
}

bool Deadline::terminate() { return expired(); }

}  // namespace cairn::verifier::symbolic
