#include "widgets/timeline_annotations.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

ImU32 label_colour(const std::string& label) {
  if (label == "invalid") return IM_COL32(170, 40, 40, 255);
  if (label == "valid") return IM_COL32(60, 180, 90, 255);
  if (label == "slip") return IM_COL32(255, 150, 30, 255);
  if (label == "poor_contact") return IM_COL32(170, 110, 220, 255);
  return IM_COL32(230, 230, 120, 255);  // the session's own labels
}

}  // namespace

float slider_step_x(float slider_x, float slider_w, int steps, int step) {
  constexpr float kGrabPadding = 2.0f;  // imgui_widgets.cpp SliderBehaviorT
  const float slider_sz = slider_w - 2 * kGrabPadding;
  const float grab = std::min(
      std::max(slider_sz / static_cast<float>(std::max(1, steps)), ImGui::GetStyle().GrabMinSize), slider_sz);
  const float usable = slider_sz - grab;
  const float t = steps > 1 ? static_cast<float>(step) / static_cast<float>(steps - 1) : 0.0f;
  return slider_x + kGrabPadding + grab * 0.5f + t * usable;
}

void draw_timeline_annotations(PanelContext& ctx, float slider_x, float slider_w, int steps) {
  const auto* store = ctx.model.annotations();
  if (!store) return;
  const auto& a = store->annotations();
  if (a.bookmarks.empty() && a.step_labels.empty()) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float h = ImGui::GetFontSize() * 0.9f;
  ImGui::SetCursorScreenPos(ImVec2(slider_x, ImGui::GetCursorScreenPos().y));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##annotation_markers", ImVec2(std::max(1.0f, slider_w), h));
  note_item("timeline.annotations");
  const bool hovered = ImGui::IsItemHovered();
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  std::string tip;
  int jump = -1;
  auto hit = [&](float x, int step, const std::string& text) {
    if (!hovered || std::abs(mouse.x - x) > h * 0.45f) return;
    if (!tip.empty()) tip.push_back('\n');
    tip.append("step ").append(std::to_string(step)).append(": ").append(text);
    if (clicked) jump = step;
  };
  for (const auto& [step, label] : a.step_labels) {
    if (step >= steps) continue;
    const float x = slider_step_x(slider_x, slider_w, steps, step);
    const float s = h * 0.28f;
    dl->AddRectFilled(ImVec2(x - s, origin.y + h - 2 * s), ImVec2(x + s, origin.y + h), label_colour(label));
    hit(x, step, "label " + label);
  }
  const ImU32 flag = IM_COL32(kBookmarkRgb[0], kBookmarkRgb[1], kBookmarkRgb[2], 255);
  for (const auto& [step, name] : a.bookmarks) {
    if (step >= steps) continue;
    const float x = slider_step_x(slider_x, slider_w, steps, step);
    dl->AddLine(ImVec2(x, origin.y), ImVec2(x, origin.y + h), flag, std::max(1.0f, ctx.ui.scale * 2.0f));
    dl->AddTriangleFilled(ImVec2(x, origin.y), ImVec2(x + h * 0.5f, origin.y + h * 0.22f),
                          ImVec2(x, origin.y + h * 0.44f), flag);
    hit(x, step, "bookmark \"" + name + "\"");
  }
  if (!tip.empty()) ImGui::SetTooltip("%s", tip.c_str());
  if (jump >= 0) ctx.model.set_step(jump);
}

}  // namespace haptoscope::widgets
