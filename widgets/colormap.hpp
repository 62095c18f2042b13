#pragma once
// Colour maps shared by the panels: viridis (sequential: acquisition step, compression) sampled at
// 9 stops and interpolated linearly; colours as 0..255 RGB.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace haptoscope::widgets {

using Rgb = std::array<std::uint8_t, 3>;

// t in [0, 1] (clamped).
[[nodiscard]] inline Rgb viridis(double t) {
  static constexpr std::array<std::array<double, 3>, 9> kStops = {{{68, 1, 84},
                                                                   {71, 44, 122},
                                                                   {59, 81, 139},
                                                                   {44, 113, 142},
                                                                   {33, 144, 141},
                                                                   {39, 173, 129},
                                                                   {92, 200, 99},
                                                                   {170, 220, 50},
                                                                   {253, 231, 37}}};
  if (!std::isfinite(t)) t = 0.0;
  const double x = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), kStops.size() - 2);
  const double f = x - static_cast<double>(i);
  Rgb c{};
  for (std::size_t k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround(kStops[i][k] * (1.0 - f) + kStops[i + 1][k] * f));
  return c;
}

inline constexpr Rgb kCurrentStepColour{255, 120, 40};   // this step's contact points
inline constexpr Rgb kHypothesisColour{90, 170, 255};    // the selected hypothesis's object
inline constexpr Rgb kGroundTruthColour{230, 230, 230};  // the ground-truth ghost
inline constexpr Rgb kFreeSpaceColour{120, 200, 255};    // free-space cloud

}  // namespace haptoscope::widgets
