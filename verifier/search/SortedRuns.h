#pragma once
// The counts of a monotone function's values over sorted keys, without evaluating it on every
// key: the layered search's per-cell histogram of each merged bucket (the next layer's bucket
// choice reads it). A bucket's keys share their leading bits, so they fall in a few summary
// cells: the keys of one value form a run, whose end a galloping search finds in about
// 2 log2(run) evaluations instead of one a key.

#include <cstddef>
#include <span>

namespace cairn::verifier::search {

// Calls add(value, count) once for each run of equal values of f over `keys`, in order: the
// counts are what one f(key) per key would give. \pre f is monotone (non-decreasing or
// non-increasing) over `keys`, so that equal values are contiguous; f is pure.
template <class Key, class F, class Add>
void countRuns(std::span<const Key> keys, F&& f, Add&& add) {
  const std::size_t n = keys.size();
  for (std::size_t i = 0; i < n;) {
    const auto v = f(keys[i]);
    // The run ends in (i + lo, i + hi]: keys[i + lo] has the value, keys[i + hi] (if any) not.
    std::size_t lo = 0, hi = 1;
    while (i + hi < n && f(keys[i + hi]) == v) {
      lo = hi;
      hi *= 2;
    }
    if (hi > n - i) hi = n - i;
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (f(keys[i + mid]) == v)
        lo = mid;
      else
        hi = mid;
    }
    add(v, hi);
    i += hi;
  }
}

}  // namespace cairn::verifier::search
