// The search kit (verifier/search/): the key-width dispatcher, the walk-back, the memory margin
// and the limit guard, each against its written contract; and the drivers' handling of the
// options they are given (the listener honoured by the light driver, refused by the
// distributed one).

#include <catch2/catch.hpp>
#include <array>
#include <atomic>
#include <chrono>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "geometry/ShapeParser.h"
#include "tests/CliRunner.h"
#include "verifier/CompactSearch.h"
#include "verifier/DistributedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "verifier/SearchListener.h"
#include "verifier/search/KeyWidth.h"
#include "verifier/search/LimitGuard.h"
#include "verifier/search/MemoryMargin.h"
#include "verifier/search/WalkBack.h"

using namespace cairn::verifier;
using cairn::test::sourcePath;

namespace {

// ---- the key-width dispatcher ---------------------------------------------------------------

std::size_t widthFor(std::size_t words) {
  return search::withKeyWidth(words, 0, 1, [](auto width) { return decltype(width)::value; });
}

TEST_CASE("withKeyWidth takes the smallest supported width that holds the words") {
  CHECK(widthFor(1) == 1);
  CHECK(widthFor(2) == 2);
  CHECK(widthFor(3) == 4);
  CHECK(widthFor(5) == 8);
  CHECK(widthFor(16) == 16);
  CHECK(widthFor(33) == 64);
  CHECK(widthFor(64) == 64);
}

TEST_CASE("withKeyWidth refuses a key beyond its widest with the one message") {
  const auto wide = [] { return search::withKeyWidth(65, 3, 9000, [](auto w) { return w(); }); };
  CHECK_THROWS_MATCHES(wide(), search::KeyTooWide,
                       Catch::Message("the rule set's protocol state (3 bytes) on a design of "
                                      "9000 cells needs keys wider than the verifier's 512 bytes"));
  CHECK_THROWS_AS(wide(), std::length_error);
  // A driver that instantiates fewer widths says so through Max.
  CHECK(search::fitsKeyWidth<16>(16));
  CHECK_FALSE(search::fitsKeyWidth<16>(17));
  CHECK_THROWS_AS(search::withKeyWidth<16>(17, 0, 1, [](auto w) { return w(); }),
                  search::KeyTooWide);
}

// What withExactKeyWidth<Max> ran: the width it dispatched to, or 0 for the widening fallback.
template <std::size_t Max>
std::size_t exactWidthFor(std::size_t words) {
  return search::withExactKeyWidth<Max>(
      words, [](auto width) { return decltype(width)::value; }, [] { return std::size_t{0}; });
}

TEST_CASE("withExactKeyWidth runs a supported width itself and widens every other one") {
  CHECK(exactWidthFor<8>(1) == 1);
  CHECK(exactWidthFor<8>(2) == 2);
  CHECK(exactWidthFor<8>(4) == 4);
  CHECK(exactWidthFor<8>(8) == 8);
  // Between two supported widths, beyond the widest, and none at all: the fallback.
  CHECK(exactWidthFor<8>(3) == 0);
  CHECK(exactWidthFor<8>(5) == 0);
  CHECK(exactWidthFor<8>(7) == 0);
  CHECK(exactWidthFor<8>(16) == 0);
  CHECK(exactWidthFor<8>(0) == 0);
  CHECK(exactWidthFor<64>(16) == 16);
  CHECK(exactWidthFor<64>(65) == 0);
}

// ---- the walk-back --------------------------------------------------------------------------

// Keys 0 | 16, 17 | 32, 33 (a key's projection is key >> 4). Successors of k: k + 16 and
// (k & ~1) + 17. The model's candidate predecessors of k: a decoy the layers never hold, then
// k - 16.
struct ToyModel {
  using Key = std::array<Word, 1>;
  template <class F>
  void predecessors(const Key& k, F&& f) const {
    if (f(Key{99})) return;
    if (k[0] >= 16) f(Key{k[0] - 16});
  }
  template <class F>
  int expand(const Key& k, bool, F&& f) const {
    f(Key{k[0] + 16});
    f(Key{(k[0] & ~Word{1}) + 17});
    return 0;
  }
};

struct ToyLayers {
  using Key = ToyModel::Key;
  std::vector<std::vector<Key>> layers = {
      std::vector<Key>{Key{0}}, std::vector<Key>{Key{16}, Key{17}},
      std::vector<Key>{Key{32}, Key{33}}};
  int lookups = 0;
  std::span<const ToyModel::Key> operator()(std::size_t j, const ToyModel::Key& c) {
    ++lookups;
    const auto& l = layers[j];
    auto lo = l.begin();
    while (lo != l.end() && ((*lo)[0] >> 4) < (c[0] >> 4)) ++lo;
    auto hi = lo;
    while (hi != l.end() && ((*hi)[0] >> 4) == (c[0] >> 4)) ++hi;
    return {lo, hi};
  }
};

TEST_CASE("walkBack takes the first key, in key order, of the candidate's projection that leads on") {
  const ToyModel model;
  ToyLayers layers;
  std::vector<ToyModel::Key> path;
  REQUIRE(search::walkBack(model, ToyModel::Key{33}, 2, layers, path));
  // 17 is the candidate, but 16 (the same projection, first in key order) leads to 33 too.
  REQUIRE(path.size() == 3);
  CHECK(path[0][0] == 0);
  CHECK(path[1][0] == 16);
  CHECK(path[2][0] == 33);
}

TEST_CASE("predecessorIn reports the chosen candidate's position in the model's order") {
  const ToyModel model;
  ToyLayers layers;
  std::uint64_t index = 7;
  const auto p = search::predecessorIn(model, 1, ToyModel::Key{32}, layers, &index);
  REQUIRE(p);
  CHECK((*p)[0] == 16);
  CHECK(index == 1);  // the decoy was candidate 0
}

TEST_CASE("walkBack says so when a layer holds no predecessor") {
  const ToyModel model;
  ToyLayers layers;
  layers.layers[1] = std::vector<ToyModel::Key>{ToyModel::Key{48}};  // a layer that does not lead to layer 2
  std::vector<ToyModel::Key> path;
  CHECK_FALSE(search::walkBack(model, ToyModel::Key{33}, 2, layers, path));
}

// ---- the memory margin ----------------------------------------------------------------------

TEST_CASE("the memory margin is a 32nd of the limit, at most 4 MB") {
  CHECK(search::memoryMarginBytes(std::uint64_t{64} << 20) == std::uint64_t{2} << 20);
  CHECK(search::memoryMarginBytes(std::uint64_t{1} << 30) == std::uint64_t{4} << 20);
  CHECK(search::memoryStopBytes(std::uint64_t{64} << 20) == std::uint64_t{62} << 20);
  CHECK_FALSE(search::nearMemoryLimit(0));  // no limit
  CHECK_FALSE(search::nearMemoryLimit(std::uint64_t{1} << 50));
  if (residentBytes() != 0) {
    CHECK(search::nearMemoryLimit(std::uint64_t{1} << 20));  // this process holds more than 1 MB
    // Headroom about to be allocated counts against the limit.
    const std::uint64_t huge = std::uint64_t{1} << 50;
    CHECK(search::nearMemoryLimit(huge, search::memoryStopBytes(huge) - (std::uint64_t{1} << 20)));
  }
}

// ---- the limit guard ------------------------------------------------------------------------

TEST_CASE("the limit guard's clock: an interruption before the time limit") {
  SearchLimits limits;
  search::LimitGuard guard(limits);
  CHECK(guard.clock() == Limit::None);
  limits.timeLimitSeconds = 1e-6;
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  CHECK(guard.clock() == Limit::Time);
  std::atomic<bool> cancel{true};
  limits.cancel = &cancel;
  CHECK(guard.clock() == Limit::Interrupted);
  limits.maxStates = 10;
  CHECK_FALSE(guard.overStates(10));
  CHECK(guard.overStates(11));
}

TEST_CASE("the limit guard paces progress and builds no report without a callback") {
  SearchLimits limits;
  search::LimitGuard guard(limits);
  int built = 0;
  guard.progress([&] {
    ++built;
    return SearchProgress{};
  });
  CHECK(built == 0);
  int calls = 0;
  limits.progress = [&](const SearchProgress& p) {
    ++calls;
    CHECK(p.layer == 3);
  };
  limits.progressDelay = 0;
  limits.progressInterval = 3600;
  for (int i = 0; i < 3; ++i) guard.progress([] { return SearchProgress{3, 0, 0, 0, {}}; });
  CHECK(calls == 1);
}

// ---- the drivers and the listener -----------------------------------------------------------

struct CountingListener final : SearchListener {
  unsigned threads = 0;
  std::uint64_t states = 0, layers = 0;
  void start(unsigned t) override { threads = t; }
  void onState(unsigned, std::span<const Word>, const StateCheck&) override { ++states; }
  void onLayerEnd(std::size_t, const SearchStats&) override { ++layers; }
};

TEST_CASE("the light driver calls the listener as the layered search does") {
  const auto design = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-05.shape"));
  for (const char* name : {"row", "adjacent"}) {
    INFO(name);
    const auto rules = ruleSetNamed(name).make(design, "");
    CountingListener a, b;
    SearchOptions o;
    o.threads = 1;
    o.exploreAll = true;
    o.listener = &a;
    const Verification layered = explore(design, *rules, name, o);
    o.listener = &b;
    const Verification light = exploreCompact(design, *rules, name, o);
    CHECK(b.threads == 1);
    CHECK(a.states == layered.stats.protocolStates);
    CHECK(b.states == light.stats.protocolStates);
    CHECK(a.states == b.states);
    CHECK(a.layers == layered.stats.layers);
    CHECK(b.layers == light.stats.layers);
  }
}

TEST_CASE("the distributed search refuses a listener with a message") {
  const auto design = cairn::geometry::readShapeFile(sourcePath("shapes/paper/square-05.shape"));
  const auto rules = ruleSetNamed("row").make(design, "");
  CountingListener l;
  SearchOptions o;
  o.listener = &l;
  CHECK_THROWS_MATCHES(exploreDistributed(design, *rules, "row", o, DistributedOptions{}),
                       std::invalid_argument,
                       Catch::Message("the distributed search calls no SearchListener: use the "
                                      "layered search (explore) for one"));
  CHECK(l.states == 0);
}

}  // namespace
