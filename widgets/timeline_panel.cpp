// Timeline panel: step slider, play/pause, speed, loop, the engine's progress, and markers for the
// events of the exploration and the annotations (bookmarks, step labels) under the slider (hover
// names them, click jumps to the step).

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"
#include "widgets/parts_timeline_markers.hpp"
#include "widgets/step_events.hpp"
#include "widgets/timeline_annotations.hpp"

namespace haptoscope::widgets {

namespace {

ImU32 event_colour(StepEvent e) {
  switch (e) {
    case StepEvent::truth_entered_top1:
      return IM_COL32(80, 220, 100, 255);
    case StepEvent::truth_left_top1:
      return IM_COL32(240, 80, 70, 255);
    case StepEvent::invalid_step:
      return IM_COL32(150, 150, 150, 255);
    case StepEvent::top1_changed:
      break;
  }
  return IM_COL32(250, 200, 60, 255);
}

void draw_markers(PanelContext& ctx, float x0, float width, int steps) {
  const auto marks = step_events(ctx.model);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float h = ImGui::GetFontSize() * 0.8f;
  ImGui::InvisibleButton("##markers", ImVec2(std::max(1.0f, width), h));
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  auto x_of = [&](int step) {
    return x0 + (steps > 1 ? width * step / static_cast<float>(steps - 1) : 0.0f);
  };
  std::string tip;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const float x = x_of(marks[i].step);
    // Several events on one step stack downwards.
    int stacked = 0;
    for (std::size_t j = 0; j < i; ++j) stacked += marks[j].step == marks[i].step;
    const float y = origin.y + stacked * h * 0.35f;
    dl->AddTriangleFilled(ImVec2(x, y), ImVec2(x - h * 0.35f, y + h * 0.6f),
                          ImVec2(x + h * 0.35f, y + h * 0.6f), event_colour(marks[i].event));
    if (hovered && std::abs(mouse.x - x) <= h * 0.4f) {
      if (!tip.empty()) tip.push_back('\n');
      tip.append("step ").append(std::to_string(marks[i].step)).append(": ").append(marks[i].text);
      if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) ctx.model.set_step(marks[i].step);
    }
  }
  if (!tip.empty()) ImGui::SetTooltip("%s", tip.c_str());
}

}  // namespace

void draw_timeline_panel(PanelContext& ctx) {
  ViewerModel& model = ctx.model;
  ViewerUi& ui = ctx.ui;
  const int steps = model.steps();
  if (steps == 0) {
    ImGui::TextDisabled("no session open (File > Open session, Ctrl+O)");
    return;
  }
  if (ImGui::Button(ui.playing ? "Pause" : "Play ", ImVec2(ImGui::GetFontSize() * 4, 0)))
    ui.playing = !ui.playing;
  note_item("timeline.play");
  ImGui::SameLine();
  if (ImGui::ArrowButton("##prev", ImGuiDir_Left)) model.set_step(model.step() - 1);
  ImGui::SameLine();
  if (ImGui::ArrowButton("##next", ImGuiDir_Right)) model.set_step(model.step() + 1);
  ImGui::SameLine();
  const float slider_x = ImGui::GetCursorScreenPos().x;
  const float slider_w = std::max(1.0f, ImGui::GetContentRegionAvail().x - ImGui::GetFontSize() * 24);
  ImGui::SetNextItemWidth(slider_w);
  int step = model.step();
  if (ImGui::SliderInt("##step", &step, 0, steps - 1, "step %d")) model.set_step(step);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 6);
  float speed = static_cast<float>(ui.play_steps_per_second);
  if (ImGui::SliderFloat("##speed", &speed, 0.25f, 20.0f, "%.2f steps/s", ImGuiSliderFlags_Logarithmic))
    ui.play_steps_per_second = speed;
  ImGui::SameLine();
  ImGui::Checkbox("loop", &ui.loop);
  note_item("timeline.loop");
  ImGui::SameLine();
  const auto& summary = model.run_summary();
  if (model.engine_running()) {
    char label[64];
    std::snprintf(label, sizeof(label), "computing %d/%d", model.published(), steps);
    ImGui::ProgressBar(static_cast<float>(model.published()) / static_cast<float>(steps), ImVec2(-1, 0),
                       label);
  } else {
    ImGui::TextDisabled("%d/%d steps%s", model.published(), steps, summary.from_cache ? " (cached)" : "");
  }
  // Markers under the slider grab's centre at their step (timeline_annotations.hpp).
  const float first = slider_step_x(slider_x, slider_w, steps, 0);
  ImGui::SetCursorScreenPos(ImVec2(slider_x, ImGui::GetCursorScreenPos().y));
  draw_markers(ctx, first, slider_step_x(slider_x, slider_w, steps, steps - 1) - first, steps);
  draw_timeline_annotations(ctx, slider_x, slider_w, steps);  // bookmarks and step labels
  draw_request_markers(ctx, slider_x, slider_w, steps);       // the recogniser's recorded requests
}

}  // namespace haptoscope::widgets
