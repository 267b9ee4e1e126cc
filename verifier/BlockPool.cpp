#include "verifier/BlockPool.h"

#include <sys/mman.h>

#include <new>

namespace cairn::verifier {

namespace {

// Slabs are reserved, not touched: only the blocks handed out ever become resident. 64 MB keeps
// the number of mappings small; transparent huge pages halve the cost of the first touch.
constexpr std::size_t kSlabBytes = std::size_t{64} << 20;
constexpr std::size_t kFirstSlabBytes = std::size_t{4} << 20;

}  // namespace

BlockPool::BlockPool(std::uint64_t limitBytes) : limitBytes_(limitBytes) {}

BlockPool::~BlockPool() {
  for (auto [p, n] : slabs_) ::munmap(p, n);
}

void* BlockPool::acquire() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!free_.empty()) {
    void* b = free_.back();
    free_.pop_back();
    return b;
  }
  const std::uint64_t limit = limitBytes_.load(std::memory_order_relaxed);
  if (limit != 0 && bytes() + kBlockBytes > limit) return nullptr;
  if (next_ == end_) {
    // The first slab is small and uses ordinary pages, so that the many tiny searches of a
    // sweep or a test touch only what they use; later ones are large and ask for huge pages.
    const bool first = slabs_.empty();
    const std::size_t size = first ? kFirstSlabBytes : kSlabBytes;
    void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    if (!first) ::madvise(p, size, MADV_HUGEPAGE);
#endif
    slabs_.emplace_back(p, size);
    next_ = static_cast<char*>(p);
    end_ = next_ + size;
  }
  void* b = next_;
  next_ += kBlockBytes;
  carved_.fetch_add(1, std::memory_order_relaxed);
  return b;
}

void BlockPool::release(void* block) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(block);
}

void BlockPool::release(std::span<void* const> blocks) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_.insert(free_.end(), blocks.begin(), blocks.end());
}

}  // namespace cairn::verifier
