// Robot-level verification: the exhaustive interleaving scheduler on toy step
// machines with hand-counted state spaces, then on the real robot step machines (planner/Swarm.h)
// and through the CLI.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/InterleavingSearch.h"

using namespace cairn;
using planner::InterleavingGraph;

namespace {

// K robots each counting 0..n; robot r steps while its counter is below n. Complete: all at n.
// (n + 1)^K states; every state but the complete one is expanded; each expanded state with j
// counters below n has j transitions: K * n * (n + 1)^(K - 1) in all.
struct Counters {
  struct State {
    std::vector<int> c;
    friend bool operator==(const State&, const State&) = default;
  };
  struct Successor {
    State state;
    std::string label;
  };
  std::size_t k;
  int n;
  State initial() const { return {std::vector<int>(k, 0)}; }
  void encode(const State& s, std::vector<std::uint8_t>& out) const {
    for (int v : s.c) out.push_back(static_cast<std::uint8_t>(v));
  }
  std::size_t robots() const { return k; }
  void successors(const State& s, std::size_t r, std::vector<Successor>& out) const {
    if (s.c[r] >= n) return;
    State t = s;
    ++t.c[r];
    out.push_back({t, "robot " + std::to_string(r) + " counts " + std::to_string(t.c[r])});
  }
  bool complete(const State& s) const {
    for (int v : s.c)
      if (v != n) return false;
    return true;
  }
};

// One walker on a ring 0..3. At 0 it may leave for DONE (complete); at 2 it may fall into TRAP,
// which loops on itself forever or drops into DEAD, where nothing can act.
//   edges: 0->1, 0->DONE, 1->2, 2->3, 2->TRAP, 3->0, TRAP->TRAP, TRAP->DEAD
// 7 states, 8 transitions; TRAP and DEAD cannot complete; DEAD is the one deadlock.
// Depths: 0 | 1, DONE | 2 | 3, TRAP | DEAD.
struct Ring {
  enum : int { kDone = 4, kTrap = 5, kDead = 6 };
  using State = int;
  struct Successor {
    State state;
    std::string label;
  };
  State initial() const { return 0; }
  void encode(const State& s, std::vector<std::uint8_t>& out) const {
    // Variable-length on purpose: the state set must handle records of different lengths.
    for (int i = 0; i <= s; ++i) out.push_back(static_cast<std::uint8_t>(s));
  }
  std::size_t robots() const { return 1; }
  void successors(const State& s, std::size_t, std::vector<Successor>& out) const {
    if (s < 4) out.push_back({(s + 1) % 4, "walk to " + std::to_string((s + 1) % 4)});
    if (s == 0) out.push_back({kDone, "leave"});
    if (s == 2) out.push_back({kTrap, "fall"});
    if (s == kTrap) {
      out.push_back({kTrap, "loop"});
      out.push_back({kDead, "drop"});
    }
  }
  bool complete(const State& s) const { return s == kDone; }
};

auto noSafety = [](const auto&) { return planner::SafetyMask{0}; };

}  // namespace

TEST_CASE("interleavings: K counters give (n+1)^K states and K n (n+1)^(K-1) transitions") {
  for (auto [k, n, states, transitions] :
       {std::tuple{std::size_t{1}, 3, 4u, 3u}, std::tuple{std::size_t{2}, 3, 16u, 24u},
        std::tuple{std::size_t{3}, 2, 27u, 54u}}) {
    const Counters m{k, n};
    const auto r = planner::exploreInterleavings(m, noSafety, {});
    CHECK(r.finished());
    CHECK(r.graph.size() == states);
    CHECK(r.transitions == transitions);
    CHECK(r.depth == k * static_cast<std::size_t>(n));
    std::size_t complete = 0, terminal = 0;
    for (std::uint32_t s = 0; s < r.graph.size(); ++s) {
      complete += r.graph.complete(s);
      terminal += r.graph.terminal(s);
    }
    CHECK(complete == 1);
    CHECK(terminal == 0);  // the only state without steps is the complete one, a goal
    const auto reach = planner::canComplete(r.graph);
    CHECK(std::count(reach.begin(), reach.end(), true) == static_cast<long>(states));
  }
  // Depth profile for K = 2, n = 3: the number of states with counter sum d.
  const auto r = planner::exploreInterleavings(Counters{2, 3}, noSafety, {});
  CHECK(r.graph.depthStates == std::vector<std::uint64_t>{1, 2, 3, 4, 3, 2, 1});
}

TEST_CASE("interleavings: a ring with a trap, exact graph, liveness and the shortest trace") {
  const Ring m;
  // TRAP is "unsafe" for this test's checker: bit 1.
  auto safety = [](const int& s) { return planner::SafetyMask(s == Ring::kTrap ? 2 : 0); };
  const auto r = planner::exploreInterleavings(m, safety, {});
  REQUIRE(r.finished());
  REQUIRE(r.graph.size() == 7);
  CHECK(r.transitions == 8);
  CHECK(r.graph.depthStates == std::vector<std::uint64_t>{1, 2, 1, 2, 1});
  const auto reach = planner::canComplete(r.graph);
  std::vector<int> dead, terminal, unsafe;
  for (std::uint32_t s = 0; s < r.graph.size(); ++s) {
    if (!reach[s]) dead.push_back(static_cast<int>(s));
    if (r.graph.terminal(s)) terminal.push_back(static_cast<int>(s));
    if (r.graph.safety(s) != 0) unsafe.push_back(static_cast<int>(s));
  }
  // Ids in discovery order: 0, 1, DONE, 2, 3, TRAP, DEAD.
  CHECK(dead == std::vector<int>{5, 6});
  CHECK(terminal == std::vector<int>{6});
  CHECK(unsafe == std::vector<int>{5});
  CHECK(r.graph.safety(5) == 2);
  const auto steps = r.graph.stepsTo(6);
  CHECK(steps == std::vector<std::pair<std::size_t, std::size_t>>{{0, 0}, {0, 0}, {0, 1}, {0, 1}});
  const auto replayed = planner::replaySteps(m, steps);
  REQUIRE(replayed.size() == 4);
  CHECK(replayed[2].label == "fall");
  CHECK(replayed[3].label == "drop");
  CHECK(replayed[3].state == Ring::kDead);
  CHECK_THROWS_WITH(planner::replaySteps(m, {{0, 2}}), "replay: robot 0 has no step 2 here");
  // With a progress measure (DONE is level 1): only 0 -> DONE is a progress edge, so the ring
  // can progress and TRAP, DEAD (and DONE, which has no edges) cannot.
  const auto leveled = planner::exploreInterleavings(
      m, safety, [](const int& s) { return std::uint16_t(s == Ring::kDone ? 1 : 0); }, {});
  CHECK(leveled.graph.level == std::vector<std::uint16_t>{0, 0, 1, 0, 0, 0, 0});
  const auto progress = planner::canProgress(leveled.graph);
  CHECK(progress == std::vector<bool>{true, true, false, true, true, false, false});
}

TEST_CASE("interleavings: --max-states stops before a new state would exceed the limit") {
  planner::InterleavingOptions o;
  o.maxStates = 5;
  const auto r = planner::exploreInterleavings(Counters{2, 3}, noSafety, o);
  CHECK(r.limit == verifier::Limit::States);
  CHECK(r.graph.size() == 5);
  // BFS: (0,0) expanded -> (1,0), (0,1); (1,0) -> (2,0), (1,1); (0,1) would add (0,2): stop.
  CHECK(r.graph.expanded() == 2);
  CHECK(r.transitions == 4);
  o.maxStates = 16;  // exactly enough
  CHECK(planner::exploreInterleavings(Counters{2, 3}, noSafety, o).finished());
}

TEST_CASE("byte state set: dense ids, fixed then variable lengths, growth") {
  planner::ByteStateSet set;
  std::vector<std::uint8_t> b;
  auto bytesFor = [&](std::uint32_t i, std::size_t len) {
    b.assign(len, 0);
    for (std::size_t j = 0; j < len && j < 4; ++j) b[j] = static_cast<std::uint8_t>(i >> (8 * j));
    return std::span<const std::uint8_t>(b);
  };
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const auto [id, fresh] = set.insert(bytesFor(i, 6));
    REQUIRE(fresh);
    REQUIRE(id == i);
  }
  // Now records of other lengths (3000 + i distinct from every 6-byte record by length).
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const auto [id, fresh] = set.insert(bytesFor(i, 5 + i % 7 == 6 ? 12 : 5 + i % 7));
    REQUIRE(fresh);
    REQUIRE(id == 3000 + i);
  }
  CHECK(set.size() == 6000);
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const auto [id, fresh] = set.insert(bytesFor(i, 6));
    REQUIRE(!fresh);
    REQUIRE(id == i);
    REQUIRE(set.find(bytesFor(i, 6)) == std::optional<std::uint32_t>(i));
    const auto stored = set.bytesOf(i);
    REQUIRE(std::vector<std::uint8_t>(stored.begin(), stored.end()) ==
            std::vector<std::uint8_t>(b.begin(), b.end()));
  }
  CHECK(!set.find(bytesFor(7, 40)));
  const auto empty = set.insert({});
  CHECK(empty == std::pair<std::uint32_t, bool>{6000, true});
  CHECK(set.insert({}) == std::pair<std::uint32_t, bool>{6000, false});
}

// ---- the robot step machines (planner/Swarm.h) ---------------------------------------------

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "geometry/ShapeParser.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "planner/protocols/Alg2Protocol.h"
#include "tests/CliRunner.h"

namespace {

geometry::ShapeMap shape(const std::string& text) { return geometry::parseShape(text, "test"); }

geometry::ShapeMap shapeFile(const std::string& relative) {
  return geometry::readShapeFile(test::sourcePath(relative));
}

planner::RobotVerification verify(const geometry::ShapeMap& design, geometry::Algorithm a,
                                  int robots, bool share = true) {
  planner::SwarmOptions o;
  o.collisions.shareSites = share;
  const planner::Swarm swarm(design, a, robots, o);
  return planner::verifyRobots(swarm, {});
}

std::vector<std::uint8_t> bytesOf(const planner::Swarm& swarm, const planner::Swarm::State& s) {
  std::vector<std::uint8_t> b;
  swarm.encode(s, b);
  return b;
}

}  // namespace

TEST_CASE("robot level: one robot running 1C on a 2-cell bar, counted by hand") {
  // M# : the robot arrives at one of the 4 poses round the marker (1 initial + 4 states), walks
  // to the end of a row once, which sets seen-row-start (4 more: the same poses with the flag),
  // and attaches at (1, 0) facing north with the flag set: 1 complete state. 10 states.
  // Transitions: 4 arrivals, 4 + 4 walks (the flagged pose at (1, 0) attaches instead) = 12.
  // Depths: initial | 4 arrivals | 4 flagged poses | complete.
  const auto v = verify(shape("M#\n"), geometry::Algorithm::A1C, 1);
  CHECK(v.verdict == verifier::Verdict::Correct);
  CHECK(v.states == 10);
  CHECK(v.transitions == 12);
  CHECK(v.completeStates == 1);
  CHECK(v.depth == 3);
  CHECK(v.violations == std::array<std::uint64_t, 4>{0, 0, 0, 0});
  CHECK(v.rules == "robots:1C");
  CHECK(v.collisions == "share-sites, no-drop-on-robot");
  CHECK(!v.counterexample);
}

TEST_CASE("robot level: two robots on the L-tromino, every algorithm, both collision rules") {
  // The paper's claim holds here: whatever the interleaving, the design is finished.
  const auto design = shape("marker-edge = west\n#.\nM#\n");
  for (auto a : {geometry::Algorithm::A1A, geometry::Algorithm::A1B, geometry::Algorithm::A1C,
                 geometry::Algorithm::A2})
    for (bool share : {true, false}) {
      INFO(geometry::toString(a) << (share ? " share" : " wait"));
      const auto v = verify(design, a, 2, share);
      CHECK(v.verdict == verifier::Verdict::Correct);
      CHECK(v.livenessChecked);
      CHECK(v.deadlocks == 0);
      CHECK(v.completeStates > 0);
    }
}

TEST_CASE("robot level: merging states no robot can tell apart changes no verdict") {
  // CanonicalSwarm forgets what Swarm never reads again (an Away robot's old pose, a Seeking
  // robot's Locating counter, ...). A bisimulation quotient keeps verdicts and the length of
  // the shortest counterexample, and can only have fewer states.
  const auto tromino = shape("##\nM.\n");
  const auto square2 = shapeFile("shapes/paper/square-02.shape");
  const auto bar = shape("marker-edge = west\nM###\n");
  for (const auto* design : {&tromino, &square2, &bar})
    for (auto a : {geometry::Algorithm::A1A, geometry::Algorithm::A1B, geometry::Algorithm::A1C,
                   geometry::Algorithm::A2})
      for (int variant = 0; variant < 4; ++variant) {
        if (a == geometry::Algorithm::A1A && !design->markerEdge()) continue;
        planner::SwarmOptions o;
        o.collisions.shareSites = variant % 2 == 0;
        o.collisions.dropOnRobot = variant == 2;
        o.alg2Literal = variant == 3;
        if (o.alg2Literal && a != geometry::Algorithm::A2) continue;
        INFO(geometry::toString(a) << " variant " << variant << " on " << design->size()
                                   << " cells");
        const planner::Swarm swarm(*design, a, 2, o);
        const auto reduced = planner::verifyRobots(swarm, {}, true);
        const auto raw = planner::verifyRobots(swarm, {}, false);
        CHECK(reduced.verdict == raw.verdict);
        CHECK(reduced.states <= raw.states);
        CHECK((reduced.completeStates > 0) == (raw.completeStates > 0));
        CHECK((reduced.deadlocks > 0) == (raw.deadlocks > 0));
        REQUIRE(reduced.counterexample.has_value() == raw.counterexample.has_value());
        if (raw.counterexample) {
          CHECK(reduced.counterexample->kind == raw.counterexample->kind);
          CHECK(reduced.counterexample->steps.size() == raw.counterexample->steps.size());
        }
      }
}

namespace {

void checkSameCounts(const planner::RobotVerification& a, const planner::RobotVerification& b) {
  CHECK(a.verdict == b.verdict);
  CHECK(static_cast<const planner::RobotCounts&>(a) == static_cast<const planner::RobotCounts&>(b));
  CHECK(a.states == b.states);  // named as well, for a failure's message
  CHECK(a.depth == b.depth);
  CHECK(a.livenessChecked == b.livenessChecked);
}

}  // namespace

TEST_CASE("robot level: robot symmetry keeps the verdict and the full counts, stores fewer") {
  // Interchangeable robots (1A, 1C; 1B when no two robots share a site they both want, or
  // anyone may drop on a robot): each stored state stands for its orbit under permutations of
  // the robot ids, so the counts it reports are those of the search without symmetry.
  const auto tee = shape("marker-edge = south\n.#.\n#M#\n");
  const auto bar = shape("marker-edge = west\nM###\n");
  const auto square2 = shapeFile("shapes/paper/square-02.shape");
  // Under first-wins (whoever acts first takes a shared site or a contested row) 1B and Alg 2
  // are interchangeable too; the literal Alg 2 protocol's dead end must survive the merging.
  const auto tromino = shape("##\nM.\n");
  struct Case {
    const geometry::ShapeMap* design;
    geometry::Algorithm a;
    int robots;
    bool share, dropOnRobot;
    bool firstWins = false;
    bool literal = false;
  };
  for (const Case& c : {Case{&tee, geometry::Algorithm::A1A, 2, true, false},
                        Case{&tee, geometry::Algorithm::A1C, 3, false, false},
                        Case{&bar, geometry::Algorithm::A1C, 3, true, true},
                        Case{&square2, geometry::Algorithm::A1A, 2, true, false},
                        Case{&square2, geometry::Algorithm::A1B, 2, false, false},
                        Case{&bar, geometry::Algorithm::A1B, 2, true, true},
                        Case{&square2, geometry::Algorithm::A1B, 2, true, false, true},
                        Case{&tromino, geometry::Algorithm::A1B, 3, true, false, true},
                        Case{&square2, geometry::Algorithm::A2, 3, true, false, true},
                        Case{&tee, geometry::Algorithm::A2, 3, true, false, true},
                        Case{&tromino, geometry::Algorithm::A2, 3, true, false, true, true}}) {
    INFO(geometry::toString(c.a) << ", " << c.robots << " robots on " << c.design->size()
                                 << " cells, share " << c.share << ", drop-on-robot "
                                 << c.dropOnRobot << ", first-wins " << c.firstWins
                                 << ", literal " << c.literal);
    planner::SwarmOptions o;
    o.collisions.shareSites = c.share;
    o.collisions.dropOnRobot = c.dropOnRobot;
    o.collisions.firstWins = c.firstWins;
    o.alg2Literal = c.literal;
    const planner::Swarm swarm(*c.design, c.a, c.robots, o);
    CHECK(planner::robotSymmetryObstacle(swarm).empty());
    const auto plain = planner::verifyRobots(swarm, {}, true, false);
    const auto reduced = planner::verifyRobots(swarm, {}, true, true);
    checkSameCounts(plain, reduced);
    REQUIRE(reduced.symmetry);
    CHECK(reduced.symmetry->applied);
    CHECK(reduced.storedStates == reduced.symmetry->stored.states);
    CHECK(reduced.storedStates < plain.storedStates);
    CHECK(plain.storedStates == plain.states);
    // Without a trip's memory, each class holds at most K! states.
    CHECK(reduced.storedStates * (c.robots == 3 ? 6 : 2) >= plain.states);
    CHECK(reduced.counterexample.has_value() == plain.counterexample.has_value());
    if (plain.counterexample && reduced.counterexample) {
      CHECK(reduced.counterexample->kind == plain.counterexample->kind);
      CHECK(reduced.counterexample->path.size() == plain.counterexample->path.size());
    }
    CHECK(reduced.verdict == (c.literal ? verifier::Verdict::Counterexample
                                        : verifier::Verdict::Correct));
    CHECK(!reduced.symmetry->stored.transitions == !plain.transitions);
  }
}

namespace {

// The first state, breadth first from the initial one, where `pick` accepts one of robot r's
// successors (nullopt when none within `limit` states).
template <class Pick>
std::optional<std::pair<planner::Swarm::State, planner::Swarm::Successor>> findStep(
    const planner::Swarm& swarm, std::size_t r, Pick pick, std::size_t limit = 200000) {
  std::vector<planner::Swarm::State> queue{swarm.initial()};
  std::set<std::vector<std::uint8_t>> seen;
  std::vector<std::uint8_t> key;
  std::vector<planner::Swarm::Successor> next;
  for (std::size_t i = 0; i < queue.size() && queue.size() < limit; ++i) {
    const planner::Swarm::State s = queue[i];
    for (std::size_t q = 0; q < swarm.robots(); ++q) {
      next.clear();
      swarm.successors(s, q, next);
      for (auto& n : next) {
        if (q == r && pick(s, n)) return std::pair{s, n};
        key.clear();
        swarm.encode(n.state, key);
        if (seen.insert(key).second) queue.push_back(std::move(n.state));
      }
    }
  }
  return std::nullopt;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

TEST_CASE("robot level: under first-wins a higher id takes a shared site or a contested row") {
  const auto square2 = shapeFile("shapes/paper/square-02.shape");
  planner::SwarmOptions first;
  first.collisions.firstWins = true;

  SECTION("1B: robot 1 attaches on a site robot 0 stands on and wants; robot 0 backs off") {
    const planner::Swarm lowest(square2, geometry::Algorithm::A1B, 2);
    const planner::Swarm anyone(square2, geometry::Algorithm::A1B, 2, first);
    const auto found = findStep(anyone, 1, [](const auto& s, const auto& n) {
      const planner::RobotState& a = s.robots[0];
      const planner::RobotState& b = s.robots[1];
      return startsWith(n.label, "robot 1 attaches") && a.atStructure() && a.x == b.x &&
             a.y == b.y;
    });
    REQUIRE(found);
    const auto& [s, step] = *found;
    CHECK(step.state.robots[0].phase == planner::RobotPhase::Away);
    // Under the lowest-id rule robot 1 waits there for robot 0, which attaches.
    std::vector<planner::Swarm::Successor> next;
    lowest.successors(s, 1, next);
    CHECK(next.empty());
    next.clear();
    lowest.successors(s, 0, next);
    REQUIRE(next.size() == 1);
    CHECK(startsWith(next[0].label, "robot 0 attaches"));
  }

  SECTION("Alg 2: with both requests for one run out, robot 1 attaches first") {
    const auto bar = shape("M###\n");
    const planner::Swarm lowest(bar, geometry::Algorithm::A2, 2);
    const planner::Swarm anyone(bar, geometry::Algorithm::A2, 2, first);
    const auto contested = [](const auto& s, const auto& n) {
      return planner::requestsRowLock(s.robots[0]) && planner::requestsRowLock(s.robots[1]) &&
             startsWith(n.label, "robot 1 ");
    };
    const auto refused = findStep(lowest, 1, contested);
    REQUIRE(refused);
    const auto& [s, step] = *refused;
    INFO(step.label);
    CHECK(step.label.find("is refused the row lock") != std::string::npos);
    std::vector<planner::Swarm::Successor> next;
    anyone.successors(s, 1, next);
    REQUIRE(next.size() == 1);
    CHECK(startsWith(next[0].label, "robot 1 attaches"));
  }
}

TEST_CASE("robot level: robot symmetry is not applied where a robot id decides") {
  // 1B sharing sites: the lowest id wins a shared site and learns its label; Alg 2: the lower
  // id wins a contested row lock. The search then runs without it, with the same results.
  const auto tee = shape("marker-edge = south\n.#.\n#M#\n");
  for (auto a : {geometry::Algorithm::A1B, geometry::Algorithm::A2}) {
    INFO(geometry::toString(a));
    const planner::Swarm swarm(tee, a, 2);
    CHECK(!planner::robotSymmetryObstacle(swarm).empty());
    const auto plain = planner::verifyRobots(swarm, {}, true, false);
    const auto asked = planner::verifyRobots(swarm, {}, true, true);
    checkSameCounts(plain, asked);
    REQUIRE(asked.symmetry);
    CHECK(!asked.symmetry->applied);
    CHECK(asked.symmetry->reason == planner::robotSymmetryObstacle(swarm));
    CHECK(asked.storedStates == plain.storedStates);
  }
}

TEST_CASE("robot level: one thread and two give the same graph, counts and trace") {
  // The threads expand a slice of a depth; one thread numbers the new states in the order a
  // sequential search meets them, so every id and parent is the same.
  const auto tromino = shape("##\nM.\n");
  const auto tee = shape("marker-edge = south\n.#.\n#M#\n");
  for (const auto* design : {&tromino, &tee})
    for (auto a : {geometry::Algorithm::A1B, geometry::Algorithm::A1C, geometry::Algorithm::A2})
      for (bool literal : {false, true}) {
        if (literal && a != geometry::Algorithm::A2) continue;
        planner::SwarmOptions o;
        o.alg2Literal = literal;
        const planner::Swarm swarm(*design, a, design == &tromino ? 3 : 2, o);
        INFO(geometry::toString(a) << (literal ? " literal" : "") << " on " << design->size()
                                   << " cells");
        planner::InterleavingOptions one, two;
        one.threads = 1;
        two.threads = 2;
        for (bool symmetry : {false, true}) {
          const auto a1 = planner::verifyRobots(swarm, one, true, symmetry);
          const auto a2 = planner::verifyRobots(swarm, two, true, symmetry);
          checkSameCounts(a1, a2);
          CHECK(a1.storedStates == a2.storedStates);
          CHECK(a1.storedStateBytes == a2.storedStateBytes);
          REQUIRE(a1.counterexample.has_value() == a2.counterexample.has_value());
          if (a1.counterexample) {
            CHECK(a1.counterexample->path == a2.counterexample->path);
            CHECK(a1.counterexample->steps == a2.counterexample->steps);
          }
        }
        // A state limit stops both at the same state.
        one.maxStates = two.maxStates = 300;
        const auto l1 = planner::verifyRobots(swarm, one);
        const auto l2 = planner::verifyRobots(swarm, two);
        checkSameCounts(l1, l2);
      }
}

TEST_CASE("robot level: stored states take a few bits a field, at most 32 bytes here") {
  // Three robots on the 3 x 3 square, 1B (robots carry two label maps each): one bit a cell,
  // the robots' sites inside the widened bounding box, no position errors.
  const auto square = shapeFile("shapes/paper/square-03.shape");
  planner::InterleavingOptions o;
  o.maxStates = 20000;
  for (auto a : {geometry::Algorithm::A1B, geometry::Algorithm::A2}) {
    INFO(geometry::toString(a));
    const planner::Swarm swarm(square, a, 3);
    const auto v = planner::verifyRobots(swarm, o);
    REQUIRE(v.storedStates > 0);
    CHECK(v.storedStateBytes <= 32 * v.storedStates);
    // Swarm's own encoding takes several times as many.
    CHECK(bytesOf(swarm, swarm.initial()).size() * v.storedStates > 2 * v.storedStateBytes);
  }
}

TEST_CASE("robot level: two robots on the 3x3 square (1A, 1C, 2), both collision rules") {
  const auto square = shapeFile("shapes/paper/square-03.shape");
  for (auto a : {geometry::Algorithm::A1A, geometry::Algorithm::A1C, geometry::Algorithm::A2})
    for (bool share : {true, false}) {
      INFO(geometry::toString(a) << (share ? " share" : " wait"));
      const auto v = verify(square, a, 2, share);
      CHECK(v.verdict == verifier::Verdict::Correct);
      CHECK(v.violations == std::array<std::uint64_t, 4>{0, 0, 0, 0});
    }
}

TEST_CASE("robot level: literal Alg 2 on the L-tromino is stuck after one attachment") {
  // ## / M. : the block attached north of the marker copies `closed` toward (1, 1) (SPEC §3,
  // docs/rules-alg1-alg2.md), so no robot is ever let in there: the robots walk round forever.
  const auto design = shape("##\nM.\n");
  planner::SwarmOptions o;
  o.alg2Literal = true;
  const planner::Swarm swarm(design, geometry::Algorithm::A2, 2, o);
  const auto v = planner::verifyRobots(swarm, {});
  CHECK(v.rules == "robots:2-literal");
  CHECK(v.protocol == "alg2");
  REQUIRE(v.verdict == verifier::Verdict::Counterexample);
  CHECK(v.completeStates == 0);
  CHECK(v.violations[0] == v.states);  // not one state can finish the design
  CHECK(v.deadlocks == 0);             // ... yet robots can always act
  REQUIRE(v.counterexample);
  const auto& cx = *v.counterexample;
  CHECK(cx.kind == planner::RobotProperty::DeadEnd);
  CHECK(cx.stuck);
  CHECK(!cx.deadlock);
  CHECK(cx.noReturnStep == std::optional<std::size_t>(0));
  CHECK(cx.trace == std::vector<geometry::Cell>{{0, 1}});
  CHECK(cx.cells == std::vector<geometry::Cell>{{1, 1}});
  CHECK(cx.steps == std::vector<std::string>{"robot 0 arrives at (0, 1) facing west",
                                             "robot 0 requests the row lock at (0, 1)",
                                             "robot 0 attaches at (0, 1)"});
  // The corrected protocol finishes the same design.
  CHECK(verify(design, geometry::Algorithm::A2, 2).verdict == verifier::Verdict::Correct);
}

TEST_CASE("robot level: a counterexample replays step by step through Swarm::successors") {
  const auto design = shape("##\nM.\n");
  planner::SwarmOptions o;
  o.alg2Literal = true;
  const planner::Swarm swarm(design, geometry::Algorithm::A2, 2, o);
  const auto v = planner::verifyRobots(swarm, {});
  REQUIRE(v.counterexample);
  const auto& cx = *v.counterexample;
  REQUIRE(cx.path.size() == cx.steps.size());
  planner::Swarm::State s = swarm.initial();
  std::size_t attachments = 0;
  std::vector<planner::Swarm::Successor> out;
  for (std::size_t i = 0; i < cx.path.size(); ++i) {
    const auto [robot, choice] = cx.path[i];
    out.clear();
    swarm.successors(s, robot, out);
    REQUIRE(choice < out.size());
    CHECK(out[choice].label == cx.steps[i]);
    CHECK(out[choice].label.rfind("robot " + std::to_string(robot) + " ", 0) == 0);
    const std::size_t before = swarm.blocks(s);
    s = out[choice].state;
    if (swarm.blocks(s) != before) ++attachments;
  }
  CHECK(attachments == cx.trace.size());
  CHECK(bytesOf(swarm, s) == bytesOf(swarm, cx.state));
  CHECK(swarm.structure(s) == std::vector<geometry::Cell>{{0, 0}, {0, 1}});
  // Stuck: from here, every robot keeps acting forever and the structure never changes. One
  // robot's walk shows it: its steps cycle without an attachment.
  for (int k = 0; k < 40; ++k) {
    bool acted = false;
    for (std::size_t r = 0; r < swarm.robots() && !acted; ++r) {
      out.clear();
      swarm.successors(s, r, out);
      if (out.empty()) continue;
      s = out.front().state;
      acted = true;
    }
    REQUIRE(acted);
    REQUIRE(swarm.blocks(s) == 2);
  }
}

// ---- the CLI ------------------------------------------------------------------------------

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("cairn_rlv_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("cli: verify --robots prints SPEC §4's fields, exit 0 when correct") {
  const std::string file = writeTemp("l3.shape", "marker-edge = west\n#.\nM#\n");
  const auto r = test::runCairn("verify '" + file + "' --robots 2 --algorithm 1C --json");
  REQUIRE(r.exitCode == 0);
  const auto doc = nlohmann::json::parse(r.out);
  const auto v = verify(shape("marker-edge = west\n#.\nM#\n"), geometry::Algorithm::A1C, 2);
  CHECK(doc["rules"] == "robots:1C");
  CHECK(doc["verdict"] == "correct");
  CHECK(doc["states"] == v.states);
  CHECK(doc["transitions"] == v.transitions);
  CHECK(doc["violations"] ==
        nlohmann::json{{"dead_end", 0}, {"blocked", 0}, {"trapped", 0}, {"misplaced", 0}});
  CHECK(doc["counterexample"].is_null());
  CHECK(doc["steps"].is_null());
  CHECK(doc["robots"] == 2);
  CHECK(doc["algorithm"] == "1C");
  CHECK(doc["collisions"] == "share-sites, no-drop-on-robot");
  CHECK(doc["liveness_checked"] == true);
  CHECK(doc["limit"].is_null());
  std::filesystem::remove(file);
}

TEST_CASE("cli: verify --robots counterexample (exit 1), limit (exit 3), bad input (exit 2)") {
  const std::string square = test::sourcePath("shapes/paper/square-03.shape");
  const std::string tromino = writeTemp("lt.shape", "##\nM.\n");
  {
    const auto r = test::runCairn("verify '" + tromino +
                                  "' --robots 2 --algorithm 2 --alg2-literal --json");
    REQUIRE(r.exitCode == 1);
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc["rules"] == "robots:2-literal");
    CHECK(doc["protocol"] == "alg2");
    CHECK(doc["verdict"] == "counterexample");
    CHECK(doc["counterexample"]["kind"] == "dead_end");
    CHECK(doc["counterexample"]["stuck"] == true);
    CHECK(doc["counterexample"]["deadlock"] == false);
    CHECK(doc["counterexample"]["trace"] == nlohmann::json::parse("[[0,1]]"));
    CHECK(doc["counterexample"]["cells"] == nlohmann::json::parse("[[1,1]]"));
    CHECK(doc["counterexample"]["structure"] == nlohmann::json::parse("[[0,0],[0,1]]"));
    CHECK(doc["steps"] == nlohmann::json::array({"robot 0 arrives at (0, 1) facing west",
                                                 "robot 0 requests the row lock at (0, 1)",
                                                 "robot 0 attaches at (0, 1)"}));
    CHECK(doc["violations"]["dead_end"] == doc["states"]);
  }
  {
    const auto r = test::runCairn("verify '" + tromino + "' --robots 2 --algorithm 2 --alg2-literal");
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("counterexample, a dead end where no block is attached any more after 3 "
                     "steps (1 attachment)") != std::string::npos);
    CHECK(r.out.find("  3. robot 0 attaches at (0, 1)\n") != std::string::npos);
    CHECK(r.out.find(" 1 .#x.") != std::string::npos);  // the site never filled
    CHECK(r.out.find("no interleaving finishes the design, even from the start") !=
          std::string::npos);
  }
  std::filesystem::remove(tromino);
  {
    const auto r = test::runCairn("verify '" + square +
                                  "' --robots 2 --algorithm 2 --collisions wait --max-states 100 "
                                  "--json");
    REQUIRE(r.exitCode == 3);
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc["verdict"] == "incomplete");
    CHECK(doc["limit"] == "states");
    CHECK(doc["limit_detail"]["option"] == "--max-states");
    CHECK(doc["states"] == 100);
    CHECK(doc["collisions"] == "wait, no-drop-on-robot");
    CHECK(doc["liveness_checked"] == false);
  }
  {
    // --ties first: named in the document, and robot symmetry applies to Alg 2.
    const auto r = test::runCairn("verify '" + square +
                                  "' --robots 2 --algorithm 2 --ties first --symmetry --json");
    REQUIRE(r.exitCode == 0);
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc["collisions"] == "share-sites, no-drop-on-robot, first-wins");
    CHECK(doc["robot_symmetry"]["applied"] == true);
    CHECK(doc["robot_symmetry"]["states_stored"].get<std::uint64_t>() <
          doc["states"].get<std::uint64_t>());
  }
  for (auto [args, message] :
       {std::pair<std::string, std::string>{"--robots 2",
                                            "--robots: needs --algorithm 1A, 1B, 1C or 2"},
        {"--robots 2 --algorithm 3", "--algorithm: expected 1A, 1B, 1C or 2, not '3'"},
        {"--robots 2 --algorithm 1C --rules row",
         "--robots: robot-level verification takes --algorithm, not --rules or --variant"},
        {"--robots 2 --algorithm 1C --collisions bump",
         "--collisions: expected share or wait, not 'bump'"},
        {"--robots 2 --algorithm 1C --alg2-literal", "--alg2-literal: applies to --algorithm 2"},
        {"--robots 2 --algorithm 1B --ties random", "--ties: random not in {lowest-id,first}"},
        {"--algorithm 1C", "need --robots K"},
        {"--ties first", "--alg2-literal and --abstract-memory need --robots K"},
        {"", "--rules: is required (or --robots K --algorithm A"}}) {
    INFO(args);
    const auto r = test::runCairn("verify '" + square + "' " + args);
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK(r.out.empty());
  }
  // A required option left out is a usage error, as CLI11's own refusals are, with the option in
  // the message.
  for (const std::string args : {"", "--robots 2"}) {
    const auto r = test::runCairn("verify '" + square + "' " + args + " --json");
    CHECK(r.exitCode == 2);
    const auto error = nlohmann::json::parse(r.out)["error"];
    CHECK(error["kind"] == "usage");
    CHECK(error["file"].is_null());
    CHECK(error["message"].get<std::string>().rfind("--r", 0) == 0);
  }
  // 1A needs a marker-edge facing out of the design.
  const auto r = test::runCairn("verify '" + test::sourcePath("shapes/adversarial/plus-cross.shape") +
                                "' --robots 2 --algorithm 1A");
  CHECK(r.exitCode == 2);
  CHECK(r.err.find("algorithm 1A: ") != std::string::npos);
}
