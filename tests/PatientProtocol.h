#pragma once
// "patient", a test-only robot algorithm with a state field of its own: a robot attaches at an
// empty design site beside the structure only once it has made kPatience perimeter moves since
// it arrived. Its count of moves (saturating at kPatience) is the robot's own field, kept in the
// protocol's per-robot memory (Swarm::State::robotMemory, one word a robot) and stored by the
// protocol's own coding at two bits a robot; nothing of it is known to the swarm core or to the
// robot-level search. No drawing, no symmetry, no memory abstraction: those parts are absent.
// Each test binary that runs it registers it (planner::registerRobotAlgorithm).

#include <algorithm>
#include <cstddef>
#include <memory>

#include "geometry/Cell.h"
#include "planner/RobotAlgorithms.h"
#include "planner/protocols/RobotProtocol.h"

namespace cairn::test {

class PatientProtocol final : public planner::RobotProtocol, public planner::ProtocolStateCoding {
 public:
  static constexpr verifier::Word kPatience = 2;

  explicit PatientProtocol(const planner::Swarm& swarm) : swarm_(swarm) {}

  std::string ruleSetName() const override { return "patient"; }
  std::string rulesName() const override { return "patient"; }

  void initialize(planner::Swarm::State& s) const override { s.robotMemory.assign(s.robots.size(), 0); }
  void startWalk(planner::Swarm::State& s, std::size_t r) const override { s.robotMemory[r] = 0; }

  bool seek(planner::RobotStep& step) const override {
    if (step.siteIndex >= 0 && step.state.robotMemory[step.r] >= kPatience) {
      if (!step.mayAttach()) return false;
      if (step.choice.dropFails) {
        ++step.counted.failedAttachments;
        step.say([&] { return "fails to attach at " + step.siteText() + " (keeps its block)"; });
        return step.commit();
      }
      step.attach();
      step.say([&] { return "attaches at " + step.siteText(); });
      return step.commit();
    }
    if (step.moveBlocked) return false;
    step.walk(false);
    step.state.robotMemory[step.r] = std::min(step.state.robotMemory[step.r] + 1, kPatience);
    step.say([&] { return step.walkText(); });
    return step.commit();
  }

  bool wantsSite(const planner::Swarm::State& s, std::size_t q, geometry::Cell site,
                 geometry::Cell) const override {
    return swarm_.design().contains(site) && s.robotMemory[q] >= kPatience;
  }

  // The empty design sites beside the structure.
  std::size_t permittedSites(const planner::Swarm::State& s) const override {
    std::size_t n = 0;
    for (const geometry::Cell c : swarm_.design().cells())
      if (!swarm_.occupied(s, c) &&
          std::ranges::any_of(geometry::kDirections, [&](geometry::Direction d) {
            return swarm_.occupied(s, geometry::neighbour(c, d));
          }))
        ++n;
    return n;
  }
  bool anySitePermitted(const planner::Swarm::State& s) const override {
    return permittedSites(s) > 0;
  }

  const planner::ProtocolStateCoding* stateCoding() const override { return this; }

  // An Away robot's count is reset on arrival: never read.
  void canonicalize(planner::Swarm::State& s, std::size_t r) const override { s.robotMemory[r] = 0; }
  bool fitsCompact(const planner::Swarm::State& s) const override {
    return s.robotMemory.size() == s.robots.size() &&
           std::ranges::all_of(s.robotMemory, [](verifier::Word m) { return m <= kPatience; });
  }
  void encodeShared(const planner::Swarm::State&, planner::BitWriter&, bool) const override {}
  void decodeShared(planner::BitReader&, planner::Swarm::State& s, bool) const override {
    s.blockState.clear();
    s.robotMemory.assign(s.robots.size(), 0);
  }
  void encodeRobot(const planner::Swarm::State& s, std::size_t r, planner::BitWriter& out,
                   bool compact) const override {
    out.put(s.robotMemory[r], compact ? 2 : 64);
  }
  void decodeRobot(planner::BitReader& in, planner::Swarm::State& s, std::size_t r,
                   bool compact) const override {
    s.robotMemory[r] = in.get(compact ? 2 : 64);
  }
  bool robotLess(const planner::Swarm::State& s, std::size_t a, std::size_t b) const override {
    return s.robotMemory[a] < s.robotMemory[b];
  }

 private:
  const planner::Swarm& swarm_;
};

inline planner::RobotAlgorithmInfo patientAlgorithm() {
  planner::RobotAlgorithmInfo info;
  info.name = "patient";
  info.description = "robots attach beside the structure after two moves (tests only)";
  info.source = "tests/PatientProtocol.h";
  info.markerRules = geometry::Algorithm::A1C;
  info.make = [](const planner::Swarm& swarm) -> std::unique_ptr<planner::RobotProtocol> {
    return std::make_unique<PatientProtocol>(swarm);
  };
  return info;
}

}  // namespace cairn::test
