#pragma once
// The explorer's memory: fixed-size blocks carved from large slabs that are mapped once and kept
// for the whole search. On the machines cairn runs on, first touching a page costs far more than
// reusing it (seconds per GB), so released blocks go to a free list and are handed out again,
// most recently released first (still in cache), before any fresh memory is touched.
//
// Accounting: bytes() is the number of block bytes ever carved (the high-water mark of what the
// search touched); a limit makes acquire() return nullptr instead of carving past it, which the
// explorer turns into a clean "incomplete" verdict.
//
// Thread safety: acquire() and release() may be called from any thread.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

namespace cairn::verifier {

class BlockPool {
 public:
  static constexpr std::size_t kBlockBytes = 4096;

  // `limitBytes` 0 means no limit.
  explicit BlockPool(std::uint64_t limitBytes = 0);
  ~BlockPool();
  BlockPool(const BlockPool&) = delete;
  BlockPool& operator=(const BlockPool&) = delete;

  // A block of kBlockBytes, 64-byte aligned, contents unspecified; nullptr when the limit
  // forbids carving another one.
  void* acquire();
  void release(void* block);
  void release(std::span<void* const> blocks);

  std::uint64_t bytes() const { return carved_.load(std::memory_order_relaxed) * kBlockBytes; }
  std::uint64_t limit() const { return limitBytes_.load(std::memory_order_relaxed); }
  // May be called while other threads acquire (the explorer lowers it as its scratch grows).
  void setLimit(std::uint64_t limitBytes) {
    limitBytes_.store(limitBytes, std::memory_order_relaxed);
  }

 private:
  std::mutex mutex_;
  std::vector<void*> free_;
  std::vector<std::pair<void*, std::size_t>> slabs_;  // (address, bytes)
  char* next_ = nullptr;                              // next uncarved block of the newest slab
  char* end_ = nullptr;
  std::atomic<std::uint64_t> carved_{0};
  std::atomic<std::uint64_t> limitBytes_{0};
};

}  // namespace cairn::verifier
