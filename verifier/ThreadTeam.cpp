#include "verifier/ThreadTeam.h"

#include <chrono>
#include <new>
#include <system_error>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace cairn::verifier {

namespace {

// How long a waiting thread spins before it sleeps: longer than the explorer's serial work
// between two phases, short enough that a team idle between searches costs nothing to speak of.
constexpr auto kSpin = std::chrono::microseconds(200);

// Spins until done() or kSpin has passed; whether done() became true.
template <class Done>
bool spinUntil(Done done) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
#if defined(__SSE2__)
      _mm_pause();
#endif
    }
    if (std::chrono::steady_clock::now() >= until) return done();
  }
}

}  // namespace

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
    stopping_.store(true);
  }
  start_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
}

void ThreadTeam::run(const std::function<void(unsigned)>& f) {
  if (size_ > 1) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &f;
      pending_.store(size_ - 1);
      error_ = nullptr;
      generation_.fetch_add(1, std::memory_order_release);
    }
    start_.notify_all();
  }
  std::exception_ptr mine;
  try {
    f(0);
  } catch (...) {
    mine = std::current_exception();
  }
  if (size_ == 1) {
    if (mine) std::rethrow_exception(mine);
    return;
  }
  spinUntil([this] { return pending_.load(std::memory_order_acquire) == 0; });
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_.load() == 0; });
  job_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

void ThreadTeam::work(unsigned index) {
  std::size_t seen = 0;
  for (;;) {
    const std::function<void(unsigned)>* job;
    const auto woken = [&] {
      return stopping_.load(std::memory_order_acquire) ||
             generation_.load(std::memory_order_acquire) != seen;
    };
    if (!spinUntil(woken)) {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, woken);
    }
    {
      // job_ and generation_ change together under the lock; a spinner that saw the new
      // generation takes the lock once to read the job that goes with it.
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_.load()) return;
      seen = generation_.load();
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
      if (pending_.fetch_sub(1) == 1) done_.notify_one();
    }
  }
}

}  // namespace cairn::verifier
