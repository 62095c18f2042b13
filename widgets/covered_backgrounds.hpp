#pragma once
// Window backgrounds that only repaint the clear colour (issue 5 §6, docs/performance.md "Session 9").
// On llvmpipe an idle 1600x1000 frame is mostly fragment shading: every ImGui primitive is a textured,
// blended quad, and the opaque window backgrounds alone cover the whole display once. When the frame
// is cleared to the window background colour, a window's background that no earlier-drawn window
// overlaps writes exactly the colour already there (opaque source over the same colour), so it can be
// left out of the draw data before rendering with a byte-identical image. A background is recognised
// strictly: the first primitive of a window's draw list, an axis-aligned rectangle of 4 vertices in the
// background colour on the font atlas's white pixel (ImGui's PrimRect, WindowRounding 0); anything
// else is left alone.

#include <imgui.h>

namespace haptoscope::widgets {

struct CoveredBackgrounds {
  int windows = 0;  // draw lists looked at
  int dropped = 0;  // backgrounds left out or reduced to the strips an earlier window touched
};

// Reduces each list's background in `background` colour (the first primitive of its first command) to
// the rectangles where an earlier list can have drawn (each earlier command's vertex bounding box within
// its clip rectangle, grown by a pixel), usually thin strips along the borders of the windows beside it,
// or leaves it out when there are none. A background that keeps more than half its area, or needs more
// than a few rectangles, stays whole. The frame must be cleared to `background` first.
CoveredBackgrounds drop_backgrounds_over_clear(ImDrawData& draw_data, ImU32 background);

}  // namespace haptoscope::widgets
