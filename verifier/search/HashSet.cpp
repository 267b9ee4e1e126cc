#include "verifier/search/HashSet.h"

namespace cairn::verifier::search {

std::uint64_t ByteStrings::hash(Key bytes) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ bytes.size();
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, bytes.data() + i, 8);
    h = (h ^ w) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  std::uint64_t tail = 0;
  for (std::size_t j = 0; i + j < bytes.size(); ++j)
    tail |= static_cast<std::uint64_t>(bytes[i + j]) << (8 * j);
  h = (h ^ tail) * 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 29;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 32;
  return h;
}

ByteStrings::Slot ByteStrings::store(Key bytes) {
  if (count_ == 0) fixedSize_ = bytes.size();
  if (!variable_ && bytes.size() != fixedSize_) {
    // The first string of another length: from now on every string has an offset.
    variable_ = true;
    offsets_.resize(count_ + 1);
    for (std::size_t k = 0; k <= count_; ++k) offsets_[k] = k * fixedSize_;
  }
  arena_.insert(arena_.end(), bytes.begin(), bytes.end());
  if (variable_) offsets_.push_back(arena_.size());
  return static_cast<Slot>(++count_);
}

void ByteStrings::clear() {
  fixedSize_ = 0;
  variable_ = false;
  count_ = 0;
  arena_.clear();
  offsets_.clear();
}

}  // namespace cairn::verifier::search
