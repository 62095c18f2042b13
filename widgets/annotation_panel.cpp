// Annotations panel (issue 7): banners (read-only, results stale with a re-run button), undo/redo
// buttons, then the sections of annotation_sections.hpp. The Edit menu and Ctrl+Z / Ctrl+Shift+Z work
// in the whole viewer (annotation_actions.cpp).

#include <imgui.h>

#include "widgets/annotation_sections.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

const ImVec4 kWarning(1.0f, 0.78f, 0.3f, 1.0f);
const ImVec4 kStale(1.0f, 0.55f, 0.25f, 1.0f);

void undo(PanelContext& ctx) {
  const auto* store = ctx.model.annotations();
  if (store && !store->read_only() && store->can_undo()) (void)ctx.model.undo_annotation();
}

void redo(PanelContext& ctx) {
  const auto* store = ctx.model.annotations();
  if (store && !store->read_only() && store->can_redo()) (void)ctx.model.redo_annotation();
}

void draw_banners(PanelContext& ctx) {
  const auto* store = ctx.model.annotations();
  if (store->read_only()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kWarning);
    ImGui::TextWrapped("READ-ONLY: %s. Annotations are shown, edits are off.",
                       store->read_only_reason().c_str());
    ImGui::PopStyleColor();
  }
  if (ctx.model.results_stale()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kStale);
    ImGui::TextUnformatted("Results stale: the annotations changed since this run.");
    ImGui::PopStyleColor();
    ImGui::SameLine();
    if (ImGui::SmallButton("Re-run")) (void)ctx.model.restart_engine();
    note_item("annotations.rerun");
  }
}

void draw_history_buttons(PanelContext& ctx) {
  const auto* store = ctx.model.annotations();
  const bool editable = !store->read_only();
  ImGui::BeginDisabled(!editable || !store->can_undo());
  if (ImGui::Button("Undo")) undo(ctx);
  note_item("annotations.undo");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!editable || !store->can_redo());
  if (ImGui::Button("Redo")) redo(ctx);
  note_item("annotations.redo");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (auto d = store->undo_description())
    ImGui::TextDisabled("last edit: %s", d->c_str());
  else
    ImGui::TextDisabled("no edits yet");
}

}  // namespace

void apply_annotation_edit(PanelContext& ctx, annotation::Edit edit) {
  const auto* store = ctx.model.annotations();
  if (!store || store->read_only()) return;
  (void)ctx.model.edit_annotations(std::move(edit));
}

void draw_annotation_panel(PanelContext& ctx) {
  if (!ctx.model.session()) {
    ImGui::TextDisabled("Open a session (File > Open session) to annotate it.");
    return;
  }
  if (!ctx.model.annotations()) {
    ImGui::TextDisabled("The session's annotations could not be opened (see the log).");
    return;
  }
  draw_banners(ctx);
  draw_history_buttons(ctx);
  ImGui::Text("Step %d of %d", ctx.model.step(), ctx.model.steps());
  ImGui::Separator();
  ImGui::BeginDisabled(ctx.model.annotations()->read_only());
  if (ImGui::BeginChild("##annotation_sections")) {
    if (ImGui::CollapsingHeader("Ground truth", ImGuiTreeNodeFlags_DefaultOpen))
      draw_annotation_ground_truth(ctx);
    if (ImGui::CollapsingHeader("Labels", ImGuiTreeNodeFlags_DefaultOpen)) draw_annotation_labels(ctx);
    if (ImGui::CollapsingHeader("Dead sensels", ImGuiTreeNodeFlags_DefaultOpen)) draw_annotation_masks(ctx);
    if (ImGui::CollapsingHeader("Notes and bookmarks", ImGuiTreeNodeFlags_DefaultOpen))
      draw_annotation_notes(ctx);
  }
  ImGui::EndChild();
  ImGui::EndDisabled();
}

}  // namespace haptoscope::widgets
