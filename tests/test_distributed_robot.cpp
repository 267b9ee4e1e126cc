// The robot-level search spread over ranks (planner/DistributedRobotSearch.h), on ranks that are
// threads of this process (an in-memory Communicator) and on LocalCommunicator: every field of
// the result must be verifyRobots()'s, whatever the number of ranks and the exchange budget.

#include <barrier>
#include <catch2/catch.hpp>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "geometry/ShapeParser.h"
#include "planner/DistributedRobotSearch.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "tests/CliRunner.h"
#include "verifier/Communicator.h"

using namespace cairn;

namespace {

// The collectives of `ranks` threads through shared slots: each call writes this rank's part,
// waits for every rank, reads, and waits again before a slot can be reused.
struct Hub {
  explicit Hub(int n) : ranks(n), barrier(n), words(n), bytes(n), sends(n) {}
  int ranks;
  std::barrier<> barrier;
  std::vector<std::vector<std::uint64_t>> words;
  std::vector<std::vector<std::uint8_t>> bytes;
  std::vector<const std::vector<std::vector<std::uint8_t>>*> sends;
};

class ThreadCommunicator final : public verifier::Communicator {
 public:
  ThreadCommunicator(Hub& hub, int rank) : hub_(hub), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return hub_.ranks; }
  void sum(std::span<std::uint64_t> v) override { reduce(v, false); }
  void max(std::span<std::uint64_t> v) override { reduce(v, true); }
  void allToAll(const std::vector<std::vector<std::uint8_t>>& send,
                std::vector<std::uint8_t>& recv, std::vector<std::size_t>& from) override {
    hub_.sends[static_cast<std::size_t>(rank_)] = &send;
    for (int r = 0; r < hub_.ranks; ++r)
      if (r != rank_) bytesSent_ += send.at(static_cast<std::size_t>(r)).size();
    hub_.barrier.arrive_and_wait();
    recv.clear();
    from.assign(1, 0);
    for (int r = 0; r < hub_.ranks; ++r) {
      const auto& part = hub_.sends[static_cast<std::size_t>(r)]->at(static_cast<std::size_t>(rank_));
      recv.insert(recv.end(), part.begin(), part.end());
      from.push_back(recv.size());
    }
    hub_.barrier.arrive_and_wait();
  }
  std::vector<std::vector<std::uint8_t>> allGather(std::span<const std::uint8_t> mine) override {
    hub_.bytes[static_cast<std::size_t>(rank_)].assign(mine.begin(), mine.end());
    hub_.barrier.arrive_and_wait();
    auto all = hub_.bytes;
    hub_.barrier.arrive_and_wait();
    return all;
  }
  std::vector<std::vector<std::uint8_t>> gather(std::span<const std::uint8_t> mine) override {
    auto all = allGather(mine);
    if (rank_ != 0) all.clear();
    return all;
  }
  // The robot-level search uses collectives only; point-to-point messages are the sweep's.
  void send(int, std::span<const std::uint8_t>) override {
    throw std::logic_error("the distributed robot search sent a point-to-point message");
  }
  bool poll(int&, std::vector<std::uint8_t>&) override {
    throw std::logic_error("the distributed robot search polled for a message");
  }

 private:
  void reduce(std::span<std::uint64_t> v, bool isMax) {
    hub_.words[static_cast<std::size_t>(rank_)].assign(v.begin(), v.end());
    hub_.barrier.arrive_and_wait();
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::uint64_t x = 0;
      for (int r = 0; r < hub_.ranks; ++r) {
        const std::uint64_t y = hub_.words[static_cast<std::size_t>(r)].at(i);
        x = isMax ? std::max(x, y) : x + y;
      }
      v[i] = x;
    }
    hub_.barrier.arrive_and_wait();
  }
  Hub& hub_;
  int rank_;
};

struct Spread {
  std::vector<planner::RobotVerification> results;  // by rank
  std::vector<planner::DistributedRobotStats> costs;
};

Spread onRanks(int ranks, const planner::Swarm& swarm, const planner::InterleavingOptions& o,
               bool reduce, bool symmetry, std::uint64_t roundBytes) {
  Hub hub(ranks);
  Spread s;
  s.results.resize(static_cast<std::size_t>(ranks));
  s.costs.resize(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      ThreadCommunicator comm(hub, r);
      planner::DistributedRobotOptions d;
      d.comm = &comm;
      d.roundBytes = roundBytes;
      s.results[static_cast<std::size_t>(r)] = planner::verifyRobotsDistributed(
          swarm, o, reduce, symmetry, d, &s.costs[static_cast<std::size_t>(r)]);
    });
  for (auto& t : threads) t.join();
  return s;
}

// Everything but the seconds, the memory and the threads.
void checkSame(const planner::RobotVerification& a, const planner::RobotVerification& b) {
  CHECK(static_cast<const planner::RobotCounts&>(a) == static_cast<const planner::RobotCounts&>(b));
  CHECK(a.verdict == b.verdict);
  CHECK(a.rules == b.rules);
  CHECK(a.reduced == b.reduced);
  CHECK(a.storedStates == b.storedStates);
  CHECK(a.storedStateBytes == b.storedStateBytes);
  CHECK(a.livenessChecked == b.livenessChecked);
  CHECK(a.depth == b.depth);
  CHECK(a.limit == b.limit);
  REQUIRE(a.symmetry.has_value() == b.symmetry.has_value());
  if (a.symmetry) {
    CHECK(a.symmetry->applied == b.symmetry->applied);
    CHECK(a.symmetry->reason == b.symmetry->reason);
    CHECK(a.symmetry->stored == b.symmetry->stored);
  }
  REQUIRE(a.counterexample.has_value() == b.counterexample.has_value());
  if (a.counterexample) {
    const auto& x = *a.counterexample;
    const auto& y = *b.counterexample;
    CHECK(x.kind == y.kind);
    CHECK(x.deadlock == y.deadlock);
    CHECK(x.stuck == y.stuck);
    CHECK(x.noReturnStep == y.noReturnStep);
    CHECK(x.path == y.path);
    CHECK(x.steps == y.steps);
    CHECK(x.trace == y.trace);
    CHECK(x.cells == y.cells);
  }
}

struct Case {
  const char* name;
  std::string design;  // shape text, or a library file when it ends in .shape
  geometry::Algorithm algorithm;
  int robots;
  bool share = true;
  bool literal = false;
  bool symmetry = false;
  std::uint64_t maxStates = 0;
};

geometry::ShapeMap designOf(const Case& c) {
  if (c.design.size() > 6 && c.design.compare(c.design.size() - 6, 6, ".shape") == 0)
    return geometry::readShapeFile(test::sourcePath(c.design));
  return geometry::parseShape(c.design, "test");
}

const std::vector<Case>& cases() {
  static const std::vector<Case> k = {
      {"correct: 1A, 3 robots, symmetry", "shapes/paper/square-02.shape", geometry::Algorithm::A1A, 3,
       true, false, true},
      {"correct: 1B, 2 robots", "shapes/paper/square-02.shape", geometry::Algorithm::A1B, 2},
      {"blocked: Alg 2 round a one-cell hole", "shapes/adversarial/hole-one-cell.shape",
       geometry::Algorithm::A2, 2},
      {"blocked: 1C with symmetry", "shapes/adversarial/hole-one-cell.shape", geometry::Algorithm::A1C,
       2, true, false, true},
      {"dead end from the start: literal Alg 2", "##\nM.\n", geometry::Algorithm::A2, 2, true, true},
      {"dead end after 20 steps: robots waiting in a notch",
       "shapes/adversarial/marker-edge-into-notch-1a.shape", geometry::Algorithm::A2, 2, false},
      {"a disconnected design: dead end, deadlocks", "shapes/adversarial/checkerboard-3x3.shape",
       geometry::Algorithm::A1C, 2},
      {"--max-states cuts a depth", "shapes/paper/square-02.shape", geometry::Algorithm::A1B, 2, true,
       false, false, 777},
      {"--max-states with symmetry", "shapes/paper/square-02.shape", geometry::Algorithm::A1A, 3, true,
       false, true, 5000},
      {"--max-states after a safety violation", "shapes/adversarial/hole-one-cell.shape",
       geometry::Algorithm::A2, 2, true, false, false, 3000},
  };
  return k;
}

planner::Swarm swarmOf(const Case& c, const geometry::ShapeMap& design) {
  planner::SwarmOptions o;
  o.collisions.shareSites = c.share;
  o.alg2Literal = c.literal;
  return planner::Swarm(design, c.algorithm, c.robots, o);
}

}  // namespace

TEST_CASE("distributed robot level: 1, 2 and 3 ranks give verifyRobots()' result") {
  std::size_t compared = 0;
  for (const Case& c : cases()) {
    INFO(c.name);
    const auto design = designOf(c);
    const planner::Swarm swarm = swarmOf(c, design);
    planner::InterleavingOptions o;
    o.maxStates = c.maxStates;
    const auto one = planner::verifyRobots(swarm, o, true, c.symmetry);
    REQUIRE(one.states > 0);
    // Without a Communicator: one process.
    checkSame(planner::verifyRobotsDistributed(swarm, o, true, c.symmetry, {}), one);
    for (int ranks : {2, 3}) {
      INFO(ranks << " ranks");
      // A small budget forces several exchange rounds per depth.
      const Spread s = onRanks(ranks, swarm, o, true, c.symmetry, 4096);
      for (const auto& v : s.results) checkSame(v, one);
      CHECK(s.costs[0].ranks == ranks);
      CHECK(s.costs[0].bytesSent > 0);
      CHECK(s.costs[0].rounds >= s.results[0].depth);
      // Complete states to walk back from, on several ranks: messages in at least one round.
      if (one.livenessChecked && one.completeStates > 0) CHECK(s.costs[0].livenessRounds > 0);
      ++compared;
    }
  }
  CHECK(compared == 2 * cases().size());
}

TEST_CASE("distributed robot level: the unreduced states, and the expected verdicts") {
  // Swarm's own states (reduce = false) distribute alike; and the cases say what they claim.
  const Case& blocked = cases()[2];
  const auto design = designOf(blocked);
  const planner::Swarm swarm = swarmOf(blocked, design);
  const auto one = planner::verifyRobots(swarm, {}, false, false);
  const Spread s = onRanks(2, swarm, {}, false, false, 1 << 16);
  checkSame(s.results[1], one);
  REQUIRE(one.counterexample);
  CHECK(one.counterexample->kind == planner::RobotProperty::Blocked);

  const Case& notch = cases()[5];
  const auto notchDesign = designOf(notch);
  const auto v = planner::verifyRobotsDistributed(swarmOf(notch, notchDesign), {}, true, false, {});
  REQUIRE(v.counterexample);
  CHECK(v.counterexample->kind == planner::RobotProperty::DeadEnd);
  CHECK(v.counterexample->stuck);
  CHECK(!v.counterexample->deadlock);
  CHECK(v.counterexample->noReturnStep.value_or(0) > 0);

  const Case& cut = cases()[7];
  const auto cutDesign = designOf(cut);
  planner::InterleavingOptions o;
  o.maxStates = cut.maxStates;
  const auto limited = onRanks(2, swarmOf(cut, cutDesign), o, true, false, 1 << 16);
  CHECK(limited.results[0].verdict == verifier::Verdict::Incomplete);
  CHECK(limited.results[0].limit == verifier::Limit::States);
  CHECK(limited.results[0].states == cut.maxStates);
}

TEST_CASE("distributed robot level: a time limit ends every rank at the same depth") {
  const auto design = geometry::readShapeFile(test::sourcePath("shapes/paper/square-03.shape"));
  const planner::Swarm swarm(design, geometry::Algorithm::A1B, 3, {});
  planner::InterleavingOptions o;
  o.timeLimitSeconds = 0.3;
  const Spread s = onRanks(2, swarm, o, true, false, 1 << 16);
  for (const auto& v : s.results) {
    CHECK(v.verdict == verifier::Verdict::Incomplete);
    CHECK(v.limit == verifier::Limit::Time);
    CHECK(!v.livenessChecked);
    checkSame(v, s.results[0]);
  }
}
