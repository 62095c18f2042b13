#pragma once
// Colours of recognition by parts in the viewer (docs/parts.md "In the viewer"): one colour per region
// id (3-D Scene regions and their edges, Parts panel swatches), the Fig. 9.6 match view (input region
// red, matched part blue, its object white) and the Timeline's request markers. Chosen apart from
// viridis (contacts by step) and the other layer colours, so tests can find them in a rendered image.

#include <array>

#include "widgets/colormap.hpp"

namespace haptoscope::widgets {

inline constexpr std::array<Rgb, 8> kRegionPalette = {{{0, 210, 210},
                                                       {255, 80, 170},
                                                       {255, 160, 0},
                                                       {150, 110, 255},
                                                       {160, 100, 50},
                                                       {230, 255, 140},
                                                       {20, 90, 255},
                                                       {255, 140, 120}}};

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
