// Annotations panel, "Dead sensels": one sensor's sensels as a grid (this step's signal in viridis,
// masked sensels red with a cross); a click toggles a sensel in the sensor's mask. Masked sensels
// read 0 for the engine (the results become stale).

#include <imgui.h>

#include <algorithm>
#include <string>

#include "core/annotation/annotation_edit.hpp"
#include "widgets/annotation_sections.hpp"
#include "widgets/colormap.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

struct MasksState {
  int sensor_index = 0;  // into session.sensors
};

ImU32 colour(const Rgb& c) { return IM_COL32(c[0], c[1], c[2], 255); }

}  // namespace

void draw_annotation_masks(PanelContext& ctx) {
  auto& st = ctx.ui.panel_state<MasksState>("annotations.masks");
  const session::Session& session = *ctx.model.session();
  if (session.sensors.empty()) {
    ImGui::TextDisabled("the session has no sensors");
    return;
  }
  st.sensor_index = std::clamp(st.sensor_index, 0, static_cast<int>(session.sensors.size()) - 1);
  const auto& layout = session.sensors[static_cast<std::size_t>(st.sensor_index)];
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
  if (ImGui::BeginCombo("sensor", layout.name.c_str())) {
    for (int i = 0; i < static_cast<int>(session.sensors.size()); ++i)
      if (ImGui::Selectable(session.sensors[static_cast<std::size_t>(i)].name.c_str(), i == st.sensor_index))
        st.sensor_index = i;
    ImGui::EndCombo();
  }
  const auto& masks = ctx.model.annotations()->annotations().sensel_masks;
  const auto found = masks.find(layout.id);
  const std::vector<int> mask = found == masks.end() ? std::vector<int>{} : found->second;
  ImGui::SameLine();
  ImGui::Text("%zu of %d masked", mask.size(), layout.rows * layout.cols);
  if (layout.rows <= 0 || layout.cols <= 0) return;

  // This step's image of the sensor, for orientation (normalised to its maximum).
  const std::vector<float>* signals = nullptr;
  const int step = ctx.model.step();
  if (step < static_cast<int>(session.steps.size()))
    for (const auto& image : session.steps[static_cast<std::size_t>(step)].images)
      if (image.sensor_id == layout.id &&
          image.signals.size() == static_cast<std::size_t>(layout.rows * layout.cols))
        signals = &image.signals;
  float max_signal = 0.0f;
  if (signals)
    for (float v : *signals) max_signal = std::max(max_signal, v);

  const float avail = std::max(1.0f, ImGui::GetContentRegionAvail().x);
  const float cell = std::clamp(avail / static_cast<float>(layout.cols), 2.0f, ImGui::GetFontSize() * 1.2f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 size(cell * static_cast<float>(layout.cols), cell * static_cast<float>(layout.rows));
  ImGui::InvisibleButton("##sensel_grid", size);
  note_item("annotations.mask_grid");
  if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int c = std::clamp(static_cast<int>((m.x - origin.x) / cell), 0, layout.cols - 1);
    const int r = std::clamp(static_cast<int>((m.y - origin.y) / cell), 0, layout.rows - 1);
    const int j = r * layout.cols + c;  // sensel index j (row-major, as TactileImage::signals)
    std::vector<int> next = mask;
    if (auto at = std::find(next.begin(), next.end(), j); at != next.end())
      next.erase(at);
    else
      next.insert(std::upper_bound(next.begin(), next.end(), j), j);
    apply_annotation_edit(ctx, annotation::set_sensel_mask(layout.id, next));
  }
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (int r = 0; r < layout.rows; ++r)
    for (int c = 0; c < layout.cols; ++c) {
      const int j = r * layout.cols + c;
      const ImVec2 a(origin.x + c * cell, origin.y + r * cell), b(a.x + cell - 1, a.y + cell - 1);
      const bool masked = std::binary_search(mask.begin(), mask.end(), j);
      const double t = signals && max_signal > 0 ? (*signals)[static_cast<std::size_t>(j)] / max_signal : 0.0;
      draw->AddRectFilled(a, b, masked ? IM_COL32(220, 40, 40, 255) : colour(viridis(t)));
      if (masked) {
        draw->AddLine(a, b, IM_COL32(255, 255, 255, 255));
        draw->AddLine(ImVec2(a.x, b.y), ImVec2(b.x, a.y), IM_COL32(255, 255, 255, 255));
      }
    }
  ImGui::TextDisabled("click a sensel to mask it (dead) or unmask it");
  ImGui::Checkbox("mask by clicking sensels in Tactile Images", &annotation_modes(ctx.ui).masking);
  note_item("annotations.masking");
}

}  // namespace haptoscope::widgets
