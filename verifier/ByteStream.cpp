#include "verifier/ByteStream.h"

#include <algorithm>
#include <cstring>

namespace cairn::verifier {

namespace {
constexpr std::size_t kB = BlockPool::kBlockBytes;
}

bool ByteStream::append(std::span<const std::uint8_t> bytes, std::uint64_t& offset) {
  const std::uint64_t end = size_ + bytes.size();
  const std::size_t have = blocks_.size();
  while (blocks_.size() * kB < end) {
    void* b = pool_->acquire();
    if (b == nullptr) {
      pool_->release(std::span<void* const>(blocks_.data() + have, blocks_.size() - have));
      blocks_.resize(have);
      return false;
    }
    blocks_.push_back(b);
  }
  offset = size_;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::uint64_t at = size_ + done;
    const std::size_t inBlock = static_cast<std::size_t>(at % kB);
    const std::size_t n = std::min(bytes.size() - done, kB - inBlock);
    std::memcpy(static_cast<char*>(blocks_[at / kB]) + inBlock, bytes.data() + done, n);
    done += n;
  }
  size_ = end;
  return true;
}

void ByteStream::read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const {
  std::size_t done = 0;
  while (done < n) {
    const std::uint64_t at = offset + done;
    const std::size_t inBlock = static_cast<std::size_t>(at % kB);
    const std::size_t m = std::min(n - done, kB - inBlock);
    std::memcpy(out + done, static_cast<const char*>(blocks_[at / kB]) + inBlock, m);
    done += m;
  }
}

void ByteStream::clear() {
  if (!blocks_.empty()) pool_->release(std::span<void* const>(blocks_.data(), blocks_.size()));
  blocks_.clear();
  size_ = 0;
}

}  // namespace cairn::verifier
