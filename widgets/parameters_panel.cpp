// Parameters panel: every RecognitionParams entry from the descriptor table (METHOD.md name, value,
// thesis default, unit; tooltip with the equation and the doc line), the method selector, and the
// run: editing a value restarts the engine in its worker (progress bar, cancel); a parameter set that
// was run before is served from the session's results cache (keyed by the parameter hash).
// Reset to the thesis defaults; save / load parameter sets as JSON.

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cstdio>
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

// One row; returns true when the user finished an edit that changed the value.
bool edit_row(const recognition::ParamDescriptor& d, recognition::RecognitionParams& draft) {
  static const recognition::RecognitionParams defaults;
  bool committed = false;
  char default_text[48];
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(d.name);
  const std::string tooltip_name = d.name;
  ImGui::TableNextColumn();
  ImGui::SetNextItemWidth(-1);
  ImGui::PushID(d.name);
  bool modified = false;
  if (auto m = std::get_if<double recognition::RecognitionParams::*>(&d.member)) {
    std::snprintf(default_text, sizeof(default_text), "%g", defaults.*(*m));
    double v = draft.*(*m);
    ImGui::InputDouble("##v", &v, 0.0, 0.0, "%.6g");
    if (ImGui::IsItemDeactivatedAfterEdit() && v != draft.*(*m)) {
      draft.*(*m) = v;
      committed = true;
    }
    modified = draft.*(*m) != defaults.*(*m);
  } else if (auto mi = std::get_if<int recognition::RecognitionParams::*>(&d.member)) {
    std::snprintf(default_text, sizeof(default_text), "%d", defaults.*(*mi));
    int v = draft.*(*mi);
    ImGui::InputInt("##v", &v, 0, 0);
    if (ImGui::IsItemDeactivatedAfterEdit() && v != draft.*(*mi)) {
      draft.*(*mi) = v;
      committed = true;
    }
    modified = draft.*(*mi) != defaults.*(*mi);
  } else if (auto mb = std::get_if<bool recognition::RecognitionParams::*>(&d.member)) {
    std::snprintf(default_text, sizeof(default_text), "%s", defaults.*(*mb) ? "true" : "false");
    bool v = draft.*(*mb);
    if (ImGui::Checkbox("##v", &v)) {
      draft.*(*mb) = v;
      committed = true;
    }
    modified = draft.*(*mb) != defaults.*(*mb);
  }
  note_item(std::string("parameters.") + d.name);  // the value field
  describe(d, default_text);
  ImGui::PopID();
  ImGui::TableNextColumn();
  if (modified)
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "%s", default_text);
  else
    ImGui::TextDisabled("%s", default_text);
  ImGui::TableNextColumn();
  ImGui::TextDisabled("%s", d.unit);
  ImGui::TableNextColumn();
  ImGui::TextDisabled("%s", d.equation);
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
  ImGui::TextDisabled("params hash %s", recognition::params_hash(model.params()).c_str());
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
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("##params", 5, flags)) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("parameter");
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("default");
  ImGui::TableSetupColumn("unit");
  ImGui::TableSetupColumn("eq.");
  ImGui::TableHeadersRow();
  bool committed = false;
  for (const auto& d : recognition::param_descriptors()) committed = edit_row(d, s.draft) || committed;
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

}  // namespace haptoscope::widgets
