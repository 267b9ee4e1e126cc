#include "verifier/symbolic/Aig.h"

#include <stdexcept>
#include <utility>

namespace cairn::verifier::symbolic {

Lit Aig::addInput(std::string name) {
  if (!gates_.empty() || !latches_.empty())
    throw std::logic_error("Aig: inputs must be declared before latches and gates");
  inputNames_.push_back(std::move(name));
  return inputLit(inputNames_.size() - 1);
}

Lit Aig::addLatch(bool init, std::string name) {
  if (!gates_.empty()) throw std::logic_error("Aig: latches must be declared before gates");
  latches_.push_back({kFalse, init, std::move(name)});
  return latchLit(latches_.size() - 1);
}

void Aig::addOutput(Lit l, std::string name) { outputs_.emplace_back(l, std::move(name)); }

Lit Aig::andOf(Lit a, Lit b) {
  if (a < b) std::swap(a, b);
  if (b == kFalse || a == negate(b)) return kFalse;
  if (b == kTrue || a == b) return a;
  const std::uint64_t key = (std::uint64_t{a} << 32) | b;
  if (auto it = hash_.find(key); it != hash_.end()) return it->second;
  gates_.push_back({a, b});
  const Lit out = static_cast<Lit>(2 * maxVar());
  hash_.emplace(key, out);
  return out;
}

Lit Aig::andAll(std::span<const Lit> ls) {
  if (ls.empty()) return kTrue;
  if (ls.size() == 1) return ls[0];
  const std::size_t h = ls.size() / 2;
  return andOf(andAll(ls.subspan(0, h)), andAll(ls.subspan(h)));
}

Lit Aig::orAll(std::span<const Lit> ls) {
  if (ls.empty()) return kFalse;
  if (ls.size() == 1) return ls[0];
  const std::size_t h = ls.size() / 2;
  return orOf(orAll(ls.subspan(0, h)), orAll(ls.subspan(h)));
}

namespace {

void putVarint(std::string& out, std::uint32_t x) {
  while (x & ~0x7fu) {
    out.push_back(static_cast<char>((x & 0x7f) | 0x80));
    x >>= 7;
  }
  out.push_back(static_cast<char>(x));
}

}  // namespace

std::string Aig::toAiger(bool binary, const std::string& comment) const {
  const std::size_t I = inputCount(), L = latchCount(), A = gateCount();
  std::string out = std::string(binary ? "aig " : "aag ") + std::to_string(maxVar()) + " " +
                    std::to_string(I) + " " + std::to_string(L) + " " +
                    std::to_string(outputs_.size()) + " " + std::to_string(A) + "\n";
  if (!binary)
    for (std::size_t i = 0; i < I; ++i) out += std::to_string(inputLit(i)) + "\n";
  for (std::size_t i = 0; i < L; ++i) {
    if (!binary) out += std::to_string(latchLit(i)) + " ";
    out += std::to_string(latches_[i].next);
    // AIGER 1.9 reset values; 0 is the default and is left out for older readers.
    if (latches_[i].init) out += " 1";
    out += "\n";
  }
  for (const auto& [lit, name] : outputs_) out += std::to_string(lit) + "\n";
  for (std::size_t g = 0; g < A; ++g) {
    const Lit lhs = static_cast<Lit>(2 * (1 + I + L + g));
    if (binary) {
      putVarint(out, lhs - gates_[g].a);
      putVarint(out, gates_[g].a - gates_[g].b);
    } else {
      out += std::to_string(lhs) + " " + std::to_string(gates_[g].a) + " " +
             std::to_string(gates_[g].b) + "\n";
    }
  }
  for (std::size_t i = 0; i < I; ++i) out += "i" + std::to_string(i) + " " + inputNames_[i] + "\n";
  for (std::size_t i = 0; i < L; ++i)
    out += "l" + std::to_string(i) + " " + latches_[i].name + "\n";
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    out += "o" + std::to_string(i) + " " + outputs_[i].second + "\n";
  out += "c\n" + comment;
  if (!comment.empty() && comment.back() != '\n') out += "\n";
  return out;
}

std::vector<bool> Aig::evaluate(const std::vector<bool>& inputs,
                                const std::vector<bool>& latchValues) const {
  std::vector<bool> v(maxVar() + 1, false);
  for (std::size_t i = 0; i < inputCount(); ++i) v[1 + i] = inputs.at(i);
  for (std::size_t i = 0; i < latchCount(); ++i) v[1 + inputCount() + i] = latchValues.at(i);
  const std::size_t base = 1 + inputCount() + latchCount();
  for (std::size_t g = 0; g < gates_.size(); ++g)
    v[base + g] = valueOf(v, gates_[g].a) && valueOf(v, gates_[g].b);
  return v;
}

}  // namespace cairn::verifier::symbolic
