#pragma once
// An append-only byte sequence stored in BlockPool blocks, addressed by offset: where the
// explorer keeps its compressed earlier layers. Not thread-safe; each search thread owns one.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "verifier/BlockPool.h"

namespace cairn::verifier {

class ByteStream {
 public:
  explicit ByteStream(BlockPool& pool) : pool_(&pool) {}
  ~ByteStream() { clear(); }
  ByteStream(ByteStream&& o) noexcept
      : pool_(o.pool_), blocks_(std::move(o.blocks_)), size_(o.size_) {
    o.blocks_.clear();
    o.size_ = 0;
  }
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  // Appends `bytes` and sets `offset` to where they start. False (and nothing appended) when
  // the pool has no memory left under its limit.
  bool append(std::span<const std::uint8_t> bytes, std::uint64_t& offset);
  // Copies `n` bytes from `offset`. \pre offset + n <= size()
  void read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const;
  std::uint64_t size() const { return size_; }
  // Returns every block to the pool.
  void clear();

 private:
  BlockPool* pool_;
  std::vector<void*> blocks_;
  std::uint64_t size_ = 0;
};

}  // namespace cairn::verifier
