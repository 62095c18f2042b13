#pragma once
// The sections of the Annotations panel (annotation_panel.cpp), one function each, drawn inside the
// panel's window. They read the annotations from ctx.model.annotations() every frame and change them
// only through the model's edit/undo/redo actions (one transaction each).

#include <optional>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

// Annotation modes shared by the Annotations panel, the Tactile Images panel and the 3-D Scene.
struct AnnotationModes {
  bool masking = false;           // a click on a sensel in Tactile Images toggles its mask
  std::optional<bool> propagate;  // ground-truth edits also set later steps (default: static sessions)
};
inline AnnotationModes& annotation_modes(ViewerUi& ui) {
  return ui.panel_state<AnnotationModes>("annotations.modes");
}
// Whether ground-truth edits propagate to later steps (on for static sessions unless turned off).
inline bool propagate_ground_truth(PanelContext& ctx) {
  auto& m = annotation_modes(ctx.ui);
  if (!m.propagate) m.propagate = ctx.model.session() && !ctx.model.session()->metadata.movable;
  return *m.propagate;
}

void draw_annotation_ground_truth(PanelContext& ctx);  // object, pose, accept hypothesis, propagate
void draw_annotation_labels(PanelContext& ctx);        // step label, Tactile Image labels, label set
void draw_annotation_masks(PanelContext& ctx);         // dead-sensel grid per sensor
void draw_annotation_notes(PanelContext& ctx);         // notes and bookmarks

// Applies an edit unless the store is read-only (the banner says why); used by every section.
void apply_annotation_edit(PanelContext& ctx, annotation::Edit edit);

}  // namespace haptoscope::widgets
