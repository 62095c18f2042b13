#include "widgets/view_settings.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace haptoscope::widgets {

namespace {

nlohmann::json window_settings(const ViewerUi& ui) {
  const float s = ui.scale > 0 ? ui.scale : 1.0f;
  nlohmann::json open_panels = nlohmann::json::object(), windows = nlohmann::json::object(),
                 content = nlohmann::json::object();
  for (const PanelInfo& p : panels()) {
    const auto it = ui.open.find(p.name);
    open_panels[p.name] = it == ui.open.end() || it->second;
  }
  for (const auto& [name, w] : ui.drawn_windows)
    windows[name] = {{"rect", {w.x / s, w.y / s, w.w / s, w.h / s}}, {"tab", w.tab}};
  for (const auto& [name, c] : ui.drawn_content) content[name] = {c[0] / s, c[1] / s};
  return {{"open", open_panels},
          {"windows", windows},
          {"content", content},
          {"playback", {{"steps_per_second", ui.play_steps_per_second}, {"loop", ui.loop}}}};
}

void load_window_settings(ViewerUi& ui, const nlohmann::json& j) {
  if (!j.is_object()) return;
  if (j.contains("open") && j["open"].is_object())
    for (const auto& [name, is_open] : j["open"].items())
      if (find_panel(name) && is_open.is_boolean()) ui.open[name] = is_open.get<bool>();
  if (j.contains("playback") &&
      j["playback"].is_object()) {  // the Timeline's speed and loop (a still: paused)
    const auto& p = j["playback"];
    if (p.contains("steps_per_second") && p["steps_per_second"].is_number())
      ui.play_steps_per_second = std::clamp(p["steps_per_second"].get<double>(), 0.25, 20.0);
    if (p.contains("loop") && p["loop"].is_boolean()) ui.loop = p["loop"].get<bool>();
  }
  if (!j.contains("windows") || !j["windows"].is_object()) return;
  for (const auto& [name, w] : j["windows"].items()) {
    if (!find_panel(name) || !w.is_object() || !w.contains("rect")) continue;
    const auto& r = w["rect"];
    if (!r.is_array() || r.size() != 4 || !r[0].is_number() || !r[1].is_number() || !r[2].is_number() ||
        !r[3].is_number())
      continue;
    ViewerUi::DrawnWindow d{r[0].get<float>(), r[1].get<float>(), r[2].get<float>(), r[3].get<float>(), ""};
    if (w.contains("tab") && w["tab"].is_string()) d.tab = w["tab"].get<std::string>();
    ui.recorded_windows[name] = d;
  }
}

}  // namespace

nlohmann::json save_view_settings(PanelContext& ctx, const std::string& only_panel) {
  const bool window = only_panel.empty() || only_panel == "window";
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : panels())
    if (p.save_settings && (window || only_panel == p.name)) j[p.name] = p.save_settings(ctx);
  if (window) {
    j["window"] = window_settings(ctx.ui);
  } else if (const auto c = ctx.ui.drawn_content.find(only_panel); c != ctx.ui.drawn_content.end()) {
    const float s = ctx.ui.scale > 0 ? ctx.ui.scale : 1.0f;
    j["window"] = {{"content", {{only_panel, {c->second[0] / s, c->second[1] / s}}}}};
  }
  return j;
}

void load_view_settings(PanelContext& ctx, const nlohmann::json& settings) {
  if (!settings.is_object()) return;
  for (const auto& p : panels())
    if (p.load_settings && settings.contains(p.name)) p.load_settings(ctx, settings[p.name]);
  if (settings.contains("window")) load_window_settings(ctx.ui, settings["window"]);
}

std::optional<FigureSize> panel_figure_size(const ViewerUi& ui, const std::string& panel) {
  const auto it = ui.drawn_content.find(panel);
  if (it == ui.drawn_content.end()) return std::nullopt;
  // The headless figure draws the panel in a window filling the image: title bar and padding around
  // the content (as viewer_frame.cpp's only-panel window).
  const ImGuiStyle& style = ImGui::GetStyle();
  const float s = ui.scale > 0 ? ui.scale : 1.0f;
  const float title = ImGui::GetFontSize() + 2.0f * style.FramePadding.y;
  const float w = (it->second[0] + 2.0f * style.WindowPadding.x) / s;
  const float h = (it->second[1] + title + 2.0f * style.WindowPadding.y) / s;
  return FigureSize{static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h))};
}

}  // namespace haptoscope::widgets
