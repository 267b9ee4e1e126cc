#include "planner/protocols/ProtocolStateCoding.h"

#include <stdexcept>

namespace cairn::planner {
namespace {

class NoProtocolState final : public ProtocolStateCoding {
 public:
  bool fitsCompact(const Swarm::State& s) const override { return empty(s); }
  void encodeShared(const Swarm::State& s, BitWriter&, bool) const override {
    if (!empty(s))
      throw std::logic_error("robot-level search: protocol state kept without a coding for it");
  }
  void decodeShared(BitReader&, Swarm::State& s, bool) const override {
    s.blockState.clear();
    s.robotMemory.clear();
  }
  void encodeRobot(const Swarm::State&, std::size_t, BitWriter&, bool) const override {}
  void decodeRobot(BitReader&, Swarm::State&, std::size_t, bool) const override {}
  bool robotLess(const Swarm::State&, std::size_t, std::size_t) const override { return false; }

 private:
  static bool empty(const Swarm::State& s) { return s.blockState.empty() && s.robotMemory.empty(); }
};

}  // namespace

const ProtocolStateCoding& noProtocolStateCoding() {
  static const NoProtocolState coding;
  return coding;
}

}  // namespace cairn::planner
