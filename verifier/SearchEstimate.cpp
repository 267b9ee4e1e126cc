#include "verifier/SearchEstimate.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace cairn::verifier {

namespace {

using Matrix = std::array<std::array<double, 3>, 3>;

// Solves the 3 x 3 normal equations by Cramer's rule; empty when singular.
std::optional<std::array<double, 3>> solve3(const Matrix& a, const std::array<double, 3>& b) {
  const auto det = [](const Matrix& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det(a);
  if (!std::isfinite(d) || std::abs(d) < 1e-18) return std::nullopt;
  std::array<double, 3> x{};
  for (int c = 0; c < 3; ++c) {
    auto m = a;
    for (int r = 0; r < 3; ++r) m[r][c] = b[r];
    x[c] = det(m) / d;
  }
  return x;
}

// Least squares parabola through (x, log states) of the last `count` layers and, with
// `anchorWeight` > 0, through (1, 0): the last layer's one state. x is the layer over lastLayer,
// so that the normal equations stay well conditioned on designs of thousands of layers.
std::optional<std::array<double, 3>> fit(std::span<const std::uint64_t> layers, std::size_t count,
                                         double scale, double anchorWeight) {
  Matrix a{};
  std::array<double, 3> b{};
  const auto add = [&](double x, double y, double w) {
    const std::array<double, 3> f{1, x, x * x};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a[r][c] += w * f[r] * f[c];
      b[r] += w * f[r] * y;
    }
  };
  for (std::size_t k = layers.size() - std::min(count, layers.size()); k < layers.size(); ++k)
    add(k / scale, std::log(std::max(static_cast<double>(layers[k]), 1.0)), 1.0);
  if (anchorWeight > 0) add(1.0, 0.0, anchorWeight);
  return solve3(a, b);
}

// statesSoFar plus the parabola's layers nextLayer..lastLayer.
double total(const std::array<double, 3>& c, std::size_t nextLayer, std::size_t lastLayer,
             double scale, double statesSoFar) {
  double sum = statesSoFar;
  for (std::size_t k = nextLayer; k <= lastLayer; ++k) {
    const double x = k / scale;
    sum += std::exp(std::min(c[0] + c[1] * x + c[2] * x * x, 700.0));
  }
  return sum;
}

}  // namespace

std::optional<StatesEstimate> estimateTotalStates(std::span<const std::uint64_t> layerStates,
                                                  std::size_t lastLayer) {
  const std::size_t nextLayer = layerStates.size();
  // Before layer 7 the sizes are shaped by the marker's neighbourhood more than by the design.
  if (nextLayer < 7 || nextLayer > lastLayer + 1) return std::nullopt;
  double statesSoFar = 0;
  for (std::uint64_t n : layerStates) statesSoFar += static_cast<double>(n);
  const double scale = static_cast<double>(std::max<std::size_t>(lastLayer, 1));
  const auto local = fit(layerStates, 5, scale, 0);
  const auto anchored = fit(layerStates, 6, scale, 3);
  if (!local || !anchored || (*local)[2] >= 0) return std::nullopt;
  StatesEstimate e;
  e.low = total(*local, nextLayer, lastLayer, scale, statesSoFar);
  const double high = total(*anchored, nextLayer, lastLayer, scale, statesSoFar);
  e.central = std::sqrt(e.low) * std::sqrt(std::max(high, e.low));
  return e;
}

}  // namespace cairn::verifier
