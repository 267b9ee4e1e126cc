// bench_robot_memory FILE ROBOTS [ALGORITHM]
//
// What multiplies the robot-level state space of an algorithm with robot memory (1B: a label
// map and the temporary map of the current Locating walk per robot, and the Locating counter of
// its lost detection). A plain breadth-first search over Swarm's canonical states (one
// std::unordered_set of encodings, a FIFO queue of states), the naive peer of
// `cairn verify --robots`, counts the reachable states and, beside them, how many remain distinct
// when a field is dropped from each: the walk maps, the label maps, the Locating counters, and
// both memories together. Those are not reductions (dropping a field changes what the robots
// do); they bound what any exact merging of that field could gain.
//
// The same states are then counted by planner::verifyRobots (one thread, the stored encoding of
// the real search), and the two counts must agree: the program exits 1 if they do not.
//
// Prints one JSON object on stdout: design, cells, algorithm, robots, states, verify_states,
// without_walk_maps, without_label_maps, without_counters, without_counters_or_maps,
// naive_seconds, verify_seconds, naive_over_verify.

#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

#include "geometry/ShapeParser.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"

namespace {

using cairn::planner::RobotPhase;
using cairn::planner::Swarm;

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One set of encodings per view of the state.
class Projections {
 public:
  explicit Projections(const Swarm& swarm) : swarm_(swarm), words_(swarm.words()) {}

  void add(const Swarm::State& s) {
    Swarm::State v = s;
    zeroMaps(v, /*labelMaps=*/false);
    insert(withoutWalk_, v);
    v = s;
    zeroMaps(v, /*labelMaps=*/true);
    insert(withoutLabel_, v);
    v = s;
    for (auto& robot : v.robots)
      if (robot.phase == RobotPhase::Locating) robot.counter = 0;
    insert(withoutCounter_, v);
    std::fill(v.robotMemory.begin(), v.robotMemory.end(), 0);
    insert(withoutAll_, v);
  }

  std::size_t withoutWalk() const { return withoutWalk_.size(); }
  std::size_t withoutLabel() const { return withoutLabel_.size(); }
  std::size_t withoutCounter() const { return withoutCounter_.size(); }
  std::size_t withoutAll() const { return withoutAll_.size(); }

 private:
  // Per robot, the label map then the walk map (Swarm::State::robotMemory); empty for algorithms
  // without robot memory.
  void zeroMaps(Swarm::State& s, bool labelMaps) const {
    if (s.robotMemory.empty()) return;
    for (std::size_t r = 0; r < s.robots.size(); ++r)
      std::fill_n(s.robotMemory.begin() + static_cast<std::ptrdiff_t>((2 * r + (labelMaps ? 0 : 1)) * words_),
                  words_, 0);
  }
  void insert(std::unordered_set<std::string>& set, const Swarm::State& s) {
    bytes_.clear();
    swarm_.encode(s, bytes_);
    set.emplace(bytes_.begin(), bytes_.end());
  }

  const Swarm& swarm_;
  std::size_t words_;
  std::vector<std::uint8_t> bytes_;
  std::unordered_set<std::string> withoutWalk_, withoutLabel_, withoutCounter_, withoutAll_;
};

int run(const char* file, int robots, const std::string& algorithm) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "bench_robot_memory: cannot read %s\n", file);
    return 2;
  }
  std::ostringstream text;
  text << in.rdbuf();
  const auto design = cairn::geometry::parseShape(text.str(), file);
  const auto* info = cairn::planner::findRobotAlgorithm(algorithm);
  if (!info) {
    std::fprintf(stderr, "bench_robot_memory: no robot algorithm %s\n", algorithm.c_str());
    return 2;
  }
  const Swarm swarm(design, *info, robots);

  const auto t0 = Clock::now();
  std::unordered_set<std::string> seen;
  std::deque<Swarm::State> queue;
  Projections projections(swarm);
  std::vector<std::uint8_t> bytes;
  auto visit = [&](Swarm::State s) {
    swarm.canonicalize(s);
    bytes.clear();
    swarm.encode(s, bytes);
    if (seen.emplace(bytes.begin(), bytes.end()).second) queue.push_back(std::move(s));
  };
  visit(swarm.initial());
  std::vector<Swarm::Successor> out;
  while (!queue.empty()) {
    const Swarm::State s = std::move(queue.front());
    queue.pop_front();
    projections.add(s);
    if (swarm.complete(s)) continue;  // goals are not expanded, as in the verifier
    for (std::size_t r = 0; r < swarm.robots(); ++r) {
      out.clear();
      swarm.successors(s, r, out, false);
      for (auto& o : out) visit(std::move(o.state));
    }
  }
  const double naiveSeconds = secondsSince(t0);

  const auto t1 = Clock::now();
  cairn::planner::InterleavingOptions options;
  options.threads = 1;
  const auto v = cairn::planner::verifyRobots(swarm, options);
  const double verifySeconds = secondsSince(t1);

  std::printf(
      "{\"design\": \"%s\", \"cells\": %zu, \"algorithm\": \"%s\", \"robots\": %d, "
      "\"states\": %zu, \"verify_states\": %llu, \"without_walk_maps\": %zu, "
      "\"without_label_maps\": %zu, \"without_counters\": %zu, "
      "\"without_counters_or_maps\": %zu, \"naive_seconds\": %.2f, \"verify_seconds\": %.2f, "
      "\"naive_over_verify\": %.1f}\n",
      file, design.size(), algorithm.c_str(), robots, seen.size(),
      static_cast<unsigned long long>(v.states), projections.withoutWalk(),
      projections.withoutLabel(), projections.withoutCounter(), projections.withoutAll(),
      naiveSeconds, verifySeconds, verifySeconds > 0 ? naiveSeconds / verifySeconds : 0.0);
  if (v.states != seen.size()) {
    std::fprintf(stderr, "bench_robot_memory: verifyRobots counts %llu states, the plain search %zu\n",
                 static_cast<unsigned long long>(v.states), seen.size());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: bench_robot_memory FILE ROBOTS [ALGORITHM (default 1B)]\n");
    return 2;
  }
  try {
    return run(argv[1], std::stoi(argv[2]), argc == 4 ? argv[3] : "1B");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_robot_memory: %s\n", e.what());
    return 2;
  }
}
