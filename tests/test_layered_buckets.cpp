// The layered search's buckets (verifier/search/KeyBuckets.h): ranges of the key order that
// keep one projection together, and balanced on a skewed layer, where most keys share their
// summary cell (as on an L grown from its corner).
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <random>
#include <vector>

#include "verifier/search/KeyBuckets.h"

using cairn::verifier::Word;
using cairn::verifier::search::KeyBuckets;

namespace {

template <std::size_t K>
void sortUnique(std::vector<std::array<Word, K>>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

template <std::size_t K>
void build(KeyBuckets<K>& b, const std::vector<std::array<Word, K>>& layer, std::size_t wanted) {
  std::vector<std::uint32_t> histogram(b.cells(), 0);
  for (const auto& k : layer) ++histogram[b.cellOf(k)];
  b.build(
      histogram, layer.size(), wanted, [&](std::uint64_t i) -> const auto& { return layer[i]; });
}

// The largest bucket's keys of `keys`, as a multiple of an even share.
template <std::size_t K>
double largestShare(const KeyBuckets<K>& b, const std::vector<std::array<Word, K>>& keys) {
  std::vector<std::size_t> per(b.count(), 0);
  for (const auto& k : keys) {
    const std::uint32_t i = b.bucketOf(k);
    REQUIRE(i < b.count());
    ++per[i];
  }
  const auto largest = *std::max_element(per.begin(), per.end());
  return static_cast<double>(largest) * b.count() / static_cast<double>(keys.size());
}

// Every key's bucket is monotone in the key order (sorted keys, non-decreasing buckets).
template <std::size_t K>
void checkRanges(const KeyBuckets<K>& b, std::vector<std::array<Word, K>> keys) {
  sortUnique(keys);
  std::uint32_t prev = 0;
  for (const auto& k : keys) {
    const std::uint32_t i = b.bucketOf(k);
    REQUIRE(i >= prev);
    prev = i;
  }
}

// A layer of two-word projections plus a protocol word, 90 % of whose keys share the leading one
// of word 0 and the bits below it down to bit 40: one summary cell.
std::vector<std::array<Word, 3>> skewedLayer(std::mt19937_64& rng, std::size_t n) {
  std::vector<std::array<Word, 3>> v;
  for (std::size_t i = 0; i < n; ++i) {
    std::array<Word, 3> k{};
    if (i % 10 != 0)
      k[0] = (Word{1} << 63) | (rng() & ((Word{1} << 40) - 1));
    else
      k[0] = rng() >> (rng() % 60);
    k[1] = rng();
    k[2] = rng() & 0xff;  // protocol state: not part of the projection
    v.push_back(k);
  }
  sortUnique(v);
  return v;
}

// 100,000 three-word keys whose two-word projection has word 0 empty and differs only in the last
// six bits of word 1; the third word (protocol state) is random.
std::vector<std::array<Word, 3>> lastBitsLayer(std::mt19937_64& rng) {
  std::vector<std::array<Word, 3>> v;
  for (int i = 0; i < 100000; ++i) v.push_back({0, (Word{1} << 50) | (rng() & 63), rng()});
  sortUnique(v);
  return v;
}

// 100,000 one-word keys in one summary cell: leading one at bit 55, bits 54-36 shared.
std::vector<std::array<Word, 1>> crowdedLayer(std::mt19937_64& rng) {
  std::vector<std::array<Word, 1>> v;
  for (int i = 0; i < 100000; ++i) v.push_back({(Word{0xff} << 48) | (rng() & ((Word{1} << 36) - 1))});
  sortUnique(v);
  return v;
}

}  // namespace

TEST_CASE("layered buckets: a layer crowded into one summary cell is split evenly",
          "[layered][buckets]") {
  std::mt19937_64 rng(29);
  const auto layer = skewedLayer(rng, 200000);
  KeyBuckets<3> b(2);
  build(b, layer, 64);
  REQUIRE(b.count() <= 64);
  CHECK(b.count() >= 60);
  CHECK(b.splitRanges() >= 1);
  // The old bucketing (summary cells alone) put 90 % of the layer into one bucket: 57 shares.
  CHECK(largestShare(b, layer) <= 2.5);

  // Successors: one more bit in the second word of each key, as an attachment sets one cell's
  // bit. They spread over the buckets as the layer does.
  std::vector<std::array<Word, 3>> next;
  for (const auto& k : layer) {
    auto s = k;
    s[1] |= Word{1} << (rng() % 64);
    next.push_back(s);
  }
  sortUnique(next);
  CHECK(largestShare(b, next) <= 3.0);
}

TEST_CASE("layered buckets: ranges of the key order, one bucket per projection",
          "[layered][buckets]") {
  std::mt19937_64 rng(31);
  const auto layer = skewedLayer(rng, 50000);
  KeyBuckets<3> b(2);
  build(b, layer, 40);
  REQUIRE(b.splitRanges() >= 1);

  // Keys the layer did not hold: random ones, and ones of the crowded cell outside the bits its
  // keys share (so below or above all of them), and neighbours of the layer's keys.
  std::vector<std::array<Word, 3>> probe = layer;
  for (int i = 0; i < 20000; ++i) {
    const Word r = rng();
    probe.push_back({rng() >> (r % 64), rng(), 0});
    probe.push_back({(Word{1} << 63) | (rng() >> 1), rng(), rng() & 0xff});
    probe.push_back({(Word{1} << 63) | (rng() & ((Word{1} << 44) - 1)), rng(), 0});
    const auto& k = layer[rng() % layer.size()];
    probe.push_back({k[0], k[1] + 1, 0});
    probe.push_back({k[0], k[1] - 1, 0xff});
    probe.push_back({k[0] ^ (Word{1} << (rng() % 63)), k[1], 0});
  }
  checkRanges(b, probe);

  // The protocol word never moves a key to another bucket.
  for (std::size_t i = 0; i < layer.size(); i += 7) {
    auto k = layer[i];
    const std::uint32_t at = b.bucketOf(k);
    k[2] = ~k[2];
    CHECK(b.bucketOf(k) == at);
    k[2] = 0;
    CHECK(b.bucketOf(k) == at);
  }
}

TEST_CASE("layered buckets: one-word keys crowded into one summary cell", "[layered][buckets]") {
  std::mt19937_64 rng(7);
  const std::vector<std::array<Word, 1>> layer = crowdedLayer(rng);
  KeyBuckets<1> b(1);
  build(b, layer, 32);
  CHECK(largestShare(b, layer) <= 2.5);
  std::vector<std::array<Word, 1>> probe = layer;
  for (int i = 0; i < 20000; ++i) probe.push_back({rng() >> (rng() % 64)});
  checkRanges(b, probe);
}

TEST_CASE("layered buckets: a layer spread over its summary cells keeps them alone",
          "[layered][buckets]") {
  // Widths spread evenly: no cell holds many shares, so no key pays for a split range.
  std::mt19937_64 rng(3);
  std::vector<std::array<Word, 2>> layer;
  for (int i = 0; i < 100000; ++i) layer.push_back({rng() >> (i % 64), rng()});
  sortUnique(layer);
  KeyBuckets<2> b(2);
  build(b, layer, 16);
  CHECK(b.splitRanges() == 0);
  CHECK(b.count() >= 14);
  checkRanges(b, layer);
}

TEST_CASE("layered buckets: a crowded cell in the projection's last word never reads past it",
          "[layered][buckets]") {
  // Projection of two words of a three-word key, word 0 empty: the keys' leading one is in the
  // projection's last word, and they differ only in its last six bits, so the split range's
  // window reaches past the projection's end; what it reads there must be zeros, not the
  // protocol word, random here, which must not move a key.
  std::mt19937_64 rng(37);
  const std::vector<std::array<Word, 3>> layer = lastBitsLayer(rng);
  KeyBuckets<3> b(2);
  build(b, layer, 32);
  REQUIRE(b.splitRanges() >= 1);
  CHECK(largestShare(b, layer) <= 2.5);
  for (std::size_t i = 0; i < layer.size(); i += 5) {
    auto k = layer[i];
    const std::uint32_t at = b.bucketOf(k);
    k[2] = 0;
    CHECK(b.bucketOf(k) == at);
    k[2] = ~Word{0};
    CHECK(b.bucketOf(k) == at);
  }
  std::vector<std::array<Word, 3>> probe = layer;
  for (int i = 0; i < 20000; ++i) probe.push_back({0, rng() >> (rng() % 64), rng()});
  checkRanges(b, probe);
}

namespace {

// bucketOf(k, same): the bucket of k, and bits whose change never moves k to another bucket.
template <std::size_t K>
void checkSame(const KeyBuckets<K>& b, const std::vector<std::array<Word, K>>& keys,
               std::mt19937_64& rng) {
  for (std::size_t i = 0; i < keys.size(); i += 3) {
    const auto& k = keys[i];
    std::array<Word, K> same{};
    const std::uint32_t at = b.bucketOf(k, same);
    REQUIRE(at == b.bucketOf(k));
    for (int t = 0; t < 4; ++t) {
      auto c = k;
      for (std::size_t j = 0; j < K; ++j) c[j] ^= same[j] & rng();
      CHECK(b.bucketOf(c) == at);
    }
    for (std::size_t j = 0; j < K; ++j)  // each bit of `same` set alone, as a successor does
      for (Word m = same[j] & ~k[j]; m != 0; m &= m - 1) {
        auto c = k;
        c[j] |= m & (~m + 1);
        CHECK(b.bucketOf(c) == at);
      }
  }
}

}  // namespace

TEST_CASE("layered buckets: the bits a key's look-up leaves unread keep its bucket",
          "[layered][buckets]") {
  std::mt19937_64 rng(41);
  {
    // One word, split: the split range's window reads bits below the summary cell's eight.
    const std::vector<std::array<Word, 1>> layer = crowdedLayer(rng);
    KeyBuckets<1> b(1);
    build(b, layer, 32);
    REQUIRE(b.splitRanges() >= 1);
    checkSame(b, layer, rng);
    // The crowded cell's keys have their leading one at bit 55 and share bits 54-36, which its
    // split range reads: nothing above bit 35 is unread, below some bits are.
    std::array<Word, 1> same{};
    b.bucketOf(layer[layer.size() / 2], same);
    CHECK((same[0] >> 36) == 0);
    CHECK(same[0] != 0);
  }
  {
    // One word, no split range: everything below the leading one's eight mantissa bits.
    std::vector<std::array<Word, 1>> layer;
    for (int i = 0; i < 50000; ++i) layer.push_back({(rng() >> (i % 60)) | 1});
    sortUnique(layer);
    KeyBuckets<1> b(1);
    build(b, layer, 16);
    REQUIRE(b.splitRanges() == 0);
    checkSame(b, layer, rng);
    std::array<Word, 1> same{};
    b.bucketOf({Word{1} << 40 | 1}, same);
    CHECK(same[0] == (Word{1} << 32) - 1);
  }
  {
    // Two-word projections of three-word keys, split; the protocol word is never read.
    const auto layer = skewedLayer(rng, 50000);
    KeyBuckets<3> b(2);
    build(b, layer, 40);
    REQUIRE(b.splitRanges() >= 1);
    checkSame(b, layer, rng);
    std::array<Word, 3> same{};
    b.bucketOf(layer.back(), same);
    CHECK(same[2] == ~Word{0});
  }
  {
    // The leading one in the projection's last word, split beyond its end.
    const std::vector<std::array<Word, 3>> layer = lastBitsLayer(rng);
    KeyBuckets<3> b(2);
    build(b, layer, 32);
    REQUIRE(b.splitRanges() >= 1);
    checkSame(b, layer, rng);
  }
  {
    // Leading one low in word 0 of a two-word projection: the cell's bits reach into word 1.
    std::vector<std::array<Word, 2>> layer;
    for (int i = 0; i < 50000; ++i) layer.push_back({Word{1} << (i % 4), rng()});
    sortUnique(layer);
    KeyBuckets<2> b(2);
    build(b, layer, 16);
    checkSame(b, layer, rng);
    std::array<Word, 2> same{};
    b.bucketOf({Word{1} << 2, 0}, same);
    CHECK(same[0] == 0);
    if (b.splitRanges() == 0) CHECK(same[1] == ~Word{0} >> 5);
  }
}
