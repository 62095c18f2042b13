#pragma once
// The sections of the Annotations panel (annotation_panel.cpp), one function each, drawn inside the
// panel's window. They read the annotations from ctx.model.annotations() every frame and change them
// only through the model's edit/undo/redo actions (one transaction each).

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

void draw_annotation_ground_truth(PanelContext& ctx);  // object, pose, accept hypothesis, propagate
void draw_annotation_labels(PanelContext& ctx);        // step label, Tactile Image labels, label set
void draw_annotation_masks(PanelContext& ctx);         // dead-sensel grid per sensor
void draw_annotation_notes(PanelContext& ctx);         // notes and bookmarks

// Applies an edit unless the store is read-only (the banner says why); used by every section.
void apply_annotation_edit(PanelContext& ctx, annotation::Edit edit);

}  // namespace haptoscope::widgets
