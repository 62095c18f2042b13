// Annotations panel, "Labels": the current step's label (valid, invalid, slip, poor contact or one of
// the session's own), each Tactile Image's label (edge, no edge, saturated or custom), and new labels
// added to the session's label set.

#include <imgui.h>
#include <imgui_stdlib.h>

#include <string>
#include <vector>

#include "core/annotation/annotation_edit.hpp"
#include "widgets/annotation_sections.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

struct LabelsState {
  std::string new_step_label, new_image_label;
  std::string error;
};

std::vector<std::string> labels_of(const annotation::Annotations& a, annotation::LabelKind kind) {
  std::vector<std::string> out;
  for (const auto& [key, definition] : a.labels)
    if (key.first == kind) out.push_back(key.second);
  return out;
}

// A combo over `labels`; returns true with `chosen` (nullopt: no label) when the user picks one.
bool label_combo(const char* id, const std::vector<std::string>& labels, const std::string* current,
                 std::optional<std::string>& chosen) {
  bool picked = false;
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 9);
  if (ImGui::BeginCombo(id, current ? current->c_str() : "(none)")) {
    if (ImGui::Selectable("(none)", !current)) {
      chosen.reset();
      picked = current != nullptr;
    }
    for (const std::string& l : labels)
      if (ImGui::Selectable(l.c_str(), current && *current == l) && (!current || *current != l)) {
        chosen = l;
        picked = true;
      }
    ImGui::EndCombo();
  }
  return picked;
}

void add_label_row(PanelContext& ctx, LabelsState& st, annotation::LabelKind kind, std::string& name,
                   const char* id) {
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 9);
  ImGui::InputTextWithHint(id, "new label", &name);
  ImGui::SameLine();
  ImGui::PushID(id);
  if (ImGui::SmallButton("Add to the label set")) {
    st.error = annotation::check_label_name(name);
    if (st.error.empty()) {
      apply_annotation_edit(ctx, annotation::define_label(kind, name, ""));
      name.clear();
    }
  }
  ImGui::PopID();
}

}  // namespace

void draw_annotation_labels(PanelContext& ctx) {
  auto& st = ctx.ui.panel_state<LabelsState>("annotations.labels");
  const auto& a = ctx.model.annotations()->annotations();
  const int step = ctx.model.step();
  const session::Session& session = *ctx.model.session();

  // Step label as one row of radio buttons (few labels) so that a click labels the step.
  const auto step_labels = labels_of(a, annotation::LabelKind::step);
  const auto it = a.step_labels.find(step);
  const std::string* current = it == a.step_labels.end() ? nullptr : &it->second;
  ImGui::Text("step %d:", step);
  ImGui::SameLine();
  if (ImGui::RadioButton("(none)", !current) && current)
    apply_annotation_edit(ctx, annotation::set_step_label(step, std::nullopt));
  for (const std::string& l : step_labels) {
    ImGui::SameLine();
    if (ImGui::GetContentRegionAvail().x < ImGui::CalcTextSize(l.c_str()).x + ImGui::GetFontSize() * 2)
      ImGui::NewLine();
    if (ImGui::RadioButton(l.c_str(), current && *current == l) && (!current || *current != l))
      apply_annotation_edit(ctx, annotation::set_step_label(step, l));
    note_item("annotations.step_label." + l);
  }
  if (step < static_cast<int>(session.steps.size()) && !session.steps[static_cast<std::size_t>(step)].valid)
    ImGui::TextDisabled("the recorder marked this step invalid (label it \"valid\" to use it)");
  add_label_row(ctx, st, annotation::LabelKind::step, st.new_step_label, "##new_step_label");

  // Tactile Image labels of this step.
  if (step < static_cast<int>(session.steps.size())) {
    const auto image_labels = labels_of(a, annotation::LabelKind::image);
    const auto& images = session.steps[static_cast<std::size_t>(step)].images;
    if (images.empty()) ImGui::TextDisabled("no Tactile Images at this step");
    for (const auto& image : images) {
      const auto key = std::make_pair(step, image.sensor_id);
      const auto found = a.image_labels.find(key);
      const std::string* cur = found == a.image_labels.end() ? nullptr : &found->second;
      std::string name = "sensor " + std::to_string(image.sensor_id);
      for (const auto& layout : session.sensors)
        if (layout.id == image.sensor_id) name = layout.name;
      std::optional<std::string> chosen;
      const std::string id = name + "##image_label" + std::to_string(image.sensor_id);
      if (label_combo(id.c_str(), image_labels, cur, chosen))
        apply_annotation_edit(ctx, annotation::set_image_label(step, image.sensor_id, chosen));
    }
    add_label_row(ctx, st, annotation::LabelKind::image, st.new_image_label, "##new_image_label");
  }
  if (!st.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", st.error.c_str());
}

}  // namespace haptoscope::widgets
