#pragma once
// A fixed team of threads for fork-join phases: run(f) calls f(0) on the calling thread and
// f(1) ... f(size()-1) on workers started once, and returns when all have finished. The explorer
// runs a few phases per layer, so the workers are kept rather than started per phase.
//
// Between phases a waiting thread (a worker before the next phase, the caller before the last
// worker finishes) first spins for a short while and only then sleeps: the explorer's serial
// work between two phases takes tens of microseconds, less than waking a sleeping thread costs
// on a virtual machine, and small layers run a few hundred phases a second.
//
// An exception thrown by f on any thread is rethrown by run() on the caller (the first one).
//
// When the system refuses a thread (RLIMIT_NPROC, address space under ulimit -v, the kernel's
// thread limit), the constructor stops and joins the workers it did start and throws
// ThreadStartError: a team is all its threads or none, because the callers divide their work
// among size() of them and would wait for ever on a share nobody runs.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace cairn::verifier {

class ThreadStartError : public std::runtime_error {
 public:
  ThreadStartError(unsigned started, unsigned requested, const std::string& why);
  unsigned started() const { return started_; }
  unsigned requested() const { return requested_; }

 private:
  unsigned started_, requested_;
};

class ThreadTeam {
 public:
  // \pre size >= 1
  explicit ThreadTeam(unsigned size);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  unsigned size() const { return size_; }
  void run(const std::function<void(unsigned)>& f);

 private:
  void work(unsigned index);
  void stopWorkers();

  unsigned size_;
  std::vector<std::thread> workers_;
  // generation_ and pending_ change under mutex_ (so that a sleeper cannot miss a change) but
  // are atomics so that a spinning thread may read them without it.
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(unsigned)>* job_ = nullptr;  // published by generation_
  std::atomic<std::size_t> generation_{0};
  std::atomic<unsigned> pending_{0};
  std::atomic<bool> stopping_{false};
  std::exception_ptr error_;
};

}  // namespace cairn::verifier
