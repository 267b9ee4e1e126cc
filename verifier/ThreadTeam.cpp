#include "verifier/ThreadTeam.h"

#include <new>
#include <system_error>

namespace cairn::verifier {

ThreadStartError::ThreadStartError(unsigned started, unsigned requested, const std::string& why)
    : std::runtime_error("could not start " + std::to_string(requested) + " threads: the system " +
                         "refused thread " + std::to_string(started + 1) + " (" + why +
                         "); ask for fewer threads or raise the process's limits"),
      started_(started),
      requested_(requested) {}

ThreadTeam::ThreadTeam(unsigned size) : size_(size < 1 ? 1 : size) {
  try {
    workers_.reserve(size_ - 1);
    for (unsigned i = 1; i < size_; ++i) workers_.emplace_back([this, i] { work(i); });
  } catch (const std::system_error& e) {
    // Without this, the vector's joinable threads would end the process (std::terminate) while
    // the started workers still wait on start_.
    const auto started = static_cast<unsigned>(workers_.size()) + 1;
    stopWorkers();
    throw ThreadStartError(started, size_, e.code().message());
  } catch (const std::bad_alloc&) {
    const auto started = static_cast<unsigned>(workers_.size()) + 1;
    stopWorkers();
    throw ThreadStartError(started, size_, "out of memory");
  }
}

ThreadTeam::~ThreadTeam() { stopWorkers(); }

void ThreadTeam::stopWorkers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
}

void ThreadTeam::run(const std::function<void(unsigned)>& f) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &f;
    pending_ = size_ - 1;
    error_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  std::exception_ptr mine;
  try {
    f(0);
  } catch (...) {
    mine = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  job_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

void ThreadTeam::work(unsigned index) {
  std::size_t seen = 0;
  for (;;) {
    const std::function<void(unsigned)>* job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      job = job_;
    }
    std::exception_ptr err;
    try {
      (*job)(index);
    } catch (...) {
      err = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (err && !error_) error_ = err;
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace cairn::verifier
