#include "widgets/annotation_actions.hpp"

#include <imgui.h>

#include <string>

#include "core/annotation/annotation_staleness.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

bool editable(const ViewerModel& model) {
  const auto* store = model.annotations();
  return store && !store->read_only();
}

void undo(ViewerModel& model) {
  if (editable(model) && model.annotations()->can_undo()) (void)model.undo_annotation();
}

void redo(ViewerModel& model) {
  if (editable(model) && model.annotations()->can_redo()) (void)model.redo_annotation();
}

}  // namespace

void apply_annotation_shortcuts(ViewerModel& model) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || !io.KeyCtrl) return;  // text fields keep their own Ctrl+Z
  if (ImGui::IsKeyPressed('Z', false)) io.KeyShift ? redo(model) : undo(model);
  if (ImGui::IsKeyPressed('Y', false)) redo(model);
}

void draw_annotation_edit_menu(ViewerModel& model) {
  const bool open = ImGui::BeginMenu("Edit");
  note_item("menu.edit");
  if (!open) return;
  const auto* store = model.annotations();
  const bool can = editable(model);
  const auto u = store ? store->undo_description() : std::nullopt;
  const auto r = store ? store->redo_description() : std::nullopt;
  const std::string undo_label = u ? "Undo " + *u : "Undo";
  const std::string redo_label = r ? "Redo " + *r : "Redo";
  if (ImGui::MenuItem(undo_label.c_str(), "Ctrl+Z", false, can && u)) undo(model);
  note_item("menu.edit.undo");
  if (ImGui::MenuItem(redo_label.c_str(), "Ctrl+Shift+Z", false, can && r)) redo(model);
  note_item("menu.edit.redo");
  if (store && store->read_only()) ImGui::TextDisabled("read-only: %s", store->read_only_reason().c_str());
  ImGui::EndMenu();
}

void draw_stale_results_indicator(ViewerModel& model) {
  const annotation::Staleness s = model.results_staleness();
  if (!s.any()) return;
  ImGui::SameLine(0, ImGui::GetFontSize() * 2);
  ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.25f, 1.0f), "Results stale: %s",
                     s.summary(*model.session()).c_str());
  ImGui::SameLine();
  if (ImGui::SmallButton("Re-run")) (void)model.restart_engine();
  note_item("menu.rerun");
}

}  // namespace haptoscope::widgets
