#pragma once
// Bit-packed little-endian fields, as the robot-level search stores its states
// (planner/RobotSearchParts.h, StoredSwarm) and as a protocol writes its own part of a state
// (planner/protocols/ProtocolStateCoding.h). Plain helpers, no knowledge of what the bits mean.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cairn::planner {

// Appends fields to a byte vector, the first field in the lowest bits of the first byte.
class BitWriter {
 public:
  explicit BitWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void put(std::uint64_t v, unsigned bits) {  // \pre bits <= 64, v < 2^bits
    if (bits == 0) return;
    acc_ |= v << used_;
    if (used_ + bits < 64) {
      used_ += bits;
      return;
    }
    append(acc_, 8);
    acc_ = used_ == 0 ? 0 : v >> (64 - used_);
    used_ = used_ + bits - 64;
  }
  // Flushes the last, partial byte. Call once, after the last put.
  void finish() {
    append(acc_, (used_ + 7) / 8);
    acc_ = 0;
    used_ = 0;
  }

 private:
  void append(std::uint64_t w, unsigned bytes) {
    const std::size_t at = out_.size();
    out_.resize(at + bytes);
    for (unsigned i = 0; i < bytes; ++i) out_[at + i] = static_cast<std::uint8_t>(w >> (8 * i));
  }
  std::vector<std::uint8_t>& out_;
  std::uint64_t acc_ = 0;
  unsigned used_ = 0;
};

// Reads back what a BitWriter wrote, field by field, with the same widths; zero beyond the end.
class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint64_t get(unsigned bits) {  // \pre bits <= 64
    if (bits == 0) return 0;
    const std::size_t byte = pos_ >> 3;
    const unsigned offset = static_cast<unsigned>(pos_ & 7);
    std::uint64_t v = load(byte) >> offset;
    if (offset != 0 && offset + bits > 64) v |= load(byte + 8) << (64 - offset);
    if (bits < 64) v &= (std::uint64_t{1} << bits) - 1;
    pos_ += bits;
    return v;
  }

 private:
  std::uint64_t load(std::size_t byte) const {  // 8 bytes from `byte`, zero beyond the end
    std::uint64_t w = 0;
    for (std::size_t i = 0; i < 8 && byte + i < in_.size(); ++i)
      w |= static_cast<std::uint64_t>(in_[byte + i]) << (8 * i);
    return w;
  }
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

}  // namespace cairn::planner
