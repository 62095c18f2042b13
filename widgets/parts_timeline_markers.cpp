#include "widgets/parts_timeline_markers.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "widgets/input_script.hpp"
#include "widgets/parts_colours.hpp"
#include "widgets/timeline_annotations.hpp"  // slider_step_x

namespace haptoscope::widgets {

namespace {

struct RequestRowState {
  const session::Session* session = nullptr;
  std::size_t steps = 0;
  std::vector<RecordedRequest> requests;
};

}  // namespace

std::vector<RecordedRequest> recorded_requests(const session::Session& session) {
  std::vector<RecordedRequest> out;
  for (const session::Step& s : session.steps)
    if (auto r = exploration::parse_request(s.action)) out.push_back({s.index, *r});
  return out;
}

std::string describe_request(const exploration::ExplorationRequest& request) {
  char text[128];
  if (request.kind == exploration::ExplorationRequest::Kind::explore_region)
    std::snprintf(text, sizeof text, "explore region %d further", request.region);
  else
    std::snprintf(text, sizeof text, "go to point (%.3f, %.3f, %.3f) m", request.point.x(), request.point.y(),
                  request.point.z());
  return text;
}

void draw_request_markers(PanelContext& ctx, float slider_x, float slider_w, int steps) {
  const session::Session* session = ctx.model.session();
  if (session == nullptr) return;
  auto& state = ctx.ui.panel_state<RequestRowState>("timeline.requests");
  if (state.session != session || state.steps != session->steps.size()) {
    state.session = session;
    state.steps = session->steps.size();
    state.requests = recorded_requests(*session);
  }
  if (state.requests.empty()) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float h = ImGui::GetFontSize() * 0.9f;
  ImGui::SetCursorScreenPos(ImVec2(slider_x, ImGui::GetCursorScreenPos().y));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##request_markers", ImVec2(std::max(1.0f, slider_w), h));
  note_item("timeline.requests");
  const bool hovered = ImGui::IsItemHovered();
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  // Diamonds at most as wide as the distance between two steps, so that neighbours stay apart.
  const float spacing = steps > 1 ? std::abs(slider_step_x(slider_x, slider_w, steps, 1) -
                                             slider_step_x(slider_x, slider_w, steps, 0))
                                  : h;
  const float r = std::max(1.5f, std::min(h * 0.4f, spacing * 0.4f));
  const float cy = origin.y + h * 0.5f;
  std::string tip;
  int jump = -1;
  for (const RecordedRequest& q : state.requests) {
    if (q.step >= steps) continue;
    const float x = slider_step_x(slider_x, slider_w, steps, q.step);
    const Rgb c = q.request.kind == exploration::ExplorationRequest::Kind::explore_region
                      ? kExploreRegionMarker
                      : kGoToPointMarker;
    dl->AddQuadFilled(ImVec2(x, cy - r), ImVec2(x + r, cy), ImVec2(x, cy + r), ImVec2(x - r, cy),
                      IM_COL32(c[0], c[1], c[2], 255));
    if (hovered && std::abs(mouse.x - x) <= std::max(r, 2.0f)) {
      if (!tip.empty()) tip.push_back('\n');
      tip.append("step ").append(std::to_string(q.step)).append(": recogniser asked to ");
      tip.append(describe_request(q.request));
      if (clicked) jump = q.step;
    }
  }
  if (!tip.empty()) ImGui::SetTooltip("%s", tip.c_str());
  if (jump >= 0) ctx.model.set_step(jump);
}

}  // namespace haptoscope::widgets
