#include "verifier/SweepDistribution.h"

#include <time.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "verifier/DistributedSearch.h"
#include "verifier/Interrupt.h"
#include "verifier/ThreadTeam.h"
#include "verifier/WireBytes.h"

namespace cairn::verifier::sweep {

using geometry::Cell;

namespace {

// ---- the bytes of a message ---------------------------------------------------------------------

class Writer {
 public:
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u32(std::uint32_t v) { putU32(out_, v); }
  void u64(std::uint64_t v) { putU64(out_, v); }
  void i32(int v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void count(std::size_t n) { u64(n); }
  void cells(const std::vector<Cell>& cs) {
    count(cs.size());
    for (Cell c : cs) {
      i32(c.x);
      i32(c.y);
    }
  }
  void bytes(const std::vector<std::uint8_t>& b) {
    count(b.size());
    out_.insert(out_.end(), b.begin(), b.end());
  }
  std::vector<std::uint8_t>& data() { return out_; }

 private:
  std::vector<std::uint8_t> out_;
};

class Reader : public WireReader<std::runtime_error> {
 public:
  explicit Reader(const std::vector<std::uint8_t>& in)
      : WireReader(in, "a malformed sweep message between ranks") {}
  std::uint8_t u8() { return bytes(1)[0]; }
  int i32() { return static_cast<int>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  // A count of items of at least `itemBytes` each, checked against what is left.
  std::size_t count(std::size_t itemBytes) {
    const std::uint64_t n = u64();
    if (itemBytes != 0 && n > remaining() / itemBytes) fail();
    return static_cast<std::size_t>(n);
  }
  std::vector<Cell> cells() {
    std::vector<Cell> cs(count(8));
    for (Cell& c : cs) {
      c.x = i32();
      c.y = i32();
    }
    return cs;
  }
  std::vector<std::uint8_t> bytes() {
    const auto b = WireReader::bytes(count(1));
    return {b.begin(), b.end()};
  }
  using WireReader::bytes;
};

void putFailure(Writer& w, const SweepFailure& f) {
  w.u8(f.where.orientation.index());
  w.u32(f.where.markerIndex);
  w.u8(f.where.edge ? static_cast<std::uint8_t>(*f.where.edge) + 1 : 0);
  w.u32(f.where.weight);
  w.u8(static_cast<std::uint8_t>(f.kind));
  w.cells(f.trace);
  w.cells(f.cells);
}

SweepFailure getFailure(Reader& r) {
  SweepFailure f;
  f.where.orientation = geometry::Symmetry(r.u8());
  f.where.markerIndex = r.u32();
  if (const std::uint8_t e = r.u8(); e != 0)
    f.where.edge = static_cast<geometry::Direction>((e - 1) & 3);
  f.where.weight = r.u32();
  f.kind = static_cast<Property>(std::min<std::uint8_t>(r.u8(), 2));
  f.trace = r.cells();
  f.cells = r.cells();
  return f;
}

void putCounts(Writer& w, const std::array<std::uint64_t, 3>& c) {
  for (std::uint64_t v : c) w.u64(v);
}

std::array<std::uint64_t, 3> getCounts(Reader& r) {
  std::array<std::uint64_t, 3> c{};
  for (std::uint64_t& v : c) v = r.u64();
  return c;
}

void putChunk(Writer& w, const Chunk& c) {
  w.u64(c.first);
  w.f64(c.cpuSeconds);
  w.count(c.results.size());
  for (const DesignResult& d : c.results) {
    w.u8(d.buildable ? 1 : 0);
    w.count(d.outcomes.size());
    for (const DesignOutcome& o : d.outcomes) {
      for (std::uint64_t v : {o.classes, o.raw, o.orientations, o.states, o.maxStates,
                              o.transitions, o.correct, o.incomplete, o.counterexamplesRaw})
        w.u64(v);
      putCounts(w, o.counterexamples);
      w.f64(o.seconds);
      w.count(o.failures.size());
      for (const SweepFailure& f : o.failures) putFailure(w, f);
    }
  }
}

std::unique_ptr<Chunk> getChunk(Reader& r) {
  auto c = std::make_unique<Chunk>();
  c->first = r.u64();
  c->cpuSeconds = r.f64();
  c->results.resize(r.count(9));
  for (DesignResult& d : c->results) {
    d.buildable = r.u8() != 0;
    d.outcomes.resize(r.count(8 * 13));
    for (DesignOutcome& o : d.outcomes) {
      for (std::uint64_t* v : {&o.classes, &o.raw, &o.orientations, &o.states, &o.maxStates,
                               &o.transitions, &o.correct, &o.incomplete, &o.counterexamplesRaw})
        *v = r.u64();
      o.counterexamples = getCounts(r);
      o.seconds = r.f64();
      o.failures.resize(r.count(27));
      for (SweepFailure& f : o.failures) f = getFailure(r);
    }
  }
  c->done = true;
  return c;
}

void putRow(Writer& w, const SweepRow& row) {
  w.i32(row.cells);
  for (std::uint64_t v : {row.designsTotal, row.designs, row.buildable, row.orientations,
                          row.markers, row.markersRaw, row.states, row.maxStates,
                          row.transitions, row.correct, row.incomplete, row.counterexamplesRaw,
                          row.failingDesigns, row.buildableFailingDesigns,
                          row.buildableCounterexamples})
    w.u64(v);
  putCounts(w, row.counterexamples);
  w.f64(row.cpuSeconds);
  w.f64(row.wallSeconds);
  w.u8(row.firstFailingDesign ? 1 : 0);
  if (row.firstFailingDesign) w.u64(*row.firstFailingDesign);
  w.u8(row.firstFailure ? 1 : 0);
  if (row.firstFailure) putFailure(w, *row.firstFailure);
  w.cells(row.firstFailingCells);
}

SweepRow getRow(Reader& r) {
  SweepRow row;
  row.cells = r.i32();
  for (std::uint64_t* v : {&row.designsTotal, &row.designs, &row.buildable, &row.orientations,
                           &row.markers, &row.markersRaw, &row.states, &row.maxStates,
                           &row.transitions, &row.correct, &row.incomplete,
                           &row.counterexamplesRaw, &row.failingDesigns,
                           &row.buildableFailingDesigns, &row.buildableCounterexamples})
    *v = r.u64();
  row.counterexamples = getCounts(r);
  row.cpuSeconds = r.f64();
  row.wallSeconds = r.f64();
  if (r.u8() != 0) row.firstFailingDesign = r.u64();
  if (r.u8() != 0) row.firstFailure = getFailure(r);
  row.firstFailingCells = r.cells();
  return row;
}

// What a rank other than 0 sends: results, idle, how many chunks it wants, its own limit.
struct Request {
  struct Result {
    int cells = 0;
    std::uint64_t chunk = 0;
    std::vector<std::uint8_t> bytes;  // putChunk
  };
  std::vector<Result> results;
  bool idle = false;
  std::uint32_t want = 0;
  Limit limit = Limit::None;
  std::uint64_t bytesSent = 0;  // by that rank so far
};

std::vector<std::uint8_t> encode(const Request& q) {
  Writer w;
  w.u8(q.idle ? 1 : 0);
  w.u32(q.want);
  w.u8(static_cast<std::uint8_t>(q.limit));
  w.u64(q.bytesSent);
  w.count(q.results.size());
  for (const Request::Result& x : q.results) {
    w.i32(x.cells);
    w.u64(x.chunk);
    w.bytes(x.bytes);
  }
  return std::move(w.data());
}

Request decodeRequest(const std::vector<std::uint8_t>& bytes) {
  Reader r(bytes);
  Request q;
  q.idle = r.u8() != 0;
  q.want = r.u32();
  q.limit = static_cast<Limit>(r.u8());
  q.bytesSent = r.u64();
  q.results.resize(r.count(20));
  for (Request::Result& x : q.results) {
    x.cells = r.i32();
    x.chunk = r.u64();
    x.bytes = r.bytes();
  }
  return q;
}

// What rank 0 replies: chunks to verify, or the end of the sweep.
enum class ReplyKind : std::uint8_t { Work = 0, End = 1, Failed = 2 };

struct Assignment {
  int cells = 0;
  std::uint64_t chunk = 0, first = 0;
};

std::vector<std::uint8_t> workReply(bool stop, int cells, const std::vector<Assignment>& work) {
  Writer w;
  w.u8(static_cast<std::uint8_t>(ReplyKind::Work));
  w.u8(stop ? 1 : 0);
  w.count(work.size());
  for (const Assignment& a : work) {
    w.i32(cells);
    w.u64(a.chunk);
    w.u64(a.first);
  }
  return std::move(w.data());
}

std::vector<std::uint8_t> endReply(const SweepResult* result) {
  Writer w;
  if (result == nullptr) {
    w.u8(static_cast<std::uint8_t>(ReplyKind::Failed));
    return std::move(w.data());
  }
  w.u8(static_cast<std::uint8_t>(ReplyKind::End));
  w.count(result->state.rows.size());
  for (const auto& rows : result->state.rows) {
    w.count(rows.size());
    for (const SweepRow& row : rows) putRow(w, row);
  }
  w.u8(static_cast<std::uint8_t>(result->limit));
  w.i32(result->stoppedAtCells);
  w.u64(result->stoppedAfterDesigns);
  w.f64(result->seconds);
  const SweepDistribution& d = result->distribution;
  w.i32(d.ranks);
  w.count(d.designsByRank.size());
  for (std::uint64_t v : d.designsByRank) w.u64(v);
  w.u64(d.bytesSent);
  w.u64(d.messages);
  return std::move(w.data());
}

SweepResult decodeEnd(Reader& r) {
  SweepResult result;
  result.state.rows.resize(r.count(8));
  for (auto& rows : result.state.rows) {
    rows.resize(r.count(8));
    for (SweepRow& row : rows) row = getRow(r);
  }
  result.limit = static_cast<Limit>(r.u8());
  result.stoppedAtCells = r.i32();
  result.stoppedAfterDesigns = r.u64();
  result.seconds = r.f64();
  result.distribution.ranks = r.i32();
  result.distribution.designsByRank.resize(r.count(8));
  for (std::uint64_t& v : result.distribution.designsByRank) v = r.u64();
  result.distribution.bytesSent = r.u64();
  result.distribution.messages = r.u64();
  return result;
}

// How long the main thread sleeps when nothing has arrived: short next to a chunk of designs,
// long enough that a waiting rank does not keep a core busy.
constexpr auto kPollPause = std::chrono::microseconds(500);

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

// ---- verifying a chunk -------------------------------------------------------------------------

std::unique_ptr<Chunk> verifyChunk(const geometry::FreePolyominoes& designs, std::uint64_t first,
                                   const std::vector<SweepRules>& rules,
                                   const std::function<Limit()>& stopNow, Limit& stoppedBy) {
  auto chunk = std::make_unique<Chunk>();
  chunk->first = first;
  const std::uint64_t last = std::min<std::uint64_t>(designs.size(), first + kChunkDesigns);
  timespec t0{}, t1{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
  for (std::uint64_t i = first; i < last; ++i) {
    if (const Limit l = stopNow(); l != Limit::None) {
      stoppedBy = l;
      return nullptr;
    }
    const std::vector<Cell> cells = designs[i];
    DesignResult d;
    d.buildable = robotBuildable(cells);
    d.outcomes.reserve(rules.size());
    for (const SweepRules& r : rules) {
      d.outcomes.push_back(sweepDesign(cells, r));
      // A design whose search a limit cut short has no result yet: the chunk is abandoned
      // as a whole, so that the sweep continues from its first design.
      if (const Limit l = d.outcomes.back().stoppedBy; l != Limit::None) {
        stoppedBy = l;
        return nullptr;
      }
    }
    chunk->results.push_back(std::move(d));
  }
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
  chunk->cpuSeconds = static_cast<double>(t1.tv_sec - t0.tv_sec) +
                      1e-9 * static_cast<double>(t1.tv_nsec - t0.tv_nsec);
  chunk->done = true;
  return chunk;
}

// ---- rank 0 ------------------------------------------------------------------------------------

Coordinator::Coordinator(Communicator& comm)
    : comm_(comm),
      waiting_(static_cast<std::size_t>(comm.size()), false),
      wanted_(static_cast<std::size_t>(comm.size()), 0),
      bytesSent_(static_cast<std::size_t>(comm.size()), 0) {}

void Coordinator::reply(int rank, const std::vector<std::uint8_t>& bytes) {
  comm_.send(rank, bytes);
  waiting_[static_cast<std::size_t>(rank)] = false;
  ++messages_;
}

void Coordinator::serveSize(const Size& size) {
  if (!remote()) return;
  // Up to `want` chunks of this size, as rank 0's own threads take them: from the same counter.
  const auto take = [&](std::uint32_t want) {
    std::vector<Assignment> work;
    while (work.size() < want && !size.stopping()) {
      const std::uint64_t c = size.nextChunk->fetch_add(1);
      if (c >= size.chunks) break;
      work.push_back({size.cells, c, size.from + c * kChunkDesigns});
    }
    return work;
  };
  std::vector<std::uint8_t> bytes;
  for (;;) {
    if (const Limit l = size.limitReached(); l != Limit::None) size.requestStop(l);
    if (size.finished() || size.stopping()) return;
    // Ranks left waiting when there was nothing to hand out.
    for (int r = 1; r < comm_.size(); ++r)
      if (waiting_[static_cast<std::size_t>(r)]) {
        const std::vector<Assignment> work = take(wanted_[static_cast<std::size_t>(r)]);
        if (!work.empty()) reply(r, workReply(false, size.cells, work));
      }
    int from = 0;
    if (!comm_.poll(from, bytes)) {
      std::this_thread::sleep_for(kPollPause);
      continue;
    }
    const Request q = decodeRequest(bytes);
    const auto r = static_cast<std::size_t>(from);
    bytesSent_[r] = q.bytesSent;
    for (const Request::Result& x : q.results) {
      // A chunk of another size can only be late news of a stopped sweep: nothing to fold.
      if (x.cells != size.cells || x.chunk >= size.chunks) continue;
      Reader in(x.bytes);
      std::unique_ptr<Chunk> chunk = getChunk(in);
      chunk->rank = from;
      size.deliver(x.chunk, std::move(chunk));
    }
    if (q.limit != Limit::None) size.requestStop(q.limit);
    const bool stopping = size.stopping();
    const std::vector<Assignment> work = stopping ? std::vector<Assignment>{} : take(q.want);
    if (!work.empty() || !q.idle) {
      reply(from, workReply(stopping, size.cells, work));
    } else {
      waiting_[r] = true;
      wanted_[r] = q.want;
    }
  }
}

void Coordinator::finish(SweepResult* result) {
  if (!remote()) return;
  std::vector<std::uint8_t> bytes;
  const auto allWaiting = [&] {
    for (int r = 1; r < comm_.size(); ++r)
      if (!waiting_[static_cast<std::size_t>(r)]) return false;
    return true;
  };
  while (!allWaiting()) {
    int from = 0;
    if (!comm_.poll(from, bytes)) {
      std::this_thread::sleep_for(kPollPause);
      continue;
    }
    const Request q = decodeRequest(bytes);
    bytesSent_[static_cast<std::size_t>(from)] = q.bytesSent;
    // Nothing more to hand out, nothing more to fold: busy ranks are told to stop.
    if (q.idle)
      waiting_[static_cast<std::size_t>(from)] = true;
    else
      reply(from, workReply(true, 0, {}));
  }
  if (result == nullptr) {
    for (int r = 1; r < comm_.size(); ++r) reply(r, endReply(nullptr));
    return;
  }
  // The figures as they will stand once the last replies below are sent.
  std::vector<std::uint64_t> byRank = std::move(result->distribution.designsByRank);
  messages_ += static_cast<std::uint64_t>(comm_.size() - 1);
  result->distribution = stats();
  result->distribution.designsByRank = std::move(byRank);
  const std::vector<std::uint8_t> end = endReply(result);
  // Rank 0's own figure counts the result it sends too (the others' copy cannot hold its size).
  result->distribution.bytesSent += end.size() * static_cast<std::uint64_t>(comm_.size() - 1);
  messages_ -= static_cast<std::uint64_t>(comm_.size() - 1);
  for (int r = 1; r < comm_.size(); ++r) reply(r, end);
}

SweepDistribution Coordinator::stats() const {
  SweepDistribution d;
  d.ranks = comm_.size();
  d.bytesSent = comm_.bytesSent();
  for (std::size_t r = 1; r < bytesSent_.size(); ++r) d.bytesSent += bytesSent_[r];
  d.messages = messages_;
  return d;
}

// ---- every other rank --------------------------------------------------------------------------

SweepResult serveSweep(const SweepOptions& options, Communicator& comm) {
  const auto start = Clock::now();
  const unsigned threads = options.threads == 0 ? 1 : options.threads;
  std::mutex mutex;
  std::condition_variable work;  // the verifying threads wait on it
  std::deque<Assignment> queue;
  unsigned busy = 0;
  std::vector<Request::Result> outbox;
  Limit ownLimit = Limit::None;  // a limit this rank hit
  bool stop = false;             // no more chunks: rank 0 said so, or this rank stopped
  bool failed = false;
  std::shared_ptr<const geometry::FreePolyominoes> designs;  // of the size last handed out

  const auto stopNow = [&]() -> Limit {
    if (interruptRequested()) return Limit::Interrupted;
    if (options.timeLimitSeconds > 0 && since(start) >= options.timeLimitSeconds)
      return Limit::Time;
    std::lock_guard<std::mutex> lock(mutex);
    return stop ? Limit::Interrupted : Limit::None;  // rank 0's stop: the chunk is dropped
  };

  const auto verifyLoop = [&] {
    for (;;) {
      Assignment a;
      std::shared_ptr<const geometry::FreePolyominoes> of;
      {
        std::unique_lock<std::mutex> lock(mutex);
        work.wait(lock, [&] { return stop || !queue.empty(); });
        if (stop) return;
        a = queue.front();
        queue.pop_front();
        ++busy;
        if (!designs || designs->cells() != a.cells) {
          // Every thread waits for the enumeration of a new size: they all need it.
          designs = std::make_shared<const geometry::FreePolyominoes>(a.cells, options.holes);
        }
        of = designs;
      }
      Limit stoppedBy = Limit::None;
      std::unique_ptr<Chunk> chunk = verifyChunk(*of, a.first, options.rules, stopNow, stoppedBy);
      Request::Result result;
      if (chunk) {
        Writer w;
        putChunk(w, *chunk);
        result = {a.cells, a.chunk, std::move(w.data())};
      }
      std::lock_guard<std::mutex> lock(mutex);
      --busy;
      if (chunk) {
        outbox.push_back(std::move(result));
      } else if (stoppedBy == Limit::Time || stoppedBy == Limit::Interrupted) {
        if (!stop && ownLimit == Limit::None) ownLimit = stoppedBy;
        stop = true;
        queue.clear();
        work.notify_all();
      }
    }
  };

  SweepResult result;
  bool peerFailed = false;
  ThreadTeam team(threads + 1);
  team.run([&](unsigned t) {
    if (t != 0) {
      try {
        verifyLoop();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        failed = stop = true;
        work.notify_all();
        throw;
      }
      return;
    }
    // The main thread: requests and replies.
    try {
      bool outstanding = false, lastEmpty = false, idleSent = false;
      std::vector<std::uint8_t> bytes;
      for (;;) {
        if (!outstanding) {
          Request q;
          {
            std::lock_guard<std::mutex> lock(mutex);
            if (failed) return;
            const bool idle = queue.empty() && busy == 0;
            const std::size_t held = queue.size() + busy;
            q.want = stop ? 0
                          : static_cast<std::uint32_t>(std::max<std::size_t>(2 * threads, held) -
                                                       held);
            if (ownLimit != Limit::None) {
              q.limit = ownLimit;
            }
            if (!outbox.empty() || (q.want > 0 && !lastEmpty) || (idle && !idleSent) ||
                ownLimit != Limit::None) {
              q.results = std::move(outbox);
              outbox.clear();
              q.idle = idle;
              idleSent = idle;
              ownLimit = Limit::None;  // told once
              outstanding = true;
            }
          }
          if (outstanding) {
            q.bytesSent = comm.bytesSent();
            comm.send(0, encode(q));
          }
        }
        int from = 0;
        if (!outstanding || !comm.poll(from, bytes)) {
          std::this_thread::sleep_for(kPollPause);
          continue;
        }
        outstanding = false;
        Reader r(bytes);
        const auto kind = static_cast<ReplyKind>(r.u8());
        if (kind == ReplyKind::End || kind == ReplyKind::Failed) {
          if (kind == ReplyKind::End) result = decodeEnd(r);
          peerFailed = kind == ReplyKind::Failed;
          std::lock_guard<std::mutex> lock(mutex);
          stop = true;
          queue.clear();
          work.notify_all();
          return;
        }
        const bool stopNowToo = r.u8() != 0;
        const std::size_t n = r.count(20);
        std::lock_guard<std::mutex> lock(mutex);
        for (std::size_t i = 0; i < n; ++i) {
          Assignment a;
          a.cells = r.i32();
          a.chunk = r.u64();
          a.first = r.u64();
          if (!stop) queue.push_back(a);
        }
        if (stopNowToo) {
          stop = true;
          queue.clear();
        }
        lastEmpty = n == 0;
        if (n != 0) idleSent = false;
        work.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      failed = stop = true;
      work.notify_all();
      throw;
    }
  });
  if (peerFailed) throw PeerFailure("rank 0 failed");
  return result;
}

}  // namespace cairn::verifier::sweep
