#pragma once
// Colours of recognition by parts in the viewer (docs/parts.md "In the viewer"): one colour per region
// id (3-D Scene regions and their edges, Parts panel swatches), the Fig. 9.6 match view (input region
// red, matched part blue, its object white) and the Timeline's request markers. Chosen apart from
// viridis (contacts by step) and the other layer colours, so tests can find them in a rendered image.

#include <array>
#include <cmath>

#include "widgets/colormap.hpp"

namespace haptoscope::widgets {

// Kept apart (colour_distance below, tests/widgets/test_parts_colours.cpp) from the 3-D Scene's "this
// step" orange, the end points' red and green, the hypothesis / free-space blues, the ghost's white and
// the Fig. 9.6 colours, and from each other.
inline constexpr std::array<Rgb, 8> kRegionPalette = {{{0, 210, 210},    // cyan
                                                       {255, 80, 170},   // pink
                                                       {150, 110, 255},  // violet
                                                       {255, 235, 80},   // yellow
                                                       {0, 140, 120},    // teal
                                                       {190, 255, 110},  // lime
                                                       {255, 150, 255},  // light magenta
                                                       {120, 120, 0}}};  // olive

// How far apart two colours look: the "redmean" weighted RGB distance (0 .. about 765), a cheap
// approximation of perceived difference. Region colours stay >= 150 from the highlight orange.
[[nodiscard]] inline double colour_distance(const Rgb& a, const Rgb& b) {
  const double r = 0.5 * (a[0] + b[0]);
  const double dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return std::sqrt((2.0 + r / 256.0) * dr * dr + 4.0 * dg * dg + (2.0 + (255.0 - r) / 256.0) * db * db);
}

// The colour of region (cumulative edge) `id`; ids are stable, so a region keeps its colour.
[[nodiscard]] inline Rgb region_colour(int id) {
  return kRegionPalette[static_cast<std::size_t>(id < 0 ? 0 : id) % kRegionPalette.size()];
}

// The region's edge points: the region colour darkened, so the edge stands out on its region.
[[nodiscard]] inline Rgb region_edge_colour(int id) {
  const Rgb c = region_colour(id);
  return {static_cast<std::uint8_t>(c[0] * 0.55), static_cast<std::uint8_t>(c[1] * 0.55),
          static_cast<std::uint8_t>(c[2] * 0.55)};
}

inline constexpr Rgb kNoRegionEdgeColour{150, 150, 150};  // a cumulative edge that is no region (yet)

// Thesis Fig. 9.6.
inline constexpr Rgb kMatchInputColour{235, 30, 30};     // the region's input points
inline constexpr Rgb kMatchPartColour{40, 80, 255};      // the matched part at its pose
inline constexpr Rgb kMatchObjectColour{240, 240, 240};  // the part's object at the pose the match implies

// Timeline request markers.
inline constexpr Rgb kExploreRegionMarker{60, 200, 255};
inline constexpr Rgb kGoToPointMarker{255, 140, 0};

}  // namespace haptoscope::widgets
