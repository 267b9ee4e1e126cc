// The memory abstraction of robot-level verification (planner/MemoryAbstraction.h): the game
// solver on a hand-made graph; the abstraction's steps against the real robots' (every reachable
// 1B state, its memory forgotten, is an abstract state, and its steps are exactly those of the
// abstraction under its memory's answers); its verdicts against the exact search; the CLI.

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "geometry/ShapeParser.h"
#include "planner/InterleavingSearch.h"
#include "planner/MemoryAbstraction.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "planner/protocols/RobotProtocol.h"
#include "tests/CliRunner.h"

using namespace cairn;
using planner::InterleavingGraph;
using planner::Swarm;
using planner::detail::MemoryFreeSwarm;

namespace {

// A graph of n states with the given edges, expanded in id order; `complete` states are goals.
InterleavingGraph gameGraph(std::size_t n, const std::vector<std::vector<std::uint32_t>>& edges,
                            const std::set<std::uint32_t>& complete) {
  InterleavingGraph g;
  g.edgeBegin = {0};
  for (std::uint32_t s = 0; s < n; ++s) {
    g.flags.push_back(complete.count(s) ? InterleavingGraph::kComplete
                                        : InterleavingGraph::kExpanded);
    for (std::uint32_t t : edges[s]) g.edges.push_back(t);
    g.edgeBegin.push_back(g.edges.size());
  }
  g.parent.assign(n, 0);
  g.via.assign(n, 0);
  g.level.assign(n, 0);
  return g;
}

geometry::ShapeMap shapeFile(const std::string& relative) {
  return geometry::readShapeFile(test::sourcePath(relative));
}

std::string bytesOf(const MemoryFreeSwarm& m, const MemoryFreeSwarm::State& s) {
  std::vector<std::uint8_t> b;
  m.encode(s, b);
  return {b.begin(), b.end()};
}

// Every reachable state of the real robots, canonical, each with the abstract state of a path
// to it (the summary of its memory depends on the path: who attached last).
struct Reached {
  Swarm::State concrete;
  Swarm::State abstract;
};
std::vector<Reached> reachable(const Swarm& swarm, const MemoryFreeSwarm& machine) {
  std::set<std::pair<std::vector<std::uint8_t>, std::string>> seen;
  std::vector<Reached> all;
  std::deque<Reached> queue;
  auto visit = [&](Swarm::State s, Swarm::State a) {
    swarm.canonicalize(s);
    std::vector<std::uint8_t> b;
    swarm.encode(s, b);
    if (seen.insert({b, bytesOf(machine, {a})}).second) {
      all.push_back({s, a});
      queue.push_back({std::move(s), std::move(a)});
    }
  };
  visit(swarm.initial(), machine.initial().swarm);
  std::vector<Swarm::Successor> out;
  while (!queue.empty()) {
    const Reached p = queue.front();
    queue.pop_front();
    if (swarm.complete(p.concrete)) continue;
    for (std::size_t r = 0; r < swarm.robots(); ++r) {
      out.clear();
      swarm.successors(p.concrete, r, out, false);
      for (auto& o : out) visit(o.state, machine.summarize(p.abstract, r, o.state));
    }
  }
  return all;
}

// The abstract states the machine reaches, by their encodings.
std::map<std::string, MemoryFreeSwarm::State> abstractStates(const MemoryFreeSwarm& m) {
  std::map<std::string, MemoryFreeSwarm::State> seen;
  std::deque<MemoryFreeSwarm::State> queue;
  auto visit = [&](const MemoryFreeSwarm::State& s) {
    if (seen.emplace(bytesOf(m, s), s).second) queue.push_back(s);
  };
  visit(m.initial());
  std::vector<MemoryFreeSwarm::Successor> out;
  while (!queue.empty()) {
    const MemoryFreeSwarm::State s = queue.front();
    queue.pop_front();
    if (m.complete(s)) continue;
    for (std::size_t r = 0; r < m.robots(); ++r) {
      out.clear();
      m.successors(s, r, out, false);
      for (const auto& o : out) visit(o.state);
    }
  }
  return seen;
}

// The steps of every robot from abstract state s under `answers`, as encodings.
std::multiset<std::string> stepsUnder(const MemoryFreeSwarm& m, const MemoryFreeSwarm::State& s,
                                      std::uint32_t answers) {
  std::multiset<std::string> steps;
  std::vector<MemoryFreeSwarm::Successor> out;
  for (std::size_t r = 0; r < m.robots(); ++r) {
    out.clear();
    m.stepsUnder(s, answers, r, out);
    for (const auto& o : out) steps.insert(bytesOf(m, o.state));
  }
  return steps;
}

// A state's successors for one robot as the game reads them: choices, of answers, of targets.
using Choices = std::vector<std::vector<std::multiset<std::string>>>;
Choices choicesOf(const MemoryFreeSwarm& m, const std::vector<MemoryFreeSwarm::Successor>& out) {
  Choices c;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (k == 0 || (!out[k].joined && !out[k].orElse)) c.emplace_back();
    if (!out[k].orElse || k == 0) c.back().emplace_back();
    c.back().back().insert(bytesOf(m, out[k].state));
  }
  return c;
}

struct Design {
  const char* name;
  geometry::ShapeMap shape;
  int robots;
};

std::vector<Design> provedDesigns() {
  return {{"L tromino", geometry::parseShape("#.\nM#\n", "L3"), 2},
          {"2 x 2 square", shapeFile("shapes/paper/square-02.shape"), 2},
          {"2 x 2 square", shapeFile("shapes/paper/square-02.shape"), 3},
          {"6 cells", shapeFile("shapes/adversarial/crlf-no-trailing-newline.shape"), 2},
          // The marker can be enclosed: the summary (who attached last) is kept.
          {"plus", geometry::parseShape(".#.\n#M#\n.#.\n", "plus"), 2},
          // A robot arriving after the marker is enclosed, knowing nothing else, is lost.
          {"plus and a corner", geometry::parseShape(".#.\n#M#\n.##\n", "plus+1"), 2}};
}

}  // namespace

TEST_CASE("the game: a state is won when the scheduler can force a complete state") {
  //   0 -> [1, 2] (the adversary's);  1 -> 3 (complete), 4;  2 -> 4, 5;  4 -> 4;  5 -> [3]
  InterleavingGraph g = gameGraph(6, {{1, 2}, {3, 4}, {4, 5}, {}, {4}, {3}}, {3});
  g.joined = {false, true, false, false, false, false, false, false};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{true, true, true, true, false, true});

  // The adversary at 0 may now go to 4, which never completes; a repeated edge changes nothing.
  g = gameGraph(6, {{1, 4, 1}, {3, 4}, {4, 5}, {}, {4}, {3}}, {3});
  g.joined = {false, true, true, false, false, false, false, false, false};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{false, true, true, true, false, true});

  // Without successors a state is won only if complete, whoever moves there.
  CHECK(planner::canForceComplete(gameGraph(2, {{}, {}}, {})) == std::vector<bool>{false, false});
}

TEST_CASE("the game: a run of joined edges is one choice, won once all its targets are") {
  // 0 -> [1, 2] or [3, 1]; 1 complete; 2 -> 2 (never completes); 3 -> [1, 1] (a repeated target).
  const std::vector<std::vector<std::uint32_t>> edges = {{1, 2, 3, 1}, {}, {2}, {1, 1}};
  InterleavingGraph g = gameGraph(4, edges, {1});
  g.joined = {false, true, false, true, false, false, true};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{true, true, false, true});

  // The run [3, 1] now ends in 2 as well: neither choice of 0 is won.
  g = gameGraph(4, {{1, 2, 3, 2}, {}, {2}, {1, 1}}, {1});
  g.joined = {false, true, false, true, false, false, true};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{false, true, false, true});

  // Unjoined, every edge is a choice of its own.
  g.joined.assign(g.edges.size(), false);
  CHECK(planner::canForceComplete(g) == std::vector<bool>{true, true, false, true});

  // A run that contains its own source is won only through another choice.
  g = gameGraph(2, {{0, 1}, {}}, {1});
  g.joined = {false, true};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{false, true});
}

TEST_CASE("the game: an answer of several edges is won once one of its targets is") {
  // 0 -> one choice of two answers, [1 or 2] and [3 or 2]; 1 complete; 2 -> 2; 3 -> [1].
  InterleavingGraph g = gameGraph(4, {{1, 2, 3, 2}, {}, {2}, {1}}, {1});
  g.joined = {false, false, true, false, false, false};
  g.orElse = {false, true, false, true, false, false};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{true, true, false, true});

  // The second answer is now [2 or 2]: the adversary picks it and 0 is lost.
  g = gameGraph(4, {{1, 2, 2, 2}, {}, {2}, {1}}, {1});
  g.joined = {false, false, true, false, false, false};
  g.orElse = {false, true, false, true, false, false};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{false, true, false, true});

  // One answer of several targets is a choice of each: [2 or 3] wins 0 through 3.
  g = gameGraph(4, {{2, 3}, {}, {2}, {1}}, {1});
  g.joined = {false, false, false, false};
  g.orElse = {false, true, false, false};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{true, true, false, true});

  // An answer counts once however many of its targets are won: [1 or 1] and [2] is lost.
  g = gameGraph(4, {{1, 1, 2}, {}, {2}, {1}}, {1});
  g.joined = {false, false, true, false, false};
  g.orElse = {false, true, false, false, false};
  CHECK(planner::canForceComplete(g) == std::vector<bool>{false, true, false, true});
}

TEST_CASE("1B without memory: every reachable state is an abstract one, with the same steps") {
  // Every design under the default collisions, and the 2 x 2 square under the others.
  std::vector<std::pair<Design, planner::SwarmOptions>> cases;
  for (const Design& d : provedDesigns()) cases.push_back({d, {}});
  const Design square{"2 x 2 square", shapeFile("shapes/paper/square-02.shape"), 2};
  for (int variant = 0; variant < 3; ++variant) {
    planner::SwarmOptions o;
    if (variant == 0) o.collisions.shareSites = false;
    if (variant == 1) o.collisions.dropOnRobot = true;
    if (variant == 2) o.collisions.firstWins = true;
    cases.push_back({square, o});
  }
  // The full-tour questions asked, and the reachable states whose robot has made one.
  std::size_t toured = 0, lost = 0;
  for (const auto& [d, options] : cases) {
    INFO(d.name << ", " << d.robots << " robots, " << planner::toString(options.collisions));
    const Swarm swarm(d.shape, geometry::Algorithm::A1B, d.robots, options);
    const MemoryFreeSwarm machine(swarm, false);
    const std::map<std::string, MemoryFreeSwarm::State> abstract = abstractStates(machine);
    const auto& protocol = *swarm.protocol().memory();
    std::size_t asked = 0;
    for (const Reached& p : reachable(swarm, machine)) {
      const Swarm::State& s = p.concrete;
      REQUIRE(abstract.count(bytesOf(machine, {p.abstract})) == 1);
      // The answers this state's memory gives.
      const std::vector<planner::MemoryQuestion> questions = machine.questions(p.abstract);
      const std::uint32_t answers = protocol.memoryAnswers(s, questions);
      for (std::size_t i = 0; i < questions.size(); ++i)
        if (!questions[i].readOnSite) {  // 1B's other question: has the walk made a full tour?
          ++toured;
          lost += answers >> i & 1u;
        }
      asked += !questions.empty();
      // The real steps, abstracted, are the abstraction's under those answers: the memory is
      // read only through the questions and the summary.
      std::multiset<std::string> real;
      std::vector<Swarm::Successor> out;
      if (!swarm.complete(s))
        for (std::size_t r = 0; r < swarm.robots(); ++r) {
          out.clear();
          swarm.successors(s, r, out, false);
          for (auto& o : out)
            real.insert(bytesOf(machine, {machine.summarize(p.abstract, r, o.state)}));
        }
      REQUIRE(real == (swarm.complete(s) ? std::multiset<std::string>{}
                                         : stepsUnder(machine, {p.abstract}, answers)));
    }
    CHECK(asked > 0);
  }
  CHECK(toured > lost);
  CHECK(lost > 0);
}

TEST_CASE("1B without memory proves what the exact search proves, with and without symmetry") {
  for (const Design& d : provedDesigns()) {
    INFO(d.name << ", " << d.robots << " robots");
    const Swarm swarm(d.shape, geometry::Algorithm::A1B, d.robots);
    const auto exact = planner::verifyRobots(swarm, {});
    REQUIRE(exact.verdict == verifier::Verdict::Correct);
    const auto plain = planner::verifyRobotsWithoutMemory(swarm, {});
    CHECK(plain.verdict == verifier::Verdict::Correct);
    REQUIRE(plain.abstraction);
    CHECK(plain.abstraction->unsafeStates == 0);
    CHECK(plain.abstraction->undecidedStates == 0);
    // Fewer states than the robots with their memories have.
    CHECK(plain.states < exact.states);
    const auto symmetric = planner::verifyRobotsWithoutMemory(swarm, {}, true);
    REQUIRE(symmetric.symmetry);
    CHECK(symmetric.symmetry->applied);
    CHECK(symmetric.verdict == verifier::Verdict::Correct);
    CHECK(symmetric.states == plain.states);
    CHECK(symmetric.transitions == plain.transitions);
    CHECK(symmetric.completeStates == plain.completeStates);
    CHECK(symmetric.symmetry->stored.states < plain.states);
    // The game where the adversary always answers every question first: the same abstract
    // states and verdict, more sets of answers to shared questions (there every robot shares
    // every question; decomposed, only robots whose steps read a common question do).
    const auto full = planner::verifyRobotsWithoutMemory(swarm, {}, false, false);
    CHECK(full.verdict == verifier::Verdict::Correct);
    CHECK(full.states == plain.states);
    CHECK(full.completeStates == plain.completeStates);
    REQUIRE(full.abstraction);
    CHECK(full.abstraction->undecidedStates == 0);
    CHECK(full.abstraction->sharedAnswers > plain.abstraction->sharedAnswers);
  }
}

TEST_CASE("1B without memory: a group's choice gives its robots' steps under every answer") {
  // With shared sites robots meet and share questions. Not decomposed, the state's one choice
  // is every set of answers, each with every robot's steps under it (or the state itself).
  // Decomposed, the choices' answers multiply to every set of answers (groups read disjoint
  // questions), each answer's targets are steps under some answers, and every robot's steps
  // under every answer are in some choice.
  std::size_t shared = 0, offered = 0;
  for (int robots : {2, 3}) {
    const Swarm swarm(shapeFile("shapes/paper/square-02.shape"), geometry::Algorithm::A1B, robots);
    for (bool decomposed : {true, false}) {
      INFO(robots << " robots, decomposed " << decomposed);
      const MemoryFreeSwarm machine(swarm, true, decomposed);
      std::vector<MemoryFreeSwarm::Successor> out;
      for (const auto& [bytes, s] : abstractStates(machine)) {
        if (machine.complete(s)) continue;
        const std::size_t questions = machine.questions(s.swarm).size();
        REQUIRE(questions <= MemoryFreeSwarm::kMaxGroupQuestions);
        std::set<std::string> all;  // every robot's steps under every answer
        for (std::uint32_t a = 0; a < (1u << questions); ++a)
          for (const std::string& t : stepsUnder(machine, s, a)) all.insert(t);
        std::set<std::string> given;
        std::size_t product = 1;
        for (std::size_t r = 0; r < machine.robots(); ++r) {
          out.clear();
          machine.successors(s, r, out, false);
          const Choices choices = choicesOf(machine, out);
          if (!decomposed && questions > 0) {
            REQUIRE(choices.size() == (r == 0 ? 1u : 0u));
            if (r == 0) {
              REQUIRE(choices[0].size() == (std::size_t{1} << questions));
              for (std::uint32_t a = 0; a < (1u << questions); ++a) {
                const std::multiset<std::string> steps = stepsUnder(machine, s, a);
                CHECK(choices[0][a] == (steps.empty() ? std::multiset<std::string>{bytes} : steps));
              }
            }
          }
          for (const auto& choice : choices) {
            CHECK(std::has_single_bit(choice.size()));
            product *= choice.size();
            for (const auto& answer : choice) {
              offered += answer.size() > 1;
              for (const std::string& t : answer) {
                CHECK((all.count(t) == 1 || t == bytes));
                given.insert(t);
              }
            }
          }
        }
        CHECK(product == (std::size_t{1} << questions));
        for (const std::string& t : all) CHECK(given.count(t) == 1);
      }
      shared += machine.sharedAnswers();
    }
  }
  CHECK(shared > 0);
  CHECK(offered > 0);
}

TEST_CASE("1B without memory, 4 robots: either game proves the 2 x 2 square") {
  const Swarm swarm(shapeFile("shapes/paper/square-02.shape"), geometry::Algorithm::A1B, 4);
  // Either game: the same abstract states and verdict.
  const auto picked = planner::verifyRobotsWithoutMemory(swarm, {}, true);
  const auto full = planner::verifyRobotsWithoutMemory(swarm, {}, true, false);
  CHECK(picked.verdict == verifier::Verdict::Correct);
  CHECK(full.verdict == verifier::Verdict::Correct);
  CHECK(full.states == picked.states);
  CHECK(full.completeStates == picked.completeStates);
}

TEST_CASE("1B without memory on a design the exact search refutes does not say correct") {
  // A thin hole: the exact search finds a blocked site; the abstraction finds unsafe abstract
  // states and cannot decide (it never gives counterexamples).
  const auto hole = shapeFile("shapes/adversarial/hole-thin-interior.shape");
  const Swarm swarm(hole, geometry::Algorithm::A1B, 1);
  REQUIRE(planner::verifyRobots(swarm, {}).verdict == verifier::Verdict::Counterexample);
  std::vector<std::uint64_t> unsafe;
  for (bool symmetry : {false, true})
    for (bool decomposed : {true, false}) {
      const auto v = planner::verifyRobotsWithoutMemory(swarm, {}, symmetry, decomposed);
      CHECK(v.verdict == verifier::Verdict::Incomplete);
      CHECK(v.limit == verifier::Limit::Engine);
      REQUIRE(v.abstraction);
      CHECK(v.abstraction->unsafeStates > 0);
      CHECK_FALSE(v.counterexample);
      unsafe.push_back(v.abstraction->unsafeStates);
    }
  CHECK(std::count(unsafe.begin(), unsafe.end(), unsafe.front()) == 4);
}

TEST_CASE("verify --abstract-memory: reports, exit codes and refusals") {
  const std::string square = test::sourcePath("shapes/paper/square-02.shape");
  SECTION("a proof: exit 0, the abstraction's counts in the JSON and the text") {
    auto r = test::runCairn("verify '" + square +
                            "' --robots 2 --algorithm 1B --abstract-memory --json");
    CHECK(r.exitCode == 0);
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc["verdict"] == "correct");
    REQUIRE(doc["memory_abstraction"].is_object());
    CHECK(doc["memory_abstraction"]["undecided_states"] == 0);
    CHECK(doc["memory_abstraction"]["unsafe_states"] == 0);
    CHECK(doc["memory_abstraction"]["shared_answers"].is_number_unsigned());
    r = test::runCairn("verify '" + square + "' --robots 2 --algorithm 1B --abstract-memory");
    CHECK(r.exitCode == 0);
    CHECK(r.out.find("memory abstracted:") != std::string::npos);
    CHECK(r.out.find("a proof for the real robots") != std::string::npos);
    // Without it, no such field.
    r = test::runCairn("verify '" + square + "' --robots 2 --algorithm 1B --json");
    CHECK(nlohmann::json::parse(r.out)["memory_abstraction"].is_null());
  }
  SECTION("undecided: exit 3, limit engine, and what to run instead") {
    const std::string hole = test::sourcePath("shapes/adversarial/hole-thin-interior.shape");
    auto r =
        test::runCairn("verify '" + hole + "' --robots 1 --algorithm 1B --abstract-memory --json");
    CHECK(r.exitCode == 3);
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc["verdict"] == "incomplete");
    CHECK(doc["limit"] == "engine");
    CHECK(doc["limit_detail"]["option"] == "--abstract-memory");
    CHECK(doc["memory_abstraction"]["unsafe_states"].get<long>() > 0);
    r = test::runCairn("verify '" + hole + "' --robots 1 --algorithm 1B --abstract-memory");
    CHECK(r.exitCode == 3);
    CHECK(r.out.find("run without --abstract-memory for the exact search") != std::string::npos);
  }
  SECTION("a budget's stop names what may finish: the abstraction where it applies") {
    const std::string plus = test::sourcePath("shapes/adversarial/plus-cross.shape");
    const std::string capped = "' --robots 3 --max-states 1000 --algorithm ";
    auto r = test::runCairn("verify '" + plus + capped + "1B --json");
    CHECK(r.exitCode == 3);
    auto doc = nlohmann::json::parse(r.out);
    CHECK(doc["limit"] == "states");
    CHECK(doc["rules"] == "robots:1B");
    CHECK(doc["limit_detail"]["instead"] ==
          nlohmann::json::parse(R"(["--abstract-memory", "--symmetry"])"));
    r = test::runCairn("verify '" + plus + capped + "1B");
    CHECK(r.out.find("the exact search may not finish this design: try --abstract-memory (") !=
          std::string::npos);
    // 1C keeps no robot memory to forget; what was asked for already is not offered again.
    r = test::runCairn("verify '" + plus + capped + "1C --json");
    CHECK(nlohmann::json::parse(r.out)["limit_detail"]["instead"] ==
          nlohmann::json::parse(R"(["--symmetry"])"));
    r = test::runCairn("verify '" + plus + capped + "1B --abstract-memory --symmetry --json");
    CHECK(r.exitCode == 3);
    CHECK_FALSE(nlohmann::json::parse(r.out)["limit_detail"].contains("instead"));
    // A proof offers nothing.
    r = test::runCairn("verify '" + square + "' --robots 2 --algorithm 1B");
    CHECK(r.exitCode == 0);
    CHECK(r.out.find("may not finish") == std::string::npos);
  }
  SECTION("refusals: usage errors, exit 2") {
    auto r = test::runCairn("verify '" + square + "' --robots 2 --algorithm 1C --abstract-memory");
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("keeps no robot memory") != std::string::npos);
    r = test::runCairn("verify '" + square + "' --rules row --abstract-memory");
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("--abstract-memory need --robots") != std::string::npos);
    r = test::runCairn("verify '" + square + "' --robots 7 --algorithm 1B --abstract-memory");
    CHECK(r.exitCode == 2);
    CHECK(r.err.find("at most 6 robots") != std::string::npos);
  }
}
