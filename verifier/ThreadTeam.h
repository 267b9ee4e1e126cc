#pragma once
// A fixed team of threads for fork-join phases: run(f) calls f(0) on the calling thread and
// f(1) ... f(size()-1) on workers started once, and returns when all have finished. The explorer
// runs a few phases per layer, so the workers are kept rather than started per phase.
//
// An exception thrown by f on any thread is rethrown by run() on the caller (the first one).

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cairn::verifier {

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

  unsigned size_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(unsigned)>* job_ = nullptr;
  std::size_t generation_ = 0;
  unsigned pending_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
};

}  // namespace cairn::verifier
