// Robot-level verification for any number of robots (planner/AnyRobotsSearch.h): the
// abstraction never proves a design where the exact search of some count K finds a
// counterexample (on every small library design, every algorithm it covers and every collision
// rule), its counterexamples are the exact search's with the K it names, and the CLI prints
// "robots": "any".

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "geometry/ShapeParser.h"
#include "planner/AnyRobotsSearch.h"
#include "planner/MemoryAbstraction.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "planner/protocols/Alg1Protocol.h"
#include "tests/Alg1Eager.h"
#include "tests/CliRunner.h"
#include "tests/ShapeLibrary.h"
#include "tests/TempDir.h"

using namespace cairn;

namespace {

// Alg 1C under the collision rule Swarm once had (planner/README.md, "Does concurrency break
// ..."): a robot that wants its site while a lower-id robot standing there wants it too yields:
// it takes the site as taken and walks on, its seen-row-start flag still set. Its step reads the
// robot beside it, which a one-robot abstraction would miss.
class Alg1Yield final : public planner::Alg1Protocol {
 public:
  explicit Alg1Yield(const planner::Swarm& swarm) : Alg1Protocol(swarm, "1C-yield") {}

  bool seek(planner::RobotStep& step) const override {
    const planner::RobotState& rb = step.robot;
    const verifier::Alg1Robot belief{{step.site, rb.heading}, planner::seenRowStart(rb)};
    if (decide(belief, planner::BeliefWorld{swarm_, step.state, {0, 0}}).attach)
      for (std::size_t q = 0; q < step.r; ++q) {
        const planner::RobotState& o = step.state.robots[q];
        if (o.phase != planner::RobotPhase::Seeking || o.x != step.site.x || o.y != step.site.y ||
            !wantsSite(step.state, q, step.site, {0, 0}))
          continue;
        if (step.moveBlocked) return false;
        step.walk(false);
        step.say([&] { return "yields " + step.siteText() + ", " + step.walkText(); });
        return step.commit();
      }
    return Alg1Protocol::seek(step);
  }

 protected:
  bool readsPosition(const planner::RobotStep&) const override { return true; }  // as 1C
  std::string robotIdsMatter(const planner::SwarmOptions&) const override {
    return "the higher id yields";
  }
};

planner::RobotAlgorithmInfo yieldAlgorithm() {
  planner::RobotAlgorithmInfo info;
  info.name = "1C-yield";
  info.description = "Alg 1C whose robots yield a contested site and walk on (tests only)";
  info.source = "tests/test_robots_any.cpp";
  info.markerRules = geometry::Algorithm::A1C;
  info.make = [](const planner::Swarm& swarm) -> std::unique_ptr<planner::RobotProtocol> {
    return std::make_unique<Alg1Yield>(swarm);
  };
  return info;
}

const bool registered = (planner::registerRobotAlgorithm(test::eagerAlgorithm()),
                         planner::registerRobotAlgorithm(yieldAlgorithm()), true);

const planner::RobotAlgorithmInfo& algorithm(const std::string& name) {
  REQUIRE(registered);
  const planner::RobotAlgorithmInfo* info = planner::findRobotAlgorithm(name);
  REQUIRE(info != nullptr);
  return *info;
}

geometry::ShapeMap shape(const std::string& text) { return geometry::parseShape(text, "test"); }

planner::RobotVerification any(const geometry::ShapeMap& design, const std::string& a,
                               planner::SwarmOptions o = {}) {
  return planner::verifyAnyRobots(design, algorithm(a), o, {});
}

planner::RobotVerification exact(const geometry::ShapeMap& design, const std::string& a, int robots,
                                 planner::SwarmOptions o = {}, std::uint64_t maxStates = 0) {
  const planner::Swarm swarm(design, algorithm(a), robots, o);
  planner::InterleavingOptions options;
  options.maxStates = maxStates;
  return planner::verifyRobots(swarm, options, true, planner::robotSymmetryObstacle(swarm).empty());
}

struct Semantics {
  const char* name;
  planner::SwarmOptions options;
};

std::vector<Semantics> everySemantics() {
  std::vector<Semantics> out;
  out.push_back({"share", {}});
  planner::SwarmOptions wait;
  wait.collisions.shareSites = false;
  out.push_back({"wait", wait});
  planner::SwarmOptions drop;
  drop.collisions.dropOnRobot = true;
  out.push_back({"drop-on-robot", drop});
  planner::SwarmOptions first;
  first.collisions.firstWins = true;
  out.push_back({"first-wins", first});
  return out;
}

// Checks `a` (the abstraction's run) against the exact search of 1..maxRobots robots: never
// `correct` where one finds a counterexample, and a counterexample only as one of them gives it.
// Returns whether some count found a counterexample.
bool agrees(const geometry::ShapeMap& design, const std::string& alg,
            const planner::SwarmOptions& o, const planner::RobotVerification& a, int maxRobots) {
  REQUIRE(a.anyRobots);
  bool failing = false;
  for (int k = 1; k <= maxRobots; ++k) {
    const auto e = exact(design, alg, k, o, 3'000'000);
    if (e.verdict == verifier::Verdict::Incomplete) break;
    if (e.verdict == verifier::Verdict::Counterexample) {
      failing = true;
      CHECK(a.verdict != verifier::Verdict::Correct);
    }
    if (a.anyRobots->robotsInCounterexample == static_cast<std::size_t>(k)) {
      REQUIRE(e.verdict == verifier::Verdict::Counterexample);
      REQUIRE(a.counterexample);
      CHECK(a.counterexample->kind == e.counterexample->kind);
      CHECK(a.counterexample->steps == e.counterexample->steps);
    }
  }
  if (a.verdict == verifier::Verdict::Counterexample) {
    CHECK(a.anyRobots->robotsInCounterexample >= 1);
    CHECK(a.anyRobots->robotsInCounterexample <= static_cast<std::size_t>(maxRobots));
  }
  return failing;
}

// A world without its robots, as bytes.
std::string worldKey(const planner::Swarm::State& s) {
  std::string key(reinterpret_cast<const char*>(s.structure.data()),
                  s.structure.size() * sizeof(verifier::Word));
  for (geometry::Cell c : s.misplaced) key += geometry::toString(c);
  key.push_back('|');
  key.append(s.blockState.begin(), s.blockState.end());
  return key;
}

// One robot's local state as bytes: every field of its RobotState, and its memory.
std::string localKey(const planner::RobotState& r, const verifier::Word* memory,
                     std::size_t words) {
  std::string key = std::to_string(static_cast<int>(r.phase)) + "," +
                    std::to_string(static_cast<int>(r.heading)) + "," + std::to_string(r.flags) +
                    "," + std::to_string(r.x) + "," + std::to_string(r.y) + "," +
                    std::to_string(r.dx) + "," + std::to_string(r.dy) + "," +
                    std::to_string(r.counter) + ":";
  key.append(reinterpret_cast<const char*>(memory), words * sizeof(verifier::Word));
  return key;
}

// The abstraction's L(G) per world G, as keys.
std::map<std::string, std::set<std::string>> localSets(const geometry::ShapeMap& design,
                                                       const std::string& alg,
                                                       const planner::SwarmOptions& o,
                                                       planner::RobotVerification* run = nullptr) {
  std::map<std::string, std::set<std::string>> sets;
  planner::AnyRobotsOptions options;
  options.onShared = [&](const planner::Swarm::State& world,
                         const std::vector<planner::AnyRobotsLocal>& locals) {
    std::set<std::string>& set = sets[worldKey(world)];
    for (const planner::AnyRobotsLocal& l : locals)
      set.insert(localKey(l.robot, l.memory.data(), l.memory.size()));
  };
  const planner::RobotVerification v = planner::verifyAnyRobots(design, algorithm(alg), o, options);
  if (run) *run = v;
  return sets;
}

// The simulation lemma of docs/robots-any.md, checked state by state: every state reachable
// with `robots` robots (each robot's memory as the memory abstraction summarizes it along the
// path, for robots that remember) has its world among those the abstraction reached and each
// robot's local state in that world's L(G). Returns the concrete states checked.
std::size_t checkSimulation(const geometry::ShapeMap& design, const std::string& alg, int robots,
                            const planner::SwarmOptions& o) {
  const planner::Swarm swarm(design, algorithm(alg), robots, o);
  const bool remembers = !swarm.initial().robotMemory.empty();
  std::optional<planner::detail::MemoryFreeSwarm> machine;
  if (remembers) machine.emplace(swarm, false, false);
  const auto sets = localSets(design, alg, o);
  const std::size_t words = remembers ? swarm.initial().robotMemory.size() / swarm.robots() : 0;
  struct Reached {
    planner::Swarm::State concrete, abstract;
  };
  std::set<std::pair<std::vector<std::uint8_t>, std::vector<std::uint8_t>>> seen;
  std::deque<Reached> queue;
  std::size_t checked = 0, missing = 0;
  const auto visit = [&](planner::Swarm::State c, planner::Swarm::State a) {
    swarm.canonicalize(c);
    swarm.canonicalize(a);
    std::vector<std::uint8_t> bc, ba;
    swarm.encode(c, bc);
    if (remembers) swarm.encode(a, ba);
    if (!seen.insert({bc, ba}).second) return;
    ++checked;
    const auto set = sets.find(worldKey(a));
    if (set == sets.end()) {
      ++missing;
      return;
    }
    for (std::size_t r = 0; r < a.robots.size(); ++r) {
      const planner::RobotState& rb = a.robots[r];
      if (!rb.atStructure() && rb.phase != planner::RobotPhase::Away) continue;
      const verifier::Word* memory = remembers ? &a.robotMemory[r * words] : nullptr;
      if (!set->second.contains(localKey(rb, memory, words))) ++missing;
    }
    queue.push_back({std::move(c), std::move(a)});
  };
  planner::Swarm::State a0 = swarm.initial();
  if (remembers) a0 = machine->initial().swarm;
  visit(swarm.initial(), a0);
  std::vector<planner::Swarm::Successor> out;
  while (!queue.empty() && missing == 0) {
    const Reached p = queue.front();
    queue.pop_front();
    if (swarm.complete(p.concrete)) continue;
    for (std::size_t r = 0; r < swarm.robots(); ++r) {
      out.clear();
      swarm.successors(p.concrete, r, out, false);
      for (auto& t : out)
        visit(t.state, remembers ? machine->summarize(p.abstract, r, t.state) : t.state);
    }
  }
  CHECK(missing == 0);
  return checked;
}

}  // namespace

TEST_CASE("any robots: every state of 2 and 3 robots is simulated (1B with its memory summarized)",
          "[simulation]") {
  // The lemma behind every `correct` for any number of robots, held against the concrete
  // robots: 1B (robots that remember), and 1C and Alg 2 beside it, under every collision rule.
  std::vector<std::pair<std::string, geometry::ShapeMap>> designs;
  for (const test::LibraryShape& s : test::validLibraryShapes("shapes", 6))
    designs.emplace_back(s.path, s.design);
  designs.emplace_back("plus", shape("marker-edge = west\n.#.\n#M#\n.#.\n"));
  designs.emplace_back(
      "3 x 3 centre marker",
      geometry::readShapeFile(test::sourcePath("shapes/squares-centre/square-03.shape")));
  std::size_t checked = 0;
  for (const auto& [name, design] : designs) {
    for (const char* alg : {"1B", "1C", "2"}) {
      for (const Semantics& sem : everySemantics()) {
        // The concrete 1B states keep every robot's label maps: 3 robots on the 2 x 2 square
        // under share-sites only, none on the 9-cell square.
        const bool remembers = alg == std::string("1B");
        if (remembers && design.size() > 6) continue;
        const int most = remembers
                             ? (design.size() <= 4 && sem.name == std::string("share") ? 3 : 2)
                             : (design.size() <= 6 ? 3 : 2);
        for (int k = 2; k <= most; ++k) {
          INFO(name << " " << alg << " " << sem.name << " " << k << " robots");
          try {
            checked += checkSimulation(design, alg, k, sem.options);
          } catch (const std::invalid_argument&) {
            break;  // the design does not suit the algorithm
          }
        }
      }
    }
  }
  CHECK(checked > 100'000);
}

TEST_CASE("any robots: never correct where a count K finds a counterexample, library designs") {
  // The library's small designs under the paper's algorithms, and three designs whose
  // algorithms fail there (the test-only 1C-eager and 1C-yield, the literal Alg 2), so that the
  // sweep meets counterexamples under every collision rule.
  struct Case {
    std::string name;
    geometry::ShapeMap design;
    std::vector<std::string> algorithms;
  };
  std::vector<Case> cases;
  for (const test::LibraryShape& s : test::validLibraryShapes("shapes", 9))
    cases.push_back({s.path, s.design, {"1A", "1C", "2", "2-literal", "1B"}});
  cases.push_back({"L tromino", shape("##\nM.\n"), {"2-literal"}});
  cases.push_back({"two rows", shape("marker-edge = west\n###\nM##\n"), {"1C-eager"}});
  cases.push_back({"3 x 3",
                   geometry::readShapeFile(test::sourcePath("shapes/paper/square-03.shape")),
                   {"1C-yield"}});
  std::size_t runs = 0, proved = 0, failing = 0;
  for (const Case& c : cases) {
    for (const std::string& alg : c.algorithms) {
      for (const Semantics& sem : everySemantics()) {
        planner::SwarmOptions o = sem.options;
        o.alg2Literal = alg == "2-literal";
        const std::string name = alg == "2-literal" ? "2" : alg;
        std::optional<planner::RobotVerification> a;
        try {
          a = any(c.design, name, o);
        } catch (const std::invalid_argument&) {
          continue;  // 1A without a marker edge facing out
        }
        INFO(c.name << " " << alg << " " << sem.name);
        ++runs;
        proved += a->verdict == verifier::Verdict::Correct;
        // 1B's exact search keeps every robot's label maps: a count fewer.
        const int maxRobots =
            (sem.name == std::string("share") ? (c.design.size() <= 6 ? 4 : 3) : 2) -
            (alg == "1B" && c.design.size() > 6 ? 1 : 0);
        failing += agrees(c.design, name, o, *a, maxRobots);
      }
    }
  }
  CHECK(runs > 100);
  CHECK(proved > 40);   // the paper's algorithms under share-sites: proved
  CHECK(failing >= 8);  // the three failing algorithms, under (almost) every rule
}

TEST_CASE("any robots: wait collisions, 1A, 1C and 2 against 1 to 4 robots", "[wait]") {
  // Completion under wait rests on the check that no robots can wait for each other in a
  // cycle: on every small library design `any` is never correct where an exact count finds a
  // counterexample (1-4 robots on designs of at most 6 cells, 1-3 on those of at most 9).
  planner::SwarmOptions wait;
  wait.collisions.shareSites = false;
  std::size_t proved = 0;
  for (const test::LibraryShape& s : test::validLibraryShapes("shapes", 9)) {
    for (const std::string alg : {"1A", "1C", "2", "2-literal"}) {
      planner::SwarmOptions o = wait;
      o.alg2Literal = alg == "2-literal";
      const std::string name = alg == "2-literal" ? "2" : alg;
      std::optional<planner::RobotVerification> a;
      try {
        a = any(s.design, name, o);
      } catch (const std::invalid_argument&) {
        continue;  // 1A without a marker edge facing out
      }
      INFO(s.path << " " << alg);
      proved += a->verdict == verifier::Verdict::Correct;
      agrees(s.design, name, o, *a, s.design.size() <= 6 ? 4 : 3);
    }
  }
  CHECK(proved >= 40);
}

TEST_CASE("any robots: wait collisions, 1B against 1 to 4 robots", "[wait]") {
  // 1B's completion under wait rests on the last-attacher check, the check that every robot's
  // solo run ends and the wait-cycle check. On every small library design `any` is never
  // correct where an exact count finds a counterexample, and where it is correct every count
  // (1-4 robots on designs of at most 6 cells, 1-3 on those of at most 9) is proved too: by the
  // exact search where it finishes within its budget, else by the memory abstraction's search
  // of that count (a proof for the real robots; it never gives a counterexample, which is why
  // the exact search is asked first).
  planner::SwarmOptions wait;
  wait.collisions.shareSites = false;
  std::size_t proved = 0, confirmed = 0;
  for (const test::LibraryShape& s : test::validLibraryShapes("shapes", 9)) {
    const auto a = any(s.design, "1B", wait);
    INFO(s.path);
    REQUIRE(a.anyRobots);
    proved += a.verdict == verifier::Verdict::Correct;
    for (int k = 1; k <= (s.design.size() <= 6 ? 4 : 3); ++k) {
      INFO(k << " robots");
      const auto e = exact(s.design, "1B", k, wait, 3'000'000);
      if (e.verdict == verifier::Verdict::Counterexample)
        CHECK(a.verdict != verifier::Verdict::Correct);
      if (e.verdict != verifier::Verdict::Incomplete || a.verdict != verifier::Verdict::Correct) {
        confirmed += e.verdict == verifier::Verdict::Correct;
        continue;
      }
      const planner::Swarm swarm(s.design, algorithm("1B"), k, wait);
      REQUIRE(planner::memoryAbstractionObstacle(swarm).empty());
      planner::InterleavingOptions options;
      options.maxStates = 20'000'000;
      const auto m = planner::verifyRobotsWithoutMemory(swarm, options, true);
      CHECK(m.verdict == verifier::Verdict::Correct);
      confirmed += m.verdict == verifier::Verdict::Correct;
    }
  }
  CHECK(proved >= 12);
  CHECK(confirmed >= 3 * proved);
}

TEST_CASE("any robots: 1B robots that wait for each other in a cycle, replayed with 3 robots",
          "[wait]") {
  // The chamber of the next test under 1B: every robot's solo run ends and the robot that
  // attached last always attaches alone, but three robots inside the chamber wait for each
  // other for good. Only the wait-cycle check stands between this design and a wrong `correct`.
  const auto chamber = shape("marker-edge = west\n####\n#..#\n#.##\nM.##\n");
  planner::SwarmOptions wait;
  wait.collisions.shareSites = false;
  const auto a = any(chamber, "1B", wait);
  REQUIRE(a.verdict == verifier::Verdict::Counterexample);
  CHECK(a.anyRobots->safetyProved);
  CHECK(a.anyRobots->robotsInCounterexample == 3);
  CHECK(a.counterexample->kind == planner::RobotProperty::DeadEnd);
  CHECK(a.anyRobots->reason.find("may each wait for the next to move") != std::string::npos);
  // The exact searches of 1 and 2 robots prove the chamber; that of 3 gives the counterexample.
  REQUIRE(a.anyRobots->replays.size() == 3);
  CHECK(a.anyRobots->replays[0].second == "correct");
  CHECK(a.anyRobots->replays[1].second == "correct");
  CHECK(a.anyRobots->replays[2].second == "counterexample");
}

TEST_CASE("any robots: robots that wait for each other in a cycle, replayed with 3 robots",
          "[wait]") {
  // A chamber behind a one-wide door (not a valid design: a narrow concavity): three robots
  // inside it, each waiting for the next to move, never leave it, and the design's last blocks
  // are never attached. Two robots cannot fill the cycle.
  const auto chamber = shape("marker-edge = west\n####\n#..#\n#.##\nM.##\n");
  planner::SwarmOptions wait;
  wait.collisions.shareSites = false;
  CHECK(exact(chamber, "1C", 2, wait).verdict == verifier::Verdict::Correct);
  const auto a = any(chamber, "1C", wait);
  REQUIRE(a.verdict == verifier::Verdict::Counterexample);
  CHECK(a.anyRobots->safetyProved);
  CHECK(a.anyRobots->robotsInCounterexample == 3);
  CHECK(a.counterexample->kind == planner::RobotProperty::DeadEnd);
  CHECK(a.anyRobots->reason.find("3 robots on (1, 1), (1, 2), (2, 2)") != std::string::npos);
  CHECK(a.anyRobots->reason.find("may each wait for the next to move") != std::string::npos);
  agrees(chamber, "1C", wait, a, 3);
  // Under share-sites no robot waits on a move: proved.
  CHECK(any(chamber, "1C").verdict == verifier::Verdict::Correct);
  // Alg 2's robots reach the chamber's cycle with 2 robots.
  const auto two = any(chamber, "2", wait);
  REQUIRE(two.verdict == verifier::Verdict::Counterexample);
  CHECK(two.anyRobots->robotsInCounterexample == 2);
  CHECK(two.anyRobots->reason.find("may each wait for the next to move") != std::string::npos);
  agrees(chamber, "2", wait, two, 3);
}

TEST_CASE("any robots: a replay that reaches its memory cap is incomplete with the reason") {
  // 1C-yield's gap on the 3 x 3 square needs the exact search of 2 robots (the yield-and-walk-on
  // test below). With a replay cap of one byte above what the run holds, the first replay stops
  // at once, and no counterexample is claimed.
  const geometry::ShapeMap square =
      geometry::readShapeFile(test::sourcePath("shapes/paper/square-03.shape"));
  planner::AnyRobotsOptions options;
  options.replayMemoryBytes = 1;
  const auto a = planner::verifyAnyRobots(square, algorithm("1C-yield"), {}, options);
  CHECK(a.verdict == verifier::Verdict::Incomplete);
  CHECK(a.limit == verifier::Limit::Engine);
  REQUIRE(a.anyRobots);
  CHECK(a.anyRobots->robotsInCounterexample == 0);
  CHECK(a.anyRobots->reason.find("stopped at the replays' memory cap") != std::string::npos);
  REQUIRE(a.anyRobots->replays.size() == 1);
  CHECK(a.anyRobots->replays[0] == std::pair<std::size_t, std::string>{1, "incomplete"});
}

TEST_CASE("any robots: the yield-and-walk-on rule's 15-step gap on the 3 x 3 square") {
  const geometry::ShapeMap square =
      geometry::readShapeFile(test::sourcePath("shapes/paper/square-03.shape"));
  // One robot alone never meets the rule: the abstraction must consider a pair.
  CHECK(exact(square, "1C-yield", 1).verdict == verifier::Verdict::Correct);
  const auto two = exact(square, "1C-yield", 2);
  REQUIRE(two.verdict == verifier::Verdict::Counterexample);
  CHECK(two.counterexample->kind == planner::RobotProperty::Blocked);
  CHECK(two.counterexample->steps.size() == 15);
  const auto a = any(square, "1C-yield");
  REQUIRE(a.verdict == verifier::Verdict::Counterexample);
  CHECK(a.anyRobots->robotsInCounterexample == 2);
  CHECK(!a.anyRobots->safetyProved);
  CHECK(a.counterexample->kind == planner::RobotProperty::Blocked);
  CHECK(a.counterexample->steps == two.counterexample->steps);
  CHECK(a.counterexample->trace == std::vector<geometry::Cell>{{0, -1}, {1, 0}, {2, 0}, {2, -1}});
  // The rule Swarm has instead (the lowest id attaches, the others back off) is proved.
  CHECK(any(square, "1C").verdict == verifier::Verdict::Correct);
}

TEST_CASE("any robots: the test-only 1C-eager's blocked site, with one robot") {
  const auto rows = shape("marker-edge = west\n###\nM##\n");
  const auto a = any(rows, "1C-eager");
  REQUIRE(a.verdict == verifier::Verdict::Counterexample);
  CHECK(a.anyRobots->robotsInCounterexample == 1);
  CHECK(a.counterexample->kind == planner::RobotProperty::Blocked);
  CHECK(a.anyRobots->reason.find("a blocked site") != std::string::npos);
  agrees(rows, "1C-eager", {}, a, 3);
  // Safety proved, but the liveness argument covers only the paper's algorithms.
  const auto bar = shape("marker-edge = west\nM###\n");
  const auto b = any(bar, "1C-eager");
  CHECK(b.verdict == verifier::Verdict::Incomplete);
  CHECK(b.limit == verifier::Limit::Engine);
  CHECK(b.anyRobots->safetyProved);
  CHECK(!b.anyRobots->livenessProved);
  CHECK(b.anyRobots->reason.find("argued for the paper's algorithms") != std::string::npos);
}

TEST_CASE("any robots: the literal Alg 2's dead end on the L tromino, with one robot") {
  const auto tromino = shape("##\nM.\n");
  planner::SwarmOptions o;
  o.alg2Literal = true;
  const auto a = any(tromino, "2", o);
  CHECK(a.rules == "robots:2-literal");
  REQUIRE(a.verdict == verifier::Verdict::Counterexample);
  CHECK(a.anyRobots->safetyProved);  // no unsafe state: the design just cannot be finished
  CHECK(a.anyRobots->robotsInCounterexample == 1);
  const auto& cx = *a.counterexample;
  CHECK(cx.kind == planner::RobotProperty::DeadEnd);
  CHECK(cx.stuck);
  CHECK(cx.trace == std::vector<geometry::Cell>{{0, 1}});
  agrees(tromino, "2", o, a, 3);
  // alg2-fixed is proved there.
  CHECK(any(tromino, "2").verdict == verifier::Verdict::Correct);
}

TEST_CASE("any robots: exact counts on the 2-cell bar under 1C") {
  // M# : one shared state before the attachment (the marker) and the complete one; the counts
  // are the abstraction's own, pinned so that a change to it shows.
  const auto bar = shape("M#\n");
  const auto a = any(bar, "1C");
  REQUIRE(a.verdict == verifier::Verdict::Correct);
  CHECK(a.anyRobots->sharedStates == 2);
  CHECK(a.anyRobots->safetyProved);
  CHECK(a.anyRobots->livenessProved);
  CHECK(a.completeStates == 1);
  // Away, and each pose of the marker's outer contour with seen-row-start clear or set.
  const planner::Swarm one(bar, geometry::Algorithm::A1C, 1);
  CHECK(a.anyRobots->largestLocalSet == 1 + 2 * one.outerContour(one.initial()).size());
}

TEST_CASE("cli: verify --robots any prints \"robots\": \"any\" and the abstraction's counts") {
  test::TempDir dir;
  const std::string file = dir.write("l3.shape", "marker-edge = west\n#.\nM#\n");
  auto r = test::runCairn("verify '" + file + "' --robots any --algorithm 1C --json");
  REQUIRE(r.exitCode == 0);
  auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["robots"] == "any");
  CHECK(doc["verdict"] == "correct");
  CHECK(doc["robots_in_counterexample"].is_null());
  CHECK(doc["any_robots"]["safety_proved"] == true);
  CHECK(doc["any_robots"]["liveness_proved"] == true);
  CHECK(doc["any_robots"]["shared_states"].get<int>() >= 3);
  CHECK(doc["states"] == doc["any_robots"]["local_states"]);

  r = test::runCairn("verify '" + file + "' --robots any --algorithm 1C");
  REQUIRE(r.exitCode == 0);
  CHECK(r.out.find("robots:1C, any number of robots (share-sites") != std::string::npos);
  CHECK(r.out.find("correct for any number of robots") != std::string::npos);

  const std::string tromino = dir.write("tromino.shape", "##\nM.\n");
  r = test::runCairn("verify '" + tromino + "' --robots any --algorithm 2 --alg2-literal --json");
  REQUIRE(r.exitCode == 1);
  doc = nlohmann::json::parse(r.out);
  CHECK(doc["verdict"] == "counterexample");
  CHECK(doc["robots"] == "any");
  CHECK(doc["robots_in_counterexample"] == 1);
  CHECK(doc["counterexample"]["kind"] == "dead_end");

  // 1B's robots remember: proved through the memory abstraction's summary, completion
  // argued from the robot that attached the last block.
  r = test::runCairn("verify '" + file + "' --robots any --algorithm 1B --json");
  REQUIRE(r.exitCode == 0);
  doc = nlohmann::json::parse(r.out);
  CHECK(doc["verdict"] == "correct");
  CHECK(doc["any_robots"]["liveness_proved"] == true);
  CHECK(doc["any_robots"]["fairness"].get<std::string>().find("attached the last block") !=
        std::string::npos);

  // Wait collisions: 1C and 1B proved, with the wait schedule named.
  r = test::runCairn("verify '" + file + "' --robots any --algorithm 1C --collisions wait --json");
  REQUIRE(r.exitCode == 0);
  doc = nlohmann::json::parse(r.out);
  CHECK(doc["verdict"] == "correct");
  CHECK(doc["any_robots"]["fairness"].get<std::string>().find("(wait: ") != std::string::npos);
  r = test::runCairn("verify '" + file + "' --robots any --algorithm 1B --collisions wait --json");
  REQUIRE(r.exitCode == 0);
  doc = nlohmann::json::parse(r.out);
  CHECK(doc["verdict"] == "correct");
  CHECK(doc["any_robots"]["liveness_proved"] == true);
  CHECK(doc["any_robots"]["fairness"].get<std::string>().find("the robot that attached the last "
                                                              "block, which knows it, arrives") !=
        std::string::npos);

  // The limits stop the abstraction with exit 3 and the `limit` field: the 20 x 20 square
  // has far more than two shared states, and no machine finishes it in a millisecond.
  const std::string big = test::sourcePath("shapes/paper/square-20.shape");
  r = test::runCairn("verify '" + big + "' --robots any --algorithm 1C --max-states 2 --json");
  REQUIRE(r.exitCode == 3);
  doc = nlohmann::json::parse(r.out);
  CHECK(doc["verdict"] == "incomplete");
  CHECK(doc["limit"] == "states");
  r = test::runCairn("verify '" + big + "' --robots any --algorithm 1B --time-limit 0.001 --json");
  REQUIRE(r.exitCode == 3);
  doc = nlohmann::json::parse(r.out);
  CHECK(doc["limit"] == "time");

  r = test::runCairn("verify '" + file + "' --robots many --algorithm 1C");
  CHECK(r.exitCode == 2);
  r = test::runCairn("verify '" + file + "' --robots any --algorithm 1C --symmetry");
  CHECK(r.exitCode == 2);
}

TEST_CASE("cli: report --robots-any adds a robot-level section naming any number of robots") {
  test::TempDir dir;
  const std::string file = dir.write("l3.shape", "marker-edge = west\n#.\nM#\n");
  const std::string page = dir / "page.html";
  const auto r = test::runCairn("report '" + file + "' --robots-any --no-simulate --no-plan -o '" +
                                page + "'");
  REQUIRE(r.exitCode == 0);
  const std::string html = test::slurp(page);
  const auto at = html.find("<section id=\"robot-level\">");
  REQUIRE(at != std::string::npos);
  const std::string section = html.substr(at, html.find("</section>", at) - at);
  for (const char* alg : {"Alg 1A", "Alg 1B", "Alg 1C", "Alg 2"})
    CHECK(section.find(alg) != std::string::npos);
  CHECK(section.find("<td>any number of robots</td>") != std::string::npos);
  CHECK(html.find("cairn verify") != std::string::npos);
  CHECK(html.find("--robots any --algorithm 2") != std::string::npos);
  CHECK(html.find("--robots any --algorithm 1B") != std::string::npos);
  // Without the flag the page has no such section.
  const auto plain =
      test::runCairn("report '" + file + "' --no-simulate --no-plan -o '" + page + "'");
  REQUIRE(plain.exitCode == 0);
  CHECK(test::slurp(page).find("id=\"robot-level\"") == std::string::npos);
}
