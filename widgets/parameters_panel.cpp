// Parameters panel: every RecognitionParams entry from the descriptor table (METHOD.md name, value,
// thesis default, unit; tooltip with the equation and the doc line), the method selector, and the
// run: editing a value restarts the engine in its worker (progress bar, cancel); a parameter set that
// was run before is served from the session's results cache (keyed by the parameter hash).
// Reset to the thesis defaults; save / load parameter sets as JSON.

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {

struct ParametersPanelState {
  recognition::RecognitionParams draft;
  std::string synced_hash;  // params_hash of the model's parameters the draft was taken from
  std::string file = "params.json";
  std::string file_message;
  nlohmann::json drawn = nlohmann::json::object();  // the table's last frame, for the recipe
};

constexpr recognition::Method kMethods[] = {
    recognition::Method::batch_ransac, recognition::Method::batch_ransac_icp, recognition::Method::bricpsf,
    recognition::Method::bricpsf_movable, recognition::Method::parts};

void describe(const recognition::ParamDescriptor& d, const std::string& default_text) {
  if (!ImGui::IsItemHovered()) return;
  ImGui::BeginTooltip();
  ImGui::Text("%s  (%s)", d.name, d.equation);
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28);
  ImGui::TextUnformatted(d.doc);
  ImGui::PopTextWrapPos();
  ImGui::Text("thesis default %s %s", default_text.c_str(), d.unit);
  ImGui::EndTooltip();
}

// The value column's width: the widest value or default as text (InputDouble's "%.6g", InputInt's
// "%d"), its frame padding and room for the caret, at least the header's and four characters'.
constexpr const char* kDoubleFormat = "%.6g";

std::string value_text(const recognition::ParamDescriptor& d, const recognition::RecognitionParams& p) {
  char text[48] = "";
  if (auto m = std::get_if<double recognition::RecognitionParams::*>(&d.member))
    std::snprintf(text, sizeof(text), kDoubleFormat, p.*(*m));
  else if (auto mi = std::get_if<int recognition::RecognitionParams::*>(&d.member))
    std::snprintf(text, sizeof(text), "%d", p.*(*mi));
  else if (auto mb = std::get_if<bool recognition::RecognitionParams::*>(&d.member))
    std::snprintf(text, sizeof(text), "%s", p.*(*mb) ? "true" : "false");
  return text;
}

float value_field_width(const recognition::RecognitionParams& draft) {
  static const recognition::RecognitionParams defaults;
  const ImGuiStyle& style = ImGui::GetStyle();
  float widest = std::max(ImGui::CalcTextSize("value").x, ImGui::GetFontSize() * 4);
  for (const auto& d : recognition::param_descriptors()) {
    if (std::holds_alternative<bool recognition::RecognitionParams::*>(d.member)) continue;
    widest = std::max({widest, ImGui::CalcTextSize(value_text(d, draft).c_str()).x,
                       ImGui::CalcTextSize(value_text(d, defaults).c_str()).x});
  }
  return std::ceil(widest + 2 * style.FramePadding.x + ImGui::GetFontSize() * 0.5f);
}

// `name` cut to `max_width` pixels with ".." when longer (the tooltip names it in full).
std::string fitted_name(const char* name, float max_width) {
  std::string s = name;
  if (ImGui::CalcTextSize(s.c_str()).x <= max_width) return s;
  while (!s.empty() && ImGui::CalcTextSize((s + "..").c_str()).x > max_width) s.pop_back();
  return s + "..";
}

// One row; returns true when the user finished an edit that changed the value. `drawn` gets what the
// row showed (for the figure recipe: tests check that values are not clipped).
bool edit_row(const recognition::ParamDescriptor& d, recognition::RecognitionParams& draft, float name_width,
              float field_width, nlohmann::json& drawn) {
  static const recognition::RecognitionParams defaults;
  bool committed = false;
  const std::string default_text = value_text(d, defaults);
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::AlignTextToFramePadding();
  const std::string shown_name = fitted_name(d.name, name_width);
  ImGui::TextUnformatted(shown_name.c_str());
  describe(d, default_text);
  ImGui::TableNextColumn();
  ImGui::PushID(d.name);
  bool modified = false;
  const std::string text = value_text(d, draft);
  if (auto m = std::get_if<double recognition::RecognitionParams::*>(&d.member)) {
    double v = draft.*(*m);
    ImGui::SetNextItemWidth(field_width);
    ImGui::InputDouble("##v", &v, 0.0, 0.0, kDoubleFormat);
    if (ImGui::IsItemDeactivatedAfterEdit() && v != draft.*(*m)) {
      draft.*(*m) = v;
      committed = true;
    }
    modified = draft.*(*m) != defaults.*(*m);
  } else if (auto mi = std::get_if<int recognition::RecognitionParams::*>(&d.member)) {
    int v = draft.*(*mi);
    ImGui::SetNextItemWidth(field_width);
    ImGui::InputInt("##v", &v, 0, 0);
    if (ImGui::IsItemDeactivatedAfterEdit() && v != draft.*(*mi)) {
      draft.*(*mi) = v;
      committed = true;
    }
    modified = draft.*(*mi) != defaults.*(*mi);
  } else if (auto mb = std::get_if<bool recognition::RecognitionParams::*>(&d.member)) {
    bool v = draft.*(*mb);
    if (ImGui::Checkbox("##v", &v)) {
      draft.*(*mb) = v;
      committed = true;
    }
    modified = draft.*(*mb) != defaults.*(*mb);
  }
  note_item(std::string("parameters.") + d.name);  // the value field
  const ImVec2 field_min = ImGui::GetItemRectMin(), field_max = ImGui::GetItemRectMax();
  describe(d, default_text);
  ImGui::PopID();
  ImGui::TableNextColumn();
  ImGui::AlignTextToFramePadding();
  ImGui::TextDisabled("%s", d.unit);
  ImGui::TableNextColumn();
  ImGui::AlignTextToFramePadding();
  if (modified)
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "%s", default_text.c_str());
  else
    ImGui::TextDisabled("%s", default_text.c_str());
  ImGui::TableNextColumn();
  ImGui::AlignTextToFramePadding();
  ImGui::TextDisabled("%s", d.equation);
  const bool is_bool = std::holds_alternative<bool recognition::RecognitionParams::*>(d.member);
  drawn.push_back(
      {{"name", d.name},
       {"shown_name", shown_name},
       {"value", text},
       {"field", {field_min.x, field_min.y, field_max.x, field_max.y}},
       // The frame the value's text needs (a checkbox: its square).
       {"text_width",
        is_bool ? 0.0f : ImGui::CalcTextSize(text.c_str()).x + 2 * ImGui::GetStyle().FramePadding.x}});
  return committed;
}

void draw_run_controls(PanelContext& ctx) {
  ViewerModel& model = ctx.model;
  const auto& summary = model.run_summary();
  const int steps = std::max(1, model.steps());
  if (model.engine_running()) {
    char label[64];
    std::snprintf(label, sizeof(label), "step %d/%d", model.published(), model.steps());
    ImGui::ProgressBar(static_cast<float>(model.published()) / steps,
                       ImVec2(ImGui::GetContentRegionAvail().x - ImGui::GetFontSize() * 5, 0), label);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) model.cancel_engine();
  } else {
    ImGui::Text("run: %s%s, %d/%d steps", engine::to_string(summary.state),
                summary.from_cache ? " (from cache)" : "", model.published(), model.steps());
    ImGui::SameLine();
    if (ImGui::Button("Run again") && model.session() && model.database()) (void)model.restart_engine();
  }
  // The run's (effective) parameters: sigma_eef < 0 resolved from the session (session_params.hpp).
  ImGui::TextDisabled(
      "params hash %s",
      (summary.params_hash.empty() ? recognition::params_hash(model.params()) : summary.params_hash).c_str());
}

}  // namespace

void draw_parameters_panel(PanelContext& ctx) {
  auto& s = ctx.ui.panel_state<ParametersPanelState>("parameters");
  ViewerModel& model = ctx.model;
  const std::string model_hash = recognition::params_hash(model.params());
  if (model_hash != s.synced_hash) {
    s.draft = model.params();
    s.synced_hash = model_hash;
  }
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 10);
  if (ImGui::BeginCombo("method", recognition::to_string(model.method()))) {
    for (recognition::Method m : kMethods)
      if (ImGui::Selectable(recognition::to_string(m), m == model.method()) && m != model.method())
        model.set_method(m);
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Button("Thesis defaults")) model.set_params(recognition::RecognitionParams{});
  draw_run_controls(ctx);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
  ImGui::InputText("##file", &s.file);
  ImGui::SameLine();
  if (ImGui::Button("Save")) {
    Status saved = recognition::save_params(model.params(), s.file);
    s.file_message = saved ? "saved " + s.file : saved.error().message;
  }
  ImGui::SameLine();
  if (ImGui::Button("Load")) {
    auto loaded = recognition::load_params(s.file);
    if (loaded) {
      model.set_params(*loaded);
      s.file_message = "loaded " + s.file;
    } else {
      s.file_message = loaded.error().message;
      model.log().error(s.file_message);
    }
  }
  if (!s.file_message.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s", s.file_message.c_str());
  }
  // The table scrolls sideways instead of squeezing a column: the parameter's name stays (frozen) with its
  // value beside it; a name wider than the panel leaves for the value is cut with "..".
  const ImGuiStyle& style = ImGui::GetStyle();
  const float field_width = value_field_width(s.draft);
  const float visible = ImGui::GetContentRegionAvail().x - style.ScrollbarSize;
  const float name_width =
      std::max(ImGui::GetFontSize() * 6, visible - field_width - 4 * style.CellPadding.x - 2.0f);
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollX | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  nlohmann::json& drawn = s.drawn;
  drawn = {{"field_width", field_width}, {"name_width", name_width}, {"rows", nlohmann::json::array()}};
  if (!ImGui::BeginTable("##params", 5, flags)) return;
  {
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    drawn["table_x"] = {origin.x, origin.x + visible};  // what shows without scrolling sideways
  }
  ImGui::TableSetupScrollFreeze(1, 1);
  ImGui::TableSetupColumn("parameter", ImGuiTableColumnFlags_NoHide);
  ImGui::TableSetupColumn("value");
  ImGui::TableSetupColumn("unit");
  ImGui::TableSetupColumn("default");
  ImGui::TableSetupColumn("eq.");
  ImGui::TableHeadersRow();
  bool committed = false;
  for (const auto& d : recognition::param_descriptors())
    committed = edit_row(d, s.draft, name_width, field_width, drawn["rows"]) || committed;
  ImGui::EndTable();
  if (committed) {
    if (Status valid = recognition::validate(s.draft); !valid) {
      model.log().error(valid.error().message);
      s.draft = model.params();  // the invalid value is not kept
    } else {
      model.set_params(s.draft);  // restarts the engine (or serves the cached run for this hash)
    }
  }
}

nlohmann::json save_parameters_settings(PanelContext& ctx) {
  // What the table showed: per row the name as shown, the value's text, its field (pixels in the
  // image) and the width its text needs; not read back.
  return ctx.ui.panel_state<ParametersPanelState>("parameters").drawn;
}

}  // namespace haptoscope::widgets
