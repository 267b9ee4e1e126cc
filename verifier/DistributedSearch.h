#pragma once
// A breadth-first driver of the structure model (verifier/StructureModel.h) spread over the ranks
// of a Communicator (verifier/Communicator.h: Open MPI under mpirun, or one process), with
// checkpoints at layer boundaries.
//
// Every state is owned by one rank, chosen by a hash of its projection P, so that all protocol
// states of one P live together (the `states` count is then a sum of per-rank counts). Per layer
// each rank expands the keys it owns, sorts and deduplicates its successors per owner, and sends
// them, delta-encoded (verifier/KeyCoding.h), in rounds of all-to-all exchanges: a round when a
// rank's outgoing successors reach a budget, and one at the end of the layer. Each rank then
// deduplicates what it received; that is its share of the next layer. Counts are summed; the
// counterexample is the least violating key of the first violating layer over all ranks, walked
// back layer by layer: every rank tries the model's candidate predecessors it owns, and the first
// candidate in the model's order wins, as in verifier::explore(). So the verdict, every count and
// the counterexample equal verifier::explore()'s whatever the number of ranks.
//
// Earlier layers are kept delta-encoded (for the counterexample); a checkpoint is every rank's
// layers gathered on rank 0, written through a callback, and a resume reads one back on every
// rank, each keeping the keys it owns, so a run may be resumed on another number of ranks.
// The driver is single-threaded per rank; SearchOptions::threads, pool and
// successorBudgetBytes tune machinery it does not have and do not apply; a listener is refused
// (std::invalid_argument), since no one process checks every state. Limits, the cancel flag and
// progress go through verifier/search/LimitGuard.h, agreed between the ranks.

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/ShapeMap.h"
#include "verifier/Communicator.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchTypes.h"

namespace cairn::verifier {

// A checkpoint that cannot be resumed here: truncated, not a checkpoint, or written for another
// design, rule set, options or version. what() says which, naming both values.
class CheckpointMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown on every rank but 0 when rank 0 failed (its checkpoint could not be written): rank 0
// throws the failure itself and reports it.
class PeerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DistributedOptions {
  Communicator* comm = nullptr;  // null: one process
  // What the run is ("key=value" lines: version, design, rules, options); stored in every
  // checkpoint and compared line by line on resume.
  std::string fingerprint;
  // A checkpoint's bytes to continue from (read by every rank); none: start at the marker.
  // Bytes that are not a whole checkpoint of this very run (empty ones included) are a
  // CheckpointMismatch, never a fresh start.
  std::optional<std::string> resume;
  // Rank 0 hands every checkpoint to this; null: none are written. It may throw; the search
  // then ends on every rank, rank 0 rethrowing.
  std::function<void(const std::string&)> writeCheckpoint;
  // At most one checkpoint per this many seconds (0: at every layer boundary); one is always
  // written when a limit or an interruption stops the search at a layer boundary.
  double checkpointEvery = 0;
  // Successor bytes a rank gathers before an exchange round.
  std::uint64_t roundBytes = std::uint64_t{32} << 20;
};

// What the distribution cost, for the JSON's `mpi` object and bench/RESULTS.md.
struct DistributedStats {
  int ranks = 1;
  std::uint64_t bytesSent = 0;      // over all ranks, to other ranks
  std::uint64_t rounds = 0;         // all-to-all exchanges
  std::uint64_t checkpoints = 0;    // written
  std::size_t resumedLayer = 0;     // the layer a resume continued at (0: none)
  std::vector<double> layerSeconds; // per layer expanded by this run, as rank 0 saw it
};

// The checksum a checkpoint ends with (FNV-1a, 64 bits, stored little-endian): of every byte
// before it.
std::uint64_t checkpointChecksum(std::string_view bytes);

// verifier::explore() of `rules` on `design`, spread over options' ranks. Throws
// CheckpointMismatch for a checkpoint it cannot resume, std::length_error as explore() does, and
// std::invalid_argument for options.listener (states are checked on every rank: none is called).
// \pre rules was made by a RuleSetInfo for this very design (same marker)
Verification exploreDistributed(const geometry::ShapeMap& design, const RuleSet& rules,
                                std::string_view rulesName, const SearchOptions& options,
                                const DistributedOptions& distributed,
                                DistributedStats* cost = nullptr);

}  // namespace cairn::verifier
