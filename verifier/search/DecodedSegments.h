#pragma once
// The decoded segments of stored layers that a counterexample walk-back read last, kept so that
// reading one again costs a look-up instead of a decode. A layer that is not stored is
// re-derived from the stored layer before it, by expanding the keys of every candidate
// predecessor of each candidate: hundreds of look-ups that land, again and again, in the same
// few dozen segments of that layer.
//
// Bounded by the bytes of the keys it holds: when a decode takes it past the bound, the least
// recently used segments go first (never the one just decoded). Not thread-safe; the walk-back
// runs on one thread.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cairn::verifier::search {

template <class Key>
class DecodedSegments {
 public:
  explicit DecodedSegments(std::size_t maxBytes) : maxBytes_(maxBytes) {}

  // The keys of segment `index` of layer `layer`: from the cache, or decoded into it by
  // decode(std::vector<Key>& out), which fills `out` with the segment's keys. Valid until the
  // next call.
  template <class Decode>
  const std::vector<Key>& get(std::size_t layer, std::size_t index, Decode&& decode) {
    ++clock_;
    for (Entry& e : entries_)
      if (e.layer == layer && e.index == index) {
        e.used = clock_;
        return e.keys;
      }
    Entry fresh;
    fresh.layer = layer;
    fresh.index = index;
    fresh.used = clock_;
    decode(fresh.keys);
    bytes_ += fresh.keys.size() * sizeof(Key);
    while (bytes_ > maxBytes_ && !entries_.empty()) {
      std::size_t oldest = 0;
      for (std::size_t i = 1; i < entries_.size(); ++i)
        if (entries_[i].used < entries_[oldest].used) oldest = i;
      bytes_ -= entries_[oldest].keys.size() * sizeof(Key);
      entries_[oldest] = std::move(entries_.back());
      entries_.pop_back();
    }
    entries_.push_back(std::move(fresh));
    return entries_.back().keys;
  }

  // Gives back every decoded segment (and its memory).
  void clear() {
    entries_ = {};
    bytes_ = 0;
  }

 private:
  struct Entry {
    std::size_t layer = 0, index = 0;
    std::uint64_t used = 0;
    std::vector<Key> keys;
  };
  std::size_t maxBytes_;
  std::size_t bytes_ = 0;
  std::uint64_t clock_ = 0;
  std::vector<Entry> entries_;
};

}  // namespace cairn::verifier::search
