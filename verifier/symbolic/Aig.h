#pragma once
// A small and-inverter graph with latches: the form in which the symbolic engines, the AIGER
// export and the certificate checker see a (design, rule set) pair (verifier/symbolic/Circuit.h).
//
// Literals follow AIGER: 2 * variable + negation, 0 is false and 1 true. Variable 0 is the
// constant, then every input, then every latch, then the and gates in the order they were made.
// Declaring every input and latch before the first gate keeps that numbering, which is what the
// binary AIGER format requires (inputs, latches, gates in topological order, each gate's
// variable above its operands'); the builder enforces it. Gates are hashed, so building the same
// conjunction twice yields the same literal.

#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace cairn::verifier::symbolic {

using Lit = std::uint32_t;
inline constexpr Lit kFalse = 0;
inline constexpr Lit kTrue = 1;
constexpr Lit negate(Lit a) { return a ^ 1u; }
constexpr std::uint32_t varOf(Lit a) { return a >> 1; }
constexpr bool isNegated(Lit a) { return (a & 1u) != 0; }

class Aig {
 public:
  struct Gate {
    Lit a, b;  // a >= b
  };
  struct Latch {
    Lit next = kFalse;
    bool init = false;
    std::string name;
  };

  // \pre no gate has been made yet
  Lit addInput(std::string name);
  Lit addLatch(bool init, std::string name);
  void setNext(std::size_t latch, Lit next) { latches_.at(latch).next = next; }
  void addOutput(Lit l, std::string name);

  Lit andOf(Lit a, Lit b);
  Lit orOf(Lit a, Lit b) { return negate(andOf(negate(a), negate(b))); }
  Lit xorOf(Lit a, Lit b) { return orOf(andOf(a, negate(b)), andOf(negate(a), b)); }
  // s ? t : e
  Lit mux(Lit s, Lit t, Lit e) { return orOf(andOf(s, t), andOf(negate(s), e)); }
  // Balanced trees, so that depth stays logarithmic for long runs.
  Lit andAll(std::span<const Lit> ls);
  Lit orAll(std::span<const Lit> ls);

  std::size_t inputCount() const { return inputNames_.size(); }
  std::size_t latchCount() const { return latches_.size(); }
  std::size_t gateCount() const { return gates_.size(); }
  std::uint32_t maxVar() const {
    return static_cast<std::uint32_t>(inputCount() + latchCount() + gateCount());
  }
  Lit inputLit(std::size_t i) const { return static_cast<Lit>(2 * (1 + i)); }
  Lit latchLit(std::size_t i) const { return static_cast<Lit>(2 * (1 + inputCount() + i)); }
  const Latch& latch(std::size_t i) const { return latches_[i]; }
  const std::vector<Latch>& latches() const { return latches_; }
  // Gate of variable v. \pre v > inputCount() + latchCount()
  const Gate& gateOf(std::uint32_t v) const { return gates_[v - 1 - inputCount() - latchCount()]; }
  bool isGate(std::uint32_t v) const { return v > inputCount() + latchCount(); }
  const std::vector<std::pair<Lit, std::string>>& outputs() const { return outputs_; }

  // The AIGER text: binary ("aig", what ABC reads) or ASCII ("aag"), with a symbol table and a
  // comment section.
  std::string toAiger(bool binary, const std::string& comment) const;

  // The value of every variable (index = variable) for the given inputs and latches.
  std::vector<bool> evaluate(const std::vector<bool>& inputs,
                             const std::vector<bool>& latches) const;
  static bool valueOf(const std::vector<bool>& values, Lit l) {
    return values[varOf(l)] != isNegated(l);
  }

 private:
  std::vector<std::string> inputNames_;
  std::vector<Latch> latches_;
  std::vector<Gate> gates_;
  std::vector<std::pair<Lit, std::string>> outputs_;
  std::unordered_map<std::uint64_t, Lit> hash_;
};

}  // namespace cairn::verifier::symbolic
