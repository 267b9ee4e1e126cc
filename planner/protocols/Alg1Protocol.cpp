#include "planner/protocols/Alg1Protocol.h"

#include "verifier/rules/Alg1.h"

namespace cairn::planner {

using geometry::Cell;
using verifier::CellSetRef;
using verifier::CellSetView;
using verifier::Word;

Alg1Protocol::Alg1Protocol(const Swarm& swarm, std::string name)
    : swarm_(swarm),
      name_(std::move(name)),
      anywhere_(verifier::alg1RuleSet().make(swarm.design(), "1B")) {}

verifier::Alg1Step Alg1Protocol::decide(const verifier::Alg1Robot& belief,
                                        const BeliefWorld& world) const {
  return verifier::alg1Step(belief, world);
}

bool Alg1Protocol::seek(RobotStep& step) const {
  RobotState& rb = step.robot;
  if (readsPosition(step) && (rb.dx != 0 || rb.dy != 0)) {
    rb.dx = rb.dy = 0;
    ++step.counted.corrections;
  }
  const Cell error{rb.dx, rb.dy};
  const verifier::Alg1Robot belief{{step.site + error, rb.heading}, seenRowStart(rb)};
  const verifier::Alg1Step decision = decide(belief, BeliefWorld{swarm_, step.state, error});

  if (decision.attach) {
    if (!step.mayAttach()) return false;  // waits for the robots standing here
    if (step.choice.dropFails) {
      ++step.counted.failedAttachments;
      remember(step, false);
      step.say([&] { return "fails to attach at " + step.siteText() + " (keeps its block)"; });
      return step.commit();
    }
    remember(step, true);
    step.attach();
    step.say([&] {
      return "attaches at " + step.siteText() +
             (step.siteIndex < 0 ? " (outside the design: misplaced)" : "");
    });
    return step.commit();
  }
  if (step.moveBlocked) return false;
  remember(step, false);
  setSeenRowStart(rb, decision.next.seenRowStart);
  step.walk(true);
  step.say([&] { return (step.locatedNow ? "recognises a known label, " : "") + step.walkText(); });
  return step.commit();
}

bool Alg1Protocol::wantsSite(const Swarm::State& s, std::size_t q, Cell site, Cell error) const {
  const RobotState& o = s.robots[q];
  const verifier::Alg1Robot belief{{site + error, o.heading}, seenRowStart(o)};
  return decide(belief, BeliefWorld{swarm_, s, error}).attach;
}

std::size_t Alg1Protocol::permittedSites(const Swarm::State& s) const {
  std::vector<Word> mask(swarm_.words(), 0);
  anywhere_->attachable(CellSetView{s.structure}, {}, CellSetRef{mask});
  return CellSetView{mask}.count();
}

bool Alg1Protocol::anySitePermitted(const Swarm::State& s) const {
  std::vector<Word> mask(swarm_.words(), 0);
  anywhere_->attachable(CellSetView{s.structure}, {}, CellSetRef{mask});
  return CellSetView{mask}.count() > 0;
}

}  // namespace cairn::planner
