#pragma once
// Robot-level verification (planner/RobotVerifier.h) spread over the ranks of a Communicator
// (verifier/Communicator.h: Open MPI under mpirun, or one process).
//
// Every state is owned by one rank, chosen by a hash of its stored encoding (StoredSwarm, the
// bytes verifyRobots() stores). The search runs breadth-first, a BFS depth at a time: each rank
// expands the states of the depth it owns and sends every successor to its owner, with the
// parent's global id and (robot, choice), in rounds of all-to-all exchanges (a round when a
// rank's outgoing bytes reach a budget, and one at the end of the depth). The owner keeps, per
// state, the predecessors it was sent (rank and local index: what the backward pass needs) and,
// for a state new at this depth, the least (parent id, robot, choice) it was reached by.
//
// Global ids are verifyRobots()'s: the order in which a sequential breadth-first search meets
// the states, which is the order of those least (parent id, step) pairs. They are numbered per
// depth by a sort spread over the ranks (each rank sorts the pairs of one range of parent ids;
// parent ids are dense, so the ranges split the work evenly), so "the first violating state" and
// every parent link are the single-process search's, and so is where --max-states cuts a depth.
//
// When the search finished, "can reach a complete state" and "can still attach a block" are
// decided by backward reachability in rounds: each rank propagates over the predecessors it
// owns, sends the rest to their owners, until a global sum says no rank sent anything. The
// counterexample's trace is walked back through the parent links, one owner at a time.
//
// So the verdict, every count (states, transitions, complete states, deadlocks, stuck,
// violations, with robot symmetry the stored ones too), the depth, livenessChecked and the
// counterexample with its trace equal verifyRobots()'s for any number of ranks. A time limit,
// an interruption or --max-memory ends the search at the start of the depth being expanded, on
// every rank alike (which depth that is depends on the run, as in verifyRobots()).
// Single-threaded per rank; InterleavingOptions::threads is ignored.

#include <cstdint>
#include <vector>

#include "planner/InterleavingSearch.h"
#include "planner/RobotVerifier.h"
#include "planner/Swarm.h"
#include "verifier/Communicator.h"

namespace cairn::planner {

struct DistributedRobotOptions {
  verifier::Communicator* comm = nullptr;  // null: one process
  // Bytes a rank gathers before an exchange round (successors; "can reach" messages).
  std::uint64_t roundBytes = std::uint64_t{16} << 20;
};

// What the distribution cost, for the JSON's `mpi` object and bench/RESULTS.md.
struct DistributedRobotStats {
  int ranks = 1;
  std::uint64_t bytesSent = 0;       // over all ranks, to other ranks
  std::uint64_t rounds = 0;          // all-to-all exchanges of the breadth-first search
  std::uint64_t livenessRounds = 0;  // ... of the backward reachability
  std::vector<double> layerSeconds;  // per BFS depth, as rank 0 saw it
};

// verifyRobots(swarm, options, reduce, symmetry), spread over distributed.comm's ranks; every
// rank returns the same result (peakMemoryBytes: the largest rank's; seconds: this rank's).
// Throws std::length_error as verifyRobots() does.
RobotVerification verifyRobotsDistributed(const Swarm& swarm, const InterleavingOptions& options,
                                          bool reduce, bool symmetry,
                                          const DistributedRobotOptions& distributed,
                                          DistributedRobotStats* cost = nullptr);

}  // namespace cairn::planner
