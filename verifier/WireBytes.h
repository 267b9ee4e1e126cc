#pragma once
// Little-endian fixed-width fields of the bytes that cross between ranks (verifier/Communicator.h)
// and of checkpoints: written by putU32/putU64, read back by WireReader, which checks every field
// against what is left, so a message or a file cut short is an error of the caller's kind (a
// checkpoint that cannot be resumed, a malformed message) rather than a read past the end.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cairn::verifier {

inline void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

inline void putU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// Overwrites the 8 bytes at `at` (a field written before its value was known).
// \pre at + 8 <= out.size()
inline void setU64(std::vector<std::uint8_t>& out, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Reads the fields of `in` in order; a field beyond its end throws Error(truncated).
// \pre `in` and `truncated` outlive the reader
template <class Error>
class WireReader {
 public:
  WireReader(std::span<const std::uint8_t> in, const char* truncated)
      : p_(in.data()), end_(in.data() + in.size()), truncated_(truncated) {}

  std::uint32_t u32() { return static_cast<std::uint32_t>(little(4)); }
  std::uint64_t u64() { return little(8); }
  std::span<const std::uint8_t> bytes(std::uint64_t n) {
    need(n);
    std::span<const std::uint8_t> s(p_, static_cast<std::size_t>(n));
    p_ += n;
    return s;
  }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  bool atEnd() const { return p_ == end_; }
  [[noreturn]] void fail() const { throw Error(truncated_); }

 private:
  std::uint64_t little(int width) {
    need(static_cast<std::uint64_t>(width));
    std::uint64_t v = 0;
    for (int i = 0; i < width; ++i) v |= std::uint64_t{p_[i]} << (8 * i);
    p_ += width;
    return v;
  }
  void need(std::uint64_t n) const {
    if (n > static_cast<std::uint64_t>(end_ - p_)) fail();
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  const char* truncated_;
};

}  // namespace cairn::verifier
