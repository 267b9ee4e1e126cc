#pragma once
// How many states a layered search (verifier/LayeredSearch.h) will have in all, guessed from the
// layers seen so far, so that a user learns in the first minutes that a search cannot finish
// within its limits instead of after the hours it takes to reach them.
//
// Two parabolas are fitted to the logarithms of the last layer sizes seen (the profiles of the
// library's squares rise and fall like binomial coefficients, close to a parabola in log
// space):
// - `low`, through the last five layers only. The layers' growth slows down more and more
//   slowly, so this parabola peaks too early: on the 6 x 6 and 7 x 7 squares under row it gave
//   0.09-0.5 of the true total from layer 7 to the peak and within 20% after it. Callers warn
//   only when even `low` misses a limit.
// - an anchored one, through the last six layers and the last layer's single state (the
//   finished design), which peaks too late: 100x high on the 7 x 7 square after 6 of its 48
//   layers, 2x after 15. `central` is the geometric mean of the two: within 0.7-2.2x of the
//   true total on those squares from layer 7 on, exact near the end.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace cairn::verifier {

struct StatesEstimate {
  double low = 0;      // most likely below the true total (see above)
  double central = 0;  // the best guess
};

// The estimated states of layers 0..lastLayer, given the sizes of the layers completed so far
// (`layerStates`, layer 0 first): their sum plus the fitted sizes of the layers still to come.
// Empty before layer 7, or while the layers still grow faster and faster (no peak in sight).
std::optional<StatesEstimate> estimateTotalStates(std::span<const std::uint64_t> layerStates,
                                                  std::size_t lastLayer);

}  // namespace cairn::verifier
