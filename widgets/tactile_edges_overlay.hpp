#pragma once
// Edges over the Tactile Images (issue 6, viewer; METHOD.md §1, thesis §8.2): per pad, the edges that
// core/sensor/tactile_edges finds in the step's image (Canny + Sobel on the compression image at the
// session's contact threshold) drawn over its heatmap — edge sensels joined to their 8-neighbours
// (magenta), end points ringed (yellow; grey when on the image border, where the edge likely goes
// on beyond the pad) and each end point's propagation direction as an arrow (cyan). Toggled by the
// "edges" checkbox in the panel header (input scripts: "tactile.edges"); off by default.

#include <imgui.h>

#include "core/sensor/sensor_types.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

inline constexpr ImU32 kEdgeColour = IM_COL32(255, 40, 220, 255);
inline constexpr ImU32 kEndPointColour = IM_COL32(255, 230, 40, 255);
inline constexpr ImU32 kBorderEndPointColour = IM_COL32(170, 170, 170, 255);
inline constexpr ImU32 kDirectionColour = IM_COL32(40, 230, 255, 255);

// The "edges" checkbox (same line as what precedes it); returns whether edges are shown.
bool draw_tactile_edges_toggle(PanelContext& ctx);
[[nodiscard]] bool tactile_edges_shown(PanelContext& ctx);
void set_tactile_edges_shown(PanelContext& ctx, bool shown);

// Draws the edges of `image` over its heatmap, drawn with its top-left sensel corner at `corner` and
// `cell` pixels per sensel (row i, column j at corner + (j, i) * cell). Nothing when edges are off.
void draw_tactile_edges(PanelContext& ctx, const sensor::SensorLayout& layout,
                        const sensor::TactileImage& image, ImVec2 corner, float cell);

}  // namespace haptoscope::widgets
