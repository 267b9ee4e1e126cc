#pragma once
// What one robot algorithm adds to the shared swarm core (planner/Swarm.h). The core owns
// locomotion (perimeter moves, the wait semantics of collisions, miscount slips), arrivals,
// attachment (who may drop on a shared site, misplaced blocks, robots backing off), fault
// injection and the counters; a protocol owns how a robot at the structure establishes its
// position, when it attaches, the protocol state it keeps in Swarm::State (per-block bytes in
// `faces`, per-robot memory in `labels`) and how that state is canonicalised for the exhaustive
// robot-level search. Each protocol lives in its own file in planner/protocols/ and is listed
// once in planner/RobotAlgorithms.cpp.
//
// Thread safety: a protocol is immutable after construction; every const member function may be
// called concurrently (the robot-level verifier expands states from several threads).

#include <algorithm>
#include <cstdlib>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/Perimeter.h"
#include "planner/Swarm.h"
#include "verifier/PartialStructure.h"

namespace cairn::planner {

// One step of one robot at the structure, as the core prepares it for a protocol: the robot's
// pose and its next perimeter move, and the actions a protocol may take. Everything is done on a
// copy of the robot (`robot`); the state is written only by commit(), so a step that returns
// false ("cannot act") leaves the state untouched.
class RobotStep {
 public:
  RobotStep(const Swarm& swarm, Swarm::State& state, std::size_t r, const Swarm::Choice& choice,
            std::string* label);

  const Swarm& swarm;
  Swarm::State& state;
  const std::size_t r;
  const Swarm::Choice& choice;
  RobotState robot;        // the acting robot; written back by commit()
  SwarmCounters counted;   // what this step counts; added to the caller's by commit()
  const geometry::Pose pose;  // the robot's true pose
  const geometry::Cell site;  // pose.site
  const int siteIndex;        // design index of `site`, -1 outside the design
  const int leftIndex;        // design index of the cell on the robot's left, -1 outside
  const geometry::PerimeterMove move;  // the next perimeter move from `pose`
  const geometry::Pose movedTo;        // the pose after it
  const bool moveBlocked;  // wait semantics: the move would step onto another robot's site
  // The robot established its position on this very step (set by the protocol's locate()).
  bool locatedNow = false;

  // One perimeter step; the believed position slips by the choice's miscount when `slips`.
  void walk(bool slips);
  // The label of the step: robotName + " " + text(); text is called only when a label is wanted.
  template <class Text>
  void say(const Text& text) const {
    if (label_) *label_ = robotPrefix() + text();
  }
  bool labelled() const { return label_ != nullptr; }
  std::string walkText() const;  // "moves to (1, 0) facing north" / "turns right at ..."
  std::string siteText() const;  // toString(site)

  // Whether the robot may drop its block here now (collisions with robots standing on `site`).
  bool mayAttach() const;
  // Attaches at `site` (misplaced outside the design); robots standing here back off; the robot
  // goes Away. \pre mayAttach()
  void attach();
  // Writes the robot back and adds the counters. Returns true (the robot acted).
  bool commit();

 private:
  std::string robotPrefix() const;
  std::string* label_;
};

// One yes/no question a step may ask of a robot's memory (the memory abstraction).
struct MemoryQuestion {
  std::size_t robot;
  // Read also by a robot attaching on `robot`'s site (RobotStep::mayAttach asks whether a
  // Locating robot there establishes its position next); else only by `robot`'s own step.
  bool readOnSite = false;
  std::uint8_t kind = 0;  // the protocol's own tag: which of its questions this is
  const char* yes = "";  // what the answers mean, for a step's label: "knows the block on its left"
  const char* no = "";
};

class RobotProtocol {
 public:
  virtual ~RobotProtocol() = default;

  // The protocol of Alg 2 (`alg2-fixed` or `alg2`); "" when there is no choice of protocol.
  virtual std::string protocolName() const { return {}; }
  // The rule set that answers which sites are attachable, as a dead end's reason names it.
  virtual std::string ruleSetName() const = 0;
  // The suffix of the robot-level rules name, "robots:" + this: "1A", "2", "2-literal".
  virtual std::string rulesName() const = 0;

  // Fills the protocol's part of the initial state (`faces`, `labels`); the core has set the
  // marker and the robots.
  virtual void initialize(Swarm::State&) const {}
  // Whether a robot arriving at the structure must first establish its position (Locating).
  virtual bool locatesOnArrival() const { return false; }
  // Robot r starts a new walk (it arrived, or backed off to the cache): forget what the last walk
  // learnt.
  virtual void startWalk(Swarm::State&, std::size_t /*r*/) const {}

  // A Locating robot's step: returns true or false when the step is decided (acted, cannot act),
  // or nullopt when the robot now knows its position (the protocol set it Seeking and
  // step.locatedNow) and goes on to seek() in the same step.
  virtual std::optional<bool> locate(RobotStep&) const { return std::nullopt; }
  // Whether Locating robot q establishes its position on its next step.
  virtual bool locatesNext(const Swarm::State&, std::size_t /*q*/) const { return false; }
  // A Seeking robot's step: decide whether to attach at step.site (then step.attach()), or walk.
  virtual bool seek(RobotStep&) const = 0;
  // Whether robot q, standing on `site` and believing itself at site + error, would attach there
  // on its next step (robots sharing a site they all want: the lowest id attaches).
  virtual bool wantsSite(const Swarm::State&, std::size_t q, geometry::Cell site,
                         geometry::Cell error) const = 0;
  // Called by RobotStep::attach for a design site, before its bit is set (Alg 2: face states).
  virtual void attached(Swarm::State&, verifier::CellSetView /*before*/,
                        std::size_t /*site*/) const {}

  // The sites where attachment is permitted now, as the Fig. 7 right panel counts them.
  virtual std::size_t permittedSites(const Swarm::State&) const = 0;
  // Whether any design site can still be attached (false: a dead end). \pre not complete
  virtual bool anySitePermitted(const Swarm::State&) const = 0;
  // Zeroes what of robot r's protocol state no future step reads once r is Away or Lost, so the
  // robot-level search merges states that differ only there (planner/RobotVerifier.cpp).
  virtual void canonicalize(Swarm::State&, std::size_t /*r*/) const {}
  // Why a robot's id can change what happens under `options`, "" when it cannot: then the
  // robots are interchangeable (renumbering them maps every step to a step), and the robot-level
  // search may merge states equal up to a permutation of robot ids (planner/RobotVerifier.h).
  // The core breaks one tie by id (robots sharing a site they all want: the lowest attaches)
  // unless CollisionSemantics::firstWins; a protocol that answers "" under the lowest-id rule
  // must make the winner's and the losers' futures the same.
  virtual std::string robotIdsMatter(const SwarmOptions& /*options*/) const {
    return "the protocol does not say that robot ids play no part in it";
  }
  // Alg 2: the face states of the blocks drawn (SwarmView::faces).
  virtual void drawFaces(const Swarm::State&, SwarmView&) const {}

  // Whether the next step of robot r in `s` may read robot q (q != r) at all: its phase, pose or
  // flags. The abstraction for any number of robots (planner/AnyRobotsSearch.h) computes a
  // robot's steps beside every companion this admits, so it must hold every robot a step can
  // read. The core reads the robots on r's site (who may attach) and on the site of r's next
  // move (wait semantics); an arrival reads every robot at the structure, but only to refuse
  // poses. The default admits every robot at the structure within one cell of r (either axis);
  // a protocol that reads further must say so.
  virtual bool mayReadRobot(const Swarm::State& s, std::size_t r, std::size_t q) const {
    const RobotState& a = s.robots[r];
    const RobotState& b = s.robots[q];
    return b.atStructure() && std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1;
  }

  // --- the memory abstraction (planner/MemoryAbstraction.h), for a protocol whose robots
  // remember (Swarm::State::labels, and what they count while Locating) ---
  // An abstract state keeps of the memory only a summary that holds in every concrete state
  // it stands for (none by default: labels all zero).
  // Sets the summary of `after`, a step of robot `actor` from the abstract state `before`
  // (after's memory is that of the concrete state the step was taken from, stepped).
  virtual void summarizeMemory(const Swarm::State& /*before*/, std::size_t /*actor*/,
                               Swarm::State& after) const {
    std::fill(after.labels.begin(), after.labels.end(), 0);
  }
  // Appends the questions some robot's next step may ask of the memory and the summary does
  // not answer, in increasing robot order. Contract: the memory is read only as these yes/no
  // questions, so that a step's result, the memory itself aside, is decided by the abstract
  // state (its summary included) and their answers.
  virtual void memoryQuestions(const Swarm::State&, std::vector<MemoryQuestion>&) const {}
  // Replaces the summary in `s` by a memory that holds it, gives answer bit i to questions[i]
  // and holds what the memory of every reachable state holds.
  virtual void assumeMemory(Swarm::State&, const std::vector<MemoryQuestion>& /*questions*/,
                            std::uint32_t /*answers*/) const {}
  // The answers the memory of the concrete state `s` gives (bit i to questions[i]): the
  // oracle the tests hold the abstraction's steps against.
  virtual std::uint32_t memoryAnswers(const Swarm::State& /*s*/,
                                      const std::vector<MemoryQuestion>& /*questions*/) const {
    return 0;
  }
  // robotIdsMatter when the robots' memories are forgotten: "" when, memory aside, renumbering
  // the robots maps every step to a step.
  virtual std::string robotIdsMatterWithoutMemory(const SwarmOptions& options) const {
    return robotIdsMatter(options);
  }
};

}  // namespace cairn::planner
