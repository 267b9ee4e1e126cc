// Benchmark: the 20 x 20 square, 10 robots, 10 runs (seeds 1..10) with
// each of the four algorithms, on Fig. 7's designs (reports/Fig7Report.h: corner marker for 1A,
// centre for the others). Target: at most 30 s in total. The peer, in the same process and at the
// same settings, is the 10 x 10 square: a quarter of the blocks, so the ratio shows how the cost
// of a run grows with the design (perimeter steps grow faster than the block count for 1A, whose
// robots walk from the marker every trip). Also prints perimeter steps per second, the
// simulator's throughput, which should be about the same for both sizes if a step costs O(1).
// Not a test: run by hand, figures go to bench/RESULTS.md.
//
//   bench_simulate [side] [runs] [robots]     (default 20 10 10)

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "planner/Simulator.h"
#include "reports/Fig7Report.h"

using namespace cairn;

namespace {

struct Timing {
  double seconds = 0;
  std::uint64_t steps = 0;
  int incomplete = 0;
};

Timing timeRuns(int side, geometry::Algorithm a, int runs, int robots) {
  const geometry::ShapeMap design = reports::fig7Square(side, reports::defaultMarker(a));
  Timing t;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < runs; ++r) {
    planner::SimulationOptions o;
    o.algorithm = a;
    o.robots = robots;
    o.seed = 1 + static_cast<std::uint64_t>(r);
    planner::RunResult res;
    try {
      res = planner::simulateRun(design, o);
    } catch (const std::logic_error& e) {  // a run short of the design, unexplained
      res.endReason = e.what();
    }
    t.steps += res.steps;
    if (!res.complete) {
      ++t.incomplete;
      std::fprintf(stderr, "incomplete: side %d, %s, seed %llu (%s)\n", side,
                   std::string(geometry::toString(a)).c_str(),
                   static_cast<unsigned long long>(o.seed), res.endReason.c_str());
    }
  }
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int side = argc > 1 ? std::atoi(argv[1]) : 20;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 10;
  const int robots = argc > 3 ? std::atoi(argv[3]) : 10;
  const int peerSide = side / 2;
  if (side < 4 || runs < 1 || robots < 1) {
    std::fprintf(stderr, "usage: bench_simulate [side >= 4] [runs >= 1] [robots >= 1]\n");
    return 2;
  }
  std::printf("bench_simulate: %d x %d square vs %d x %d (peer), %d robots, %d runs, seeds 1..%d\n",
              side, side, peerSide, peerSide, robots, runs, runs);
  std::printf("%-4s %12s %14s %12s %14s %8s %16s\n", "alg", "seconds", "steps", "peer s",
              "peer steps", "ratio", "Msteps/s (peer)");
  double total = 0, peerTotal = 0;
  int incomplete = 0;
  for (geometry::Algorithm a : {geometry::Algorithm::A1A, geometry::Algorithm::A1B,
                                geometry::Algorithm::A1C, geometry::Algorithm::A2}) {
    const Timing big = timeRuns(side, a, runs, robots);
    const Timing peer = timeRuns(peerSide, a, runs, robots);
    total += big.seconds;
    peerTotal += peer.seconds;
    incomplete += big.incomplete + peer.incomplete;
    std::printf("%-4s %12.3f %14llu %12.3f %14llu %8.1f %7.2f (%5.2f)\n",
                std::string(geometry::toString(a)).c_str(), big.seconds,
                static_cast<unsigned long long>(big.steps), peer.seconds,
                static_cast<unsigned long long>(peer.steps),
                peer.seconds > 0 ? big.seconds / peer.seconds : 0.0,
                big.seconds > 0 ? big.steps / big.seconds / 1e6 : 0.0,
                peer.seconds > 0 ? peer.steps / peer.seconds / 1e6 : 0.0);
  }
  std::printf("total %.3f s (target <= 30 s: %s); peer total %.3f s; incomplete runs: %d\n", total,
              total <= 30 ? "met" : "MISSED", peerTotal, incomplete);
  return incomplete == 0 ? 0 : 1;
}
