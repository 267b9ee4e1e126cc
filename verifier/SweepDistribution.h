#pragma once
// runSweep (verifier/Sweep.h) spread over the ranks of a Communicator: how the designs of a size
// are handed out and their results come back. Internal to the verifier; `cairn sweep --mpi`
// reaches it through SweepOptions::comm.
//
// The designs of a size are cut into chunks of kChunkDesigns, in enumeration order, as the
// threads of one process share them. Rank 0 hands chunks out as the ranks ask for them: a rank
// asks for up to two chunks per thread it has beyond those it holds, so that it never waits for
// its next chunk, and a rank whose designs are slow simply asks less often (dynamic handout; no
// rank is given a fixed share). Every result goes back to rank 0, which folds it exactly where the
// threads of one process would (in enumeration order), so every count, every failing design and
// every file is the single-process run's whatever the number of ranks.
//
// The protocol is request and reply between rank 0 and each other rank, never anything else:
// a rank sends one message (the results it finished, whether it is idle, how many chunks it
// wants, and whether it hit a limit of its own) and sends the next only after rank 0 replied.
// Rank 0 replies at once, except to an idle rank when there is nothing to hand out: that reply
// waits until the next size starts or the sweep ends. So no two ranks ever send to each other at
// once, and an idle rank costs nothing. On each rank the main thread alone talks to the others
// (MPI_THREAD_FUNNELED), polling with short sleeps; the verifying threads never do.
//
// Limits: every rank checks the time limit on its own clock and verifier/Interrupt.h between
// designs, and tells rank 0; rank 0 then stops, tells every rank in its next reply, waits until
// every rank is idle and sends every rank the final SweepResult (the completed prefix in
// enumeration order it folded), so every rank returns the same result, limit and position.
// A failure on rank 0 ends the others in the same orderly way, with PeerFailure.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "geometry/Polyominoes.h"
#include "verifier/Communicator.h"
#include "verifier/Sweep.h"

namespace cairn::verifier::sweep {

inline constexpr std::uint64_t kChunkDesigns = 16;

struct DesignResult {
  bool buildable = false;
  std::vector<DesignOutcome> outcomes;  // per rule set
};

struct Chunk {
  std::uint64_t first = 0;
  std::vector<DesignResult> results;
  double cpuSeconds = 0;
  bool done = false;
  int rank = 0;  // the rank that verified it
};

// Verifies designs [first, first + kChunkDesigns) (those that exist) under every rule set.
// `stopNow` is asked before each design; when it says anything but Limit::None, or a limit cut
// a design's search short (DesignOutcome::stoppedBy), the chunk is abandoned (null is returned,
// nothing of it is folded) and `stoppedBy` set to that limit.
std::unique_ptr<Chunk> verifyChunk(const geometry::FreePolyominoes& designs, std::uint64_t first,
                                   const std::vector<SweepRules>& rules,
                                   const std::function<Limit()>& stopNow, Limit& stoppedBy);

// Rank 0's side: the other ranks of `comm`, asking for chunks and sending results.
class Coordinator {
 public:
  explicit Coordinator(Communicator& comm);

  // Whether there are other ranks at all.
  bool remote() const { return comm_.size() > 1; }

  // One size under way: chunk c is designs [from + c * kChunkDesigns, ...).
  struct Size {
    int cells = 0;
    std::uint64_t from = 0, chunks = 0;
    std::atomic<std::uint64_t>* nextChunk = nullptr;  // shared with rank 0's own threads
    // Hands a chunk verified elsewhere to the fold (takes the fold's lock itself).
    std::function<void(std::uint64_t chunk, std::unique_ptr<Chunk>)> deliver;
    std::function<bool()> finished;  // every chunk folded
    std::function<bool()> stopping;  // the sweep is stopping (limit or failure)
    std::function<void(Limit)> requestStop;
    std::function<Limit()> limitReached;  // rank 0's own clock and interruption
  };
  // Serves the other ranks until the size is finished or the sweep stops. Runs on the main
  // thread while rank 0's own threads verify.
  void serveSize(const Size& size);

  // When the sweep has ended: waits until every rank is idle, sets result's distribution
  // figures but designsByRank, and sends every rank `result` (null: rank 0 failed; the others
  // throw PeerFailure).
  void finish(SweepResult* result);

  SweepDistribution stats() const;

 private:
  void reply(int rank, const std::vector<std::uint8_t>& bytes);

  Communicator& comm_;
  std::vector<bool> waiting_;            // per rank: its last message is not answered yet
  std::vector<std::uint32_t> wanted_;    // per rank: chunks it asked for in that message
  std::vector<std::uint64_t> bytesSent_;  // per rank but 0: as it last reported
  std::uint64_t messages_ = 0;
};

// Every rank but 0: asks rank 0 for chunks, verifies them on options.threads threads and sends
// the results back until rank 0 ends the sweep; returns the result rank 0 sent. Throws
// PeerFailure when rank 0 failed.
SweepResult serveSweep(const SweepOptions& options, Communicator& comm);

}  // namespace cairn::verifier::sweep
