// The region palette of recognition by parts (widgets/parts_colours.hpp) stays distinguishable from the
// colours drawn beside it: the 3-D Scene's "this step" highlight, the end points, the other layers and
// the Fig. 9.6 match colours, and the regions from each other.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "widgets/colormap.hpp"
#include "widgets/parts_colours.hpp"
#include "widgets/scene_edges_layer.hpp"

namespace haptoscope::widgets {
namespace {

std::string str(const Rgb& c) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "(%d, %d, %d)", c[0], c[1], c[2]);
  return buf;
}

TEST(PartsColours, DistanceIsZeroForEqualColoursAndLargeForBlackAndWhite) {
  EXPECT_EQ(colour_distance(Rgb{10, 20, 30}, Rgb{10, 20, 30}), 0.0);
  EXPECT_GT(colour_distance(Rgb{0, 0, 0}, Rgb{255, 255, 255}), 700.0);
  // The colour the palette had for region 2 before: too close to the highlight.
  EXPECT_LT(colour_distance(Rgb{255, 160, 0}, kCurrentStepColour), 150.0);
}

TEST(PartsColours, RegionColoursStayApartFromTheHighlightAndTheOtherLayers) {
  for (std::size_t i = 0; i < kRegionPalette.size(); ++i) {
    const Rgb c = kRegionPalette[i];
    EXPECT_GE(colour_distance(c, kCurrentStepColour), 150.0) << "region colour " << i << " " << str(c);
    for (const Rgb& other :
         {kExploredEndColour, kUnexploredEndColour, kHypothesisColour, kGroundTruthColour, kFreeSpaceColour,
          kMatchInputColour, kMatchPartColour, kMatchObjectColour, kNoRegionEdgeColour})
      EXPECT_GE(colour_distance(c, other), 100.0)
          << "region colour " << i << " " << str(c) << " vs " << str(other);
    for (std::size_t j = i + 1; j < kRegionPalette.size(); ++j)
      EXPECT_GE(colour_distance(c, kRegionPalette[j]), 100.0) << "regions " << i << " and " << j;
  }
}

}  // namespace
}  // namespace haptoscope::widgets
