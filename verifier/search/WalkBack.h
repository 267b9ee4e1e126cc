#pragma once
// The one counterexample walk-back of the layered searches: from a violating state of layer L
// back to the initial state of layer 0, one layer at a time, through the model's candidate
// predecessors (verifier/Model.h's predecessors()) that the earlier layer holds and that
// really lead to the current state.
//
// How a driver keeps its earlier layers is its own business (all keys in one buffer, compressed
// segments, a share per rank); it tells the walk-back through `lookup(j, candidate)`, which
// returns the keys of layer j whose projection is candidate's (sorted, possibly empty), as a
// range valid until the next lookup call.
//
// A driver that keeps a layer as sorted segments answers `lookup` with storedKeysOf below.
//
// Determinism: the predecessor taken is, of the model's candidates in the order the model
// gives them, the first the layer holds, and of that candidate's keys the first (in key order)
// one of whose successors is the current state. The result therefore does not depend on how
// the layers are stored, only on their contents.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace cairn::verifier::search {

// The keys of one stored layer whose projection is `candidate`'s, for a lookup: the layer is
// kept as segments in key order, each a sorted run of keys that never splits the keys of one
// projection, and each known by its member `first` (its least key). So the candidate's keys are
// all in the last segment whose first key's projection is not above the candidate's.
//   decode(i): segment i's keys, a contiguous sorted container, valid until the next decode;
//   less(a, b): the projection order (a strict weak order on keys).
// Empty when the layer holds no key of that projection.
template <class Segments, class Key, class Decode, class ProjectionLess>
std::span<const Key> storedKeysOf(const Segments& segments, const Key& candidate, Decode&& decode,
                                  ProjectionLess&& less) {
  const auto it =
      std::upper_bound(segments.begin(), segments.end(), candidate,
                       [&](const Key& c, const auto& segment) { return less(c, segment.first); });
  if (it == segments.begin()) return {};
  const auto& keys = decode(static_cast<std::size_t>(it - segments.begin()) - 1);
  const auto [lo, hi] = std::equal_range(keys.begin(), keys.end(), candidate, less);
  return {lo, hi};
}

// One step back: a predecessor of `cur` in layer j, as described above; `candidateIndex` (when
// given) receives the position of the chosen candidate in the model's order, so that drivers
// that hold a layer in several parts can agree on the same choice.
template <class Model, class Lookup>
std::optional<typename Model::Key> predecessorIn(const Model& model, std::size_t j,
                                                 const typename Model::Key& cur, Lookup&& lookup,
                                                 std::uint64_t* candidateIndex = nullptr) {
  using Key = typename Model::Key;
  std::optional<Key> found;
  std::uint64_t index = 0;
  model.predecessors(cur, [&](const Key& candidate) -> bool {
    const std::uint64_t i = index++;
    for (const Key& k : lookup(j, candidate)) {
      bool hit = false;
      model.expand(k, true, [&](const Key& n) { hit = hit || n == cur; });
      if (hit) {
        found = k;
        if (candidateIndex) *candidateIndex = i;
        return true;
      }
    }
    return false;
  });
  return found;
}

// The path from layer 0 to `violating` (in layer `layer`), one key per layer, into `path`.
// False, with `path` unspecified, when some layer holds no predecessor (the layers do not lead
// to one another: an internal error of the driver, or a damaged store).
template <class Model, class Lookup>
bool walkBack(const Model& model, const typename Model::Key& violating, std::size_t layer,
              Lookup&& lookup, std::vector<typename Model::Key>& path) {
  path.assign(1, violating);
  for (std::size_t j = layer; j-- > 0;) {
    const auto found = predecessorIn(model, j, path.back(), lookup);
    if (!found) return false;
    path.push_back(*found);
  }
  std::reverse(path.begin(), path.end());
  return true;
}

}  // namespace cairn::verifier::search
