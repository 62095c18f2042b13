#pragma once
// Annotating in the Tactile Images panel (issue 7): with "mask sensels" on, a click on a sensel
// toggles it in the pad's dead-sensel mask; a right click on a pad opens a menu to mask or unmask
// the sensel under the pointer and to label the image (edge, no edge, saturated, the session's own
// labels, or a new one). Masked sensels are drawn red with a cross, the image's label as a tag.
// Every change is one undoable edit (ViewerModel::edit_annotations).

#include <imgui.h>

#include "core/sensor/sensor_types.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

// The "mask sensels" checkbox (noted "tactile.masking"); shares the mode with the Annotations panel.
void draw_tactile_annotation_toggle(PanelContext& ctx);

// After a pad's heatmap was drawn at `origin` with square sensels of `cell` pixels: input and
// overlay. The pad's rect is noted as "tactile.pad.<sensor id>" for input scripts.
void annotate_tactile_pad(PanelContext& ctx, const sensor::SensorLayout& layout, int step, ImVec2 origin,
                          float cell);

}  // namespace haptoscope::widgets
