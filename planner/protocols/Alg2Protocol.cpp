#include "planner/protocols/Alg2Protocol.h"

#include <algorithm>
#include <array>

#include "planner/RobotAlgorithms.h"
#include "planner/protocols/RobotProtocol.h"
#include "verifier/rules/Alg2.h"

namespace cairn::planner {
namespace {

using geometry::Cell;
using geometry::Direction;
using verifier::CellSetRef;
using verifier::CellSetView;
using verifier::Word;

// The lock an attachment needs from one adjacent block whose face toward the site is open (the
// attachment would start a new row or column there): it travels along `path`.
struct RowLock {
  Direction face;
  std::vector<std::size_t> path;
};

std::uint64_t hops(const std::vector<RowLock>& locks) {
  std::uint64_t n = 0;
  for (const RowLock& l : locks) n += l.path.size() - 1;
  return n;
}

void setRequesting(RobotState& o, bool requesting) {
  o.flags = static_cast<std::uint8_t>(requesting ? o.flags | kRequestingFlag
                                                 : o.flags & ~kRequestingFlag);
}

class Alg2Protocol final : public RobotProtocol,
                           public ProtocolStateCoding,
                           public ProtocolDrawing,
                           public ProtocolSymmetry {
 public:
  Alg2Protocol(const Swarm& swarm, const RobotProtocolVariant& variant)
      : swarm_(swarm), variant_(variant), rules_(variant.ruleSet->make(swarm.design(), "")) {}

  // One name per protocol: its rule set's (alg2Algorithm() below lists them).
  std::string protocolName() const override { return variant_.ruleSet->name; }
  std::string ruleSetName() const override { return variant_.ruleSet->name; }
  std::string rulesName() const override { return variant_.rules; }

  void initialize(Swarm::State& s) const override {
    s.blockState.assign(rules_->protocolBytes(), 0);
    rules_->initialProtocol(s.blockState);
  }

  const ProtocolStateCoding* stateCoding() const override { return this; }
  const ProtocolDrawing* drawing() const override { return this; }
  const ProtocolSymmetry* symmetry() const override { return this; }

  // The face states, a byte each in either form; the robots keep no memory.
  bool fitsCompact(const Swarm::State& s) const override { return s.robotMemory.empty(); }
  void encodeShared(const Swarm::State& s, BitWriter& out, bool) const override {
    for (std::uint8_t f : s.blockState) out.put(f, 8);
  }
  void decodeShared(BitReader& in, Swarm::State& s, bool) const override {
    s.blockState.resize(rules_->protocolBytes());
    for (auto& f : s.blockState) f = static_cast<std::uint8_t>(in.get(8));
    s.robotMemory.clear();
  }
  void encodeRobot(const Swarm::State&, std::size_t, BitWriter&, bool) const override {}
  void decodeRobot(BitReader&, Swarm::State&, std::size_t, bool) const override {}
  bool robotLess(const Swarm::State&, std::size_t, std::size_t) const override { return false; }

  bool seek(RobotStep& step) const override {
    Swarm::State& s = step.state;
    RobotState& rb = step.robot;
    const CellSetView placed{s.structure};
    std::vector<Word> mask(swarm_.words(), 0);
    rules_->attachable(placed, s.blockState, CellSetRef{mask});
    const bool attachable =
        step.siteIndex >= 0 && CellSetView{mask}.test(static_cast<std::size_t>(step.siteIndex));
    const auto walkOn = [&](const auto& why) {
      setRequesting(rb, false);
      if (!step.moveBlocked) step.walk(false);
      step.say([&] { return why() + (step.moveBlocked ? std::string() : ", " + step.walkText()); });
      return step.commit();
    };

    if (!attachable) {
      if (requestsRowLock(rb))
        return walkOn([&] { return "is refused at " + step.siteText() + " (the row is closed now)"; });
      if (step.moveBlocked) return false;
      step.walk(false);
      step.say([&] { return step.walkText(); });
      return step.commit();
    }
    const std::vector<RowLock> locks = locksAt(s, step.site);
    if (requestsRowLock(rb) && !swarm_.options().collisions.firstWins) {
      // Lowest id wins: a pending request by a lower-id robot locking the same run (same face
      // direction, a common block) refuses this one. Under first-wins the first of them to act
      // attaches, and the others find the site closed, or still attachable, when they act:
      // every attachment is checked against the face states of its moment either way.
      for (std::size_t q = 0; q < step.r; ++q) {
        const RobotState& o = s.robots[q];
        if (o.phase != RobotPhase::Seeking || !requestsRowLock(o)) continue;
        for (const RowLock& theirs : locksAt(s, {o.x, o.y}))
          for (const RowLock& mine : locks)
            if (theirs.face == mine.face &&
                std::find_first_of(mine.path.begin(), mine.path.end(), theirs.path.begin(),
                                   theirs.path.end()) != mine.path.end()) {
              ++step.counted.lockConflicts;
              return walkOn([&] {
                return "is refused the row lock at " + step.siteText() + " (robot " +
                       std::to_string(q) + " asked for the same row and has the lower id)";
              });
            }
      }
    }
    if (requestsRowLock(rb) || locks.empty()) {
      if (!step.mayAttach()) return false;  // waits for the robots standing here
      if (step.choice.dropFails) {
        ++step.counted.failedAttachments;
        setRequesting(rb, false);
        step.say([&] { return "fails to attach at " + step.siteText() + " (keeps its block)"; });
        return step.commit();
      }
      countAttachMessages(step, locks);
      step.attach();
      step.say([&] { return "attaches at " + step.siteText(); });
      return step.commit();
    }
    // An open face: request the row lock. The request travels along the run and the
    // confirmations come back while the robot waits this one step.
    setRequesting(rb, true);
    step.counted.messages += 2 * hops(locks);
    step.say([&] { return "requests the row lock at " + step.siteText(); });
    return step.commit();
  }

  // A requesting robot reads every robot with a request out (the lowest id wins a contested
  // row, wherever along the row it stands).
  bool mayReadRobot(const Swarm::State& s, std::size_t r, std::size_t q) const override {
    const RobotState& o = s.robots[q];
    return RobotProtocol::mayReadRobot(s, r, q) ||
           (requestsRowLock(s.robots[r]) && o.phase == RobotPhase::Seeking && requestsRowLock(o));
  }

  // The blocks answer for the site: every robot that stands on an attachable site wants it.
  bool wantsSite(const Swarm::State&, std::size_t, Cell, Cell) const override { return true; }

  std::string robotIdsMatter(const SwarmOptions& options) const override {
    if (options.collisions.firstWins) return {};
    return "Alg 2 grants a contested row lock to the robot with the lower id (first-wins ties "
           "let whoever acts first attach)";
  }

  void attached(Swarm::State& s, CellSetView before, std::size_t site) const override {
    std::vector<std::uint8_t> next(s.blockState.size());
    rules_->attach(before, s.blockState, site, next);
    s.blockState.swap(next);
  }

  std::size_t permittedSites(const Swarm::State& s) const override {
    std::vector<Word> mask(swarm_.words(), 0);
    rules_->attachable(CellSetView{s.structure}, s.blockState, CellSetRef{mask});
    return CellSetView{mask}.count();
  }

  bool anySitePermitted(const Swarm::State& s) const override {
    for (const RobotState& o : s.robots)
      if (o.phase == RobotPhase::Seeking && requestsRowLock(o)) return true;
    return permittedSites(s) > 0;
  }

  void drawFaces(const Swarm::State& s, SwarmView& v) const override {
    for (Cell c : v.blocks) {
      std::array<std::uint8_t, 4> f{};
      const int i = swarm_.design().indexOf(c);
      if (i >= 0)
        for (Direction d : geometry::kDirections)
          f[static_cast<int>(d)] = static_cast<std::uint8_t>(
              verifier::faceState(s.blockState, static_cast<std::size_t>(i), d));
      v.faces.push_back(f);
    }
  }

 private:
  // The row locks an attachment at `at` needs.
  std::vector<RowLock> locksAt(const Swarm::State& s, Cell at) const {
    const CellSetView placed{s.structure};
    std::vector<RowLock> locks;
    for (Direction d : geometry::kDirections) {
      const int b = swarm_.design().indexOf(geometry::neighbour(at, d));
      if (b < 0 || !placed.test(static_cast<std::size_t>(b))) continue;
      const Direction face = geometry::opposite(d);
      if (verifier::faceState(s.blockState, static_cast<std::size_t>(b), face) !=
          verifier::FaceState::Open)
        continue;
      locks.push_back({face, verifier::rowLockPath(swarm_.design(), placed,
                                                   static_cast<std::size_t>(b), face)});
    }
    return locks;
  }

  // The messages of an attachment: the locks, sent down their rows (open faces become closed);
  // the shape map and coordinates the new block gets from each neighbour; a neighbour's side
  // block told that a face is done (it becomes a corner).
  void countAttachMessages(RobotStep& step, const std::vector<RowLock>& locks) const {
    step.counted.messages += hops(locks);
    for (Direction d : geometry::kDirections) {
      const Cell b = geometry::neighbour(step.site, d);
      if (!swarm_.occupied(step.state, b)) continue;
      ++step.counted.messages;
      const Direction face = geometry::opposite(d);
      for (Direction side : {geometry::leftOf(face), geometry::rightOf(face)})
        if (swarm_.occupied(step.state, geometry::neighbour(b, side))) ++step.counted.messages;
    }
  }

  const Swarm& swarm_;
  const RobotProtocolVariant& variant_;
  std::unique_ptr<verifier::RuleSet> rules_;
};

}  // namespace

RobotAlgorithmInfo alg2Algorithm() {
  RobotAlgorithmInfo info;
  info.name = "2";
  info.description = "Alg 2, communicating blocks answer for the sites and lock rows";
  info.source = "Section IV-D, Alg. 2";
  info.markerRules = geometry::Algorithm::A2;
  info.paper = true;
  info.livenessArgued = true;
  // The default, then the literal protocol (--alg2-literal), with the rules names of SPEC §4's
  // robot-level verification.
  info.protocols = {{&verifier::ruleSetNamed("alg2-fixed"), "2"},
                    {&verifier::ruleSetNamed("alg2"), "2-literal"}};
  info.make = [](const Swarm& swarm) -> std::unique_ptr<RobotProtocol> {
    return std::make_unique<Alg2Protocol>(
        swarm,
        *robotAlgorithm(geometry::Algorithm::A2).protocolVariant(swarm.options().alg2Literal));
  };
  return info;
}

}  // namespace cairn::planner
