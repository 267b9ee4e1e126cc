#pragma once
// The robots and blocks of the paper's four algorithms as step machines: the one definition that
// the simulator (planner/Simulator.h, a seeded random scheduler with faults) and the robot-level
// exhaustive verifier (every interleaving) both drive. The semantics, every choice the paper
// leaves open and every counter are written down in planner/README.md, "Robots and the
// simulator".
//
// A robot cycles Away (at the cache / travelling) -> Locating (establishing position, Alg 1's
// Establish-Position) -> Seeking (Alg 1 lines 5-13 through verifier::alg1Step, or Alg 2's asking)
// -> attaches -> Away. One step of a robot at the structure is exactly one perimeter move
// (geometry::PerimeterMove), one attachment, or one protocol action that moves nothing (Alg 2's
// row-lock request; a failed attachment; giving up as lost). The arrival of an Away robot at a
// perimeter pose of the current outer contour is one step too, with one choice per pose.
//
// Swarm is the shared core (locomotion, collisions, arrivals, attachment, faults, counters); what
// differs between the algorithms is a RobotProtocol (planner/protocols/RobotProtocol.h), chosen
// from the registry in planner/RobotAlgorithms.h.
//
// Thread safety: a Swarm is immutable after construction; every const member function may be
// called concurrently (the exhaustive verifier calls successors() from several threads).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geometry/Algorithm.h"
#include "geometry/Cell.h"
#include "geometry/Perimeter.h"
#include "geometry/ShapeMap.h"
#include "planner/Simulator.h"
#include "planner/SwarmView.h"
#include "verifier/PartialStructure.h"
#include "verifier/RuleSet.h"

namespace cairn::planner {

enum class RobotPhase : std::uint8_t {
  Away,      // at the cache or travelling; holds a block
  Locating,  // at the structure, establishing its position (1A, 1B)
  Seeking,   // at the structure, knows (or, for 2, needs not know) its position; looks for a site
  Lost,      // 1B: a full tour passed no known label; stops contributing for good
  Removed,   // taken out by the robot-loss fault
};

std::string_view toString(RobotPhase p);

// The bits of RobotState::flags a protocol may use; a protocol needing more keeps them in its
// memory (Swarm::State::robotMemory, planner/protocols/ProtocolStateCoding.h).
constexpr unsigned kRobotFlagBits = 2;

// One robot, in a few bytes (the exhaustive verifier stores millions of states).
struct RobotState {
  RobotPhase phase = RobotPhase::Away;
  geometry::Direction heading = geometry::Direction::East;  // true heading
  // The protocol's bits for this robot (kRobotFlagBits of them), opaque to the core: cleared on
  // arrival and when the robot is removed, stored and ordered as they are by the robot-level
  // search. A protocol names its own (Alg 1: seen-row-start; Alg 2: a row-lock request out).
  std::uint8_t flags = 0;
  std::int16_t x = 0, y = 0;  // true site, marker-relative (meaningful at the structure)
  // Believed position minus true position (the believed heading is the true one: see README).
  // Always 0 without miscount faults.
  std::int16_t dx = 0, dy = 0;
  // Away: ticks left before arriving (simulator only; the exhaustive successors ignore it).
  // Locating: moves taken since arriving (1B's lost detection).
  std::uint32_t counter = 0;

  geometry::Pose pose() const { return {{x, y}, heading}; }
  bool atStructure() const { return phase == RobotPhase::Locating || phase == RobotPhase::Seeking; }
  friend bool operator==(const RobotState&, const RobotState&) = default;
};

struct SwarmOptions {
  CollisionSemantics collisions;
  bool alg2Literal = false;  // Alg 2: the literal protocol (`alg2`) instead of `alg2-fixed`
  int travelTicks = 1;       // simulator: ticks from leaving the structure to arriving again
};

// What the simulator counts; the exhaustive verifier passes nullptr (counters are not state).
struct SwarmCounters {
  std::uint64_t steps = 0;  // perimeter moves
  std::uint64_t blocksAttached = 0;
  std::uint64_t messages = 0;  // inter-block messages, one per block-to-block hop (Alg 2)
  std::uint64_t lostRobots = 0;
  std::uint64_t misplaced = 0;  // blocks attached where the design wants none (faults)
  std::uint64_t failedAttachments = 0;
  std::uint64_t corrections = 0;      // a believed position corrected from a label or block
  std::uint64_t lockConflicts = 0;    // Alg 2: requests refused because another won the row
  // Robots that backed off to the cache: a block was dropped on them (drop-on-robot), or they
  // shared a site they all wanted and a lower id took it.
  std::uint64_t displacedRobots = 0;

  SwarmCounters& operator+=(const SwarmCounters& o);
};

class RobotProtocol;
class ProtocolStateCoding;
struct RobotAlgorithmInfo;

class Swarm {
 public:
  // \pre design is valid for `algorithm` (geometry::validate); for 1A it has a marker-edge
  // facing out of the design. Throws std::invalid_argument otherwise (as the alg1 rule set does),
  // and std::logic_error for a protocol that keeps state without a coding for it.
  Swarm(const geometry::ShapeMap& design, geometry::Algorithm algorithm, int robots,
        SwarmOptions options = {});
  // Any registered algorithm (planner/RobotAlgorithms.h); the same preconditions for its own
  // marker rules.
  Swarm(const geometry::ShapeMap& design, const RobotAlgorithmInfo& algorithm, int robots,
        SwarmOptions options = {});
  ~Swarm();
  // The moved swarm makes a protocol of its own (the protocol refers to its swarm), so a move
  // allocates and may throw; the moved-from swarm may only be destroyed.
  Swarm(Swarm&& other);
  Swarm(const Swarm&) = delete;
  Swarm& operator=(const Swarm&) = delete;
  Swarm& operator=(Swarm&&) = delete;

  // The whole world: attached blocks, every robot, and the protocol's two stores. The stores
  // are opaque to the core (copied and compared, never read); the protocol lays them out, fills
  // them and says how the robot-level search stores them (planner/protocols/
  // ProtocolStateCoding.h). Empty when the protocol keeps nothing there.
  struct State {
    std::vector<verifier::Word> structure;  // attached design cells, bit i = design.cells()[i]
    std::vector<geometry::Cell> misplaced;  // attached blocks outside the design, sorted
    // The protocol's bytes about the world (Alg 2: face states, verifier::faceState layout).
    std::vector<std::uint8_t> blockState;
    std::vector<RobotState> robots;
    // The protocol's per-robot memory (1B: per robot, two bit sets of wordsFor(cells) words each:
    // the label map, blocks whose position it knows, then the temporary map of the current
    // Locating walk).
    std::vector<verifier::Word> robotMemory;
    friend bool operator==(const State&, const State&) = default;
  };

  // Every robot Away at the cache holding a block (counter = travelTicks), only the marker
  // attached; 1B label maps hold the marker.
  State initial() const;

  // Canonical bytes: equal states <=> equal bytes. Appends to `out`.
  void encode(const State& s, std::vector<std::uint8_t>& out) const;

  // States that differ only in what no robot reads again (an Away or Lost robot's last trip, a
  // Seeking robot's Locating counter, the protocol's memory of them) become equal: the
  // robot-level search's reduction (planner/RobotVerifier.cpp).
  void canonicalize(State& s) const;

  std::size_t robots() const { return robots_; }
  // The marker rules of the algorithm (the algorithm itself for the paper's four).
  geometry::Algorithm algorithm() const;
  const RobotAlgorithmInfo& algorithmInfo() const { return *info_; }
  const RobotProtocol& protocol() const { return *protocol_; }
  // The protocol's coding of its state (planner/protocols/ProtocolStateCoding.h), or
  // noProtocolStateCoding() when it keeps none.
  const ProtocolStateCoding& stateCoding() const { return *stateCoding_; }
  std::size_t words() const { return words_; }
  const geometry::ShapeMap& design() const { return design_; }
  const SwarmOptions& options() const { return options_; }

  // Every possible result of ONE step of robot r, one entry per nondeterministic choice (only
  // an arrival has several: one per eligible pose of the outer contour, in contour order from
  // the pose below the south-westmost block). Empty when r cannot act: waiting (behind a robot,
  // or to drop on a site another robot stands on), lost, removed, no eligible arrival pose, or
  // the structure is complete. No faults. Labels name the robot and the action, e.g.
  // "robot 1 arrives at (2, 0) facing north", "robot 0 attaches at (1, 0)".
  struct Successor {
    State state;
    std::string label;
  };
  void successors(const State& s, std::size_t r, std::vector<Successor>& out,
                  bool withLabels = true) const;

  // --- the single step, shared by successors() and the simulator ---
  struct Choice {
    std::size_t arrival = 0;  // index into arrivalPoses() (Away robots)
    int slip = 0;             // miscount on this move: -1 or +1 block along the heading, or 0
    bool dropFails = false;   // this attachment fails (the robot keeps its block)
  };
  // The poses an Away robot may arrive at now (eligible under the collision semantics).
  std::vector<geometry::Pose> arrivalPoses(const State& s) const;
  // Applies one step of robot r with `choice`. Returns false (and leaves `s` unchanged) when r
  // cannot act. `label` and `counters` may be null.
  bool step(State& s, std::size_t r, const Choice& choice, SwarmCounters* counters,
            std::string* label) const;

  bool complete(const State& s) const;       // structure == design (and nothing misplaced)
  std::size_t blocks(const State& s) const;  // attached blocks, the marker and misplaced included
  std::vector<geometry::Cell> structure(const State& s) const;  // attached blocks, sorted
  bool occupied(const State& s, geometry::Cell c) const;
  // The sites where attachment is permitted now, as the Fig. 7 right panel counts them
  // (planner/README.md): 1B/1C the alg1 rule set's sites (robots starting anywhere), 1A the
  // site of a robot entering at the marker edge plus those the Seeking robots are heading for,
  // 2 the protocol's attachable sites.
  std::size_t permittedSites(const State& s) const;
  // Whether any design site can still be attached by the rule (Alg 2: some attachable site or a
  // pending request). False means a dead end (the literal Alg 2 protocol can reach one).
  bool anySitePermitted(const State& s) const;
  SwarmView view(const State& s) const;
  // "alg2-fixed" or "alg2" for Alg 2; "" otherwise.
  std::string protocolName() const;
  // The outer contour of the attached blocks (design and misplaced), from the pose below the
  // south-westmost block. Valid until this thread's next call.
  const std::vector<geometry::Pose>& outerContour(const State& s) const;
  // An Away robot as it comes back from the cache: nothing of its last trip kept.
  RobotState awayRobot() const;

 private:
  geometry::ShapeMap design_;
  const RobotAlgorithmInfo* info_;
  std::size_t robots_;
  SwarmOptions options_;
  std::size_t words_ = 0;
  std::size_t markerIndex_ = 0;
  // Tells this swarm's entries in the per-thread contour cache from those of other swarms (an
  // address could be reused by a later swarm; a serial number is not).
  std::uint64_t serial_ = 0;
  std::unique_ptr<RobotProtocol> protocol_;
  const ProtocolStateCoding* stateCoding_ = nullptr;

  // Makes protocol_ for this swarm (and its state coding, and a fresh serial_).
  void makeProtocol();
};

}  // namespace cairn::planner
