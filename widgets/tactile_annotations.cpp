#include "widgets/tactile_annotations.hpp"

#include <imgui_stdlib.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/annotation/annotation_edit.hpp"
#include "widgets/annotation_sections.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

struct PadMenuState {
  int sensor_id = -1, sensel = -1, step = -1;  // what the open menu is about
  std::string new_label, error;
};

bool editable(const ViewerModel& model) { return model.annotations() && !model.annotations()->read_only(); }

std::vector<int> mask_of(const ViewerModel& model, int sensor_id) {
  const auto& masks = model.annotations()->annotations().sensel_masks;
  const auto it = masks.find(sensor_id);
  return it == masks.end() ? std::vector<int>{} : it->second;
}

void toggle_sensel(PanelContext& ctx, int sensor_id, int j) {
  std::vector<int> next = mask_of(ctx.model, sensor_id);
  if (auto at = std::find(next.begin(), next.end(), j); at != next.end())
    next.erase(at);
  else
    next.insert(std::upper_bound(next.begin(), next.end(), j), j);
  apply_annotation_edit(ctx, annotation::set_sensel_mask(sensor_id, std::move(next)));
}

void draw_pad_menu(PanelContext& ctx, PadMenuState& st, const sensor::SensorLayout& layout) {
  const auto& a = ctx.model.annotations()->annotations();
  if (st.sensel >= 0) {
    const std::vector<int> mask = mask_of(ctx.model, layout.id);
    const bool masked = std::binary_search(mask.begin(), mask.end(), st.sensel);
    ImGui::TextDisabled("%s sensel %d (row %d, col %d)", layout.name.c_str(), st.sensel,
                        st.sensel / layout.cols, st.sensel % layout.cols);
    if (ImGui::MenuItem(masked ? "Unmask this sensel" : "Mask this sensel (dead)"))
      toggle_sensel(ctx, layout.id, st.sensel);
    note_item("tactile.menu.mask");
    if (!mask.empty() && ImGui::MenuItem("Unmask the whole pad"))
      apply_annotation_edit(ctx, annotation::set_sensel_mask(layout.id, {}));
    ImGui::Separator();
  }
  ImGui::TextDisabled("label the image of step %d:", st.step);
  const auto found = a.image_labels.find({st.step, layout.id});
  const std::string* current = found == a.image_labels.end() ? nullptr : &found->second;
  const bool clear = ImGui::MenuItem("(no label)", nullptr, !current, current != nullptr);
  std::vector<std::string> names;  // a copy: an edit replaces the annotations being iterated
  for (const auto& [key, definition] : a.labels)
    if (key.first == annotation::LabelKind::image) names.push_back(key.second);
  const std::optional<std::string> was = current ? std::optional(*current) : std::nullopt;
  for (const std::string& name : names) {
    const bool is = was && *was == name;
    const bool chosen = ImGui::MenuItem(name.c_str(), nullptr, is, !is);
    note_item("tactile.menu.label." + name);
    if (chosen) apply_annotation_edit(ctx, annotation::set_image_label(st.step, layout.id, name));
  }
  if (clear) apply_annotation_edit(ctx, annotation::set_image_label(st.step, layout.id, std::nullopt));
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
  ImGui::InputTextWithHint("##new_image_label", "custom label", &st.new_label);
  note_item("tactile.menu.custom");
  ImGui::SameLine();
  if (ImGui::SmallButton("Add and label")) {
    st.error = annotation::check_label_name(st.new_label);
    if (st.error.empty()) {
      // One edit: the label joins the session's label set and labels this image.
      annotation::Edit e;
      if (!a.labels.contains({annotation::LabelKind::image, st.new_label}))
        e = annotation::define_label(annotation::LabelKind::image, st.new_label, "");
      annotation::Edit label = annotation::set_image_label(st.step, layout.id, st.new_label);
      e.changes.insert(e.changes.end(), label.changes.begin(), label.changes.end());
      e.description = label.description;
      apply_annotation_edit(ctx, std::move(e));
      st.new_label.clear();
      ImGui::CloseCurrentPopup();
    }
  }
  note_item("tactile.menu.add");
  if (!st.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", st.error.c_str());
}

}  // namespace

void draw_tactile_annotation_toggle(PanelContext& ctx) {
  if (!editable(ctx.model)) return;
  ImGui::Checkbox("mask sensels", &annotation_modes(ctx.ui).masking);
  note_item("tactile.masking");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "on: a click on a sensel marks it dead (or alive again); right click a pad to label its image");
}

void annotate_tactile_pad(PanelContext& ctx, const sensor::SensorLayout& layout, int step, ImVec2 origin,
                          float cell) {
  if (!ctx.model.annotations() || layout.rows <= 0 || layout.cols <= 0) return;
  const ImVec2 end(origin.x + cell * layout.cols, origin.y + cell * layout.rows);
  note_rect("tactile.pad." + std::to_string(layout.id), {origin.x, origin.y, end.x, end.y});
  ImDrawList* dl = ImGui::GetWindowDrawList();

  // Overlay: masked sensels, the image's label.
  for (int j : mask_of(ctx.model, layout.id)) {
    const ImVec2 a(origin.x + (j % layout.cols) * cell, origin.y + (j / layout.cols) * cell);
    const ImVec2 b(a.x + cell, a.y + cell);
    dl->AddRectFilled(a, b, IM_COL32(220, 40, 40, 255));
    dl->AddLine(a, b, IM_COL32(255, 255, 255, 255));
    dl->AddLine(ImVec2(a.x, b.y), ImVec2(b.x, a.y), IM_COL32(255, 255, 255, 255));
  }
  const auto& labels = ctx.model.annotations()->annotations().image_labels;
  if (auto it = labels.find({step, layout.id}); it != labels.end()) {
    const ImVec2 text = ImGui::CalcTextSize(it->second.c_str());
    const ImVec2 p(origin.x + 2, end.y - text.y - 2);
    dl->AddRectFilled(ImVec2(p.x - 1, p.y - 1), ImVec2(p.x + text.x + 2, p.y + text.y + 1),
                      IM_COL32(0, 0, 0, 190));
    dl->AddText(p, IM_COL32(255, 255, 255, 255), it->second.c_str());
  }

  // Input: the pad's own button is active while pressed, so ask for hover despite it.
  const std::string popup = "##pad_menu" + std::to_string(layout.id);
  auto& st = ctx.ui.panel_state<PadMenuState>("tactile.pad_menu." + std::to_string(layout.id));
  const bool over = editable(ctx.model) &&
                    ImGui::IsWindowHovered(ImGuiHoveredFlags_AllowWhenBlockedByActiveItem) &&
                    ImGui::IsMouseHoveringRect(origin, end);
  if (over) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int c = std::clamp(static_cast<int>((m.x - origin.x) / cell), 0, layout.cols - 1);
    const int r = std::clamp(static_cast<int>((m.y - origin.y) / cell), 0, layout.rows - 1);
    const int j = r * layout.cols + c;  // sensel index j, row-major as TactileImage::signals
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && annotation_modes(ctx.ui).masking)
      toggle_sensel(ctx, layout.id, j);
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
      st.sensor_id = layout.id;
      st.sensel = j;
      st.step = step;
      st.error.clear();
      ImGui::OpenPopup(popup.c_str());
    }
  }
  if (ImGui::BeginPopup(popup.c_str())) {
    if (st.step == step)
      draw_pad_menu(ctx, st, layout);
    else
      ImGui::CloseCurrentPopup();  // the step changed under the menu
    ImGui::EndPopup();
  }
}

}  // namespace haptoscope::widgets
