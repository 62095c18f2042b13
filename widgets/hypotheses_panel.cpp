// Hypotheses panel: the top-k table of the current step (rank, object, weight, wt_cont, wt_free,
// origin, age, last ICP correction, pose error vs ground truth, weight sparkline). Clicking a row
// selects the hypothesis everywhere (clicking it again clears the selection).

#include <imgui.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "core/engine/metrics.hpp"
#include "widgets/input_script.hpp"
#include "widgets/lineage_view.hpp"
#include "widgets/panel.hpp"
#include "widgets/parts_hypotheses.hpp"

namespace haptoscope::widgets {

namespace {

// The table's columns; part fitting (method parts) has no wt_cont / wt_free: what it was fitted from.
constexpr std::array<const char*, 11> kColumns = {
    "#",   "object", "ln weight", "ln wt_cont",  "ln wt_free",          "origin",
    "age", "ICP mm", "ICP deg",   "pose err mm", "ln weight over steps"};
constexpr std::array<const char*, 11> kPartFittingColumns = {
    "#",       "object",      "ln weight (Eq 9.2)",  "parts", "points", "origin", "age", "ICP mm",
    "ICP deg", "pose err mm", "ln weight over steps"};

struct HypothesesPanelState {
  int k = 10;
  nlohmann::json shown_rows = nlohmann::json::array();  // the table's last frame, for the recipe
  nlohmann::json columns = nlohmann::json::array();     // its column headers
  LineageViewState lineage;                             // the river under the table
};

// Pose error (METHOD.md §11, unbounded) of a hypothesis of the true object; < 0 when not applicable.
// Against the viewer's ground truth (annotated over recorded: an edit shows at once).
double pose_error_mm(const ViewerModel& model, const recognition::Hypothesis& h, int step) {
  const session::GroundTruth* gt = model.ground_truth();
  const database::Database* db = model.database();
  if (!gt || !db || step < 0 || step >= static_cast<int>(gt->T_world_object.size())) return -1;
  const auto truth = db->find(gt->object);
  if (!truth || static_cast<int>(*truth) != h.object) return -1;
  return 1000.0 * engine::pose_error(db->objects[*truth].model.fine_points,
                                     gt->T_world_object[static_cast<std::size_t>(step)], h.T_world_object);
}

// The weights' natural logs. Weights near 1 (wt_cont) or tiny (wt_free underflows) all print as "1" or
// "0" in a few digits; their logs stay apart. ln wt_free comes from the log weight (finite where
// wt_free underflows to 0): ln weight = ln wt_cont + ln wt_free (Eq 5.1).
struct LogWeights {
  double weight = 0.0, wt_cont = 0.0, wt_free = 0.0;
};

LogWeights log_weights(const recognition::Evaluation& e) {
  LogWeights l;
  l.weight = e.log_weight;
  l.wt_cont = e.wt_cont > 0.0 ? std::log(e.wt_cont) : e.log_weight;
  l.wt_free = e.log_weight - l.wt_cont;
  return l;
}

// Four significant digits of the log (ln wt_cont = -mean contact error, e.g. -0.0006631); the hover
// shows the weight itself with nine.
void log_weight_cell(double log_value, double value, const char* what) {
  if (std::abs(log_value) < 1e-12) log_value = 0.0;  // no "-0"
  ImGui::Text("%.4g", log_value);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s = %.9g\nln = %.9g", what, value, log_value);
}

}  // namespace

void draw_hypotheses_panel(PanelContext& ctx) {
  auto& state = ctx.ui.panel_state<HypothesesPanelState>("hypotheses");
  const auto& snap = ctx.model.current();
  if (!snap) {
    ImGui::TextDisabled(ctx.model.database() ? "step not computed yet" : "no results: open a database");
    return;
  }
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
  ImGui::SliderInt("top k", &state.k, 1, 100);
  ImGui::SameLine();
  ImGui::TextDisabled("%zu hypotheses at step %d%s", snap->hypotheses.size(), snap->step,
                      snap->from_cache ? " (cached)" : "");
  const auto metrics = ctx.model.metrics(snap->step);
  if (metrics) {
    ImGui::SameLine();
    if (metrics->true_rank >= 0)
      ImGui::Text("  true object rank %d", metrics->true_rank + 1);
    else
      ImGui::Text("  true object not in the list");
  }
  if (snap->hypotheses.empty()) {
    ImGui::TextDisabled("no hypotheses at this step");
    return;
  }
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_Resizable | ImGuiTableFlags_SizingFixedFit;
  // Part fitting (method parts) weighs a hypothesis by Eq 9.2 alone: no wt_cont / wt_free; its columns
  // say what it was fitted from instead.
  const bool part_fitting = ctx.model.method() == recognition::Method::parts;
  if (part_fitting)
    ImGui::TextDisabled(
        "part fitting: ln weight = ln of the Eq 9.2 weight; parts, points: the region / part matches fitted "
        "and "
        "their regions' points (hover origin: which)");
  else
    ImGui::TextDisabled(
        "weights as natural logs: ln weight = ln wt_cont + ln wt_free; 0 is weight 1, -1 is 0.37 (hover: "
        "value)");
  // The table above, the lineage river of the same top-k below (when the panel is tall enough).
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float river_h = avail.y >= ImGui::GetFontSize() * 16 ? std::floor(avail.y * 0.42f) : 0.0f;
  if (!ImGui::BeginTable("##hypotheses", 11, flags, ImVec2(0.0f, river_h > 0 ? avail.y - river_h : 0.0f)))
    return;
  ImGui::TableSetupScrollFreeze(0, 1);
  state.columns = nlohmann::json::array();
  for (const char* h : part_fitting ? kPartFittingColumns : kColumns) {
    ImGui::TableSetupColumn(
        h, std::string(h) == "ln weight over steps" ? ImGuiTableColumnFlags_WidthStretch : 0);
    state.columns.push_back(h);
  }
  ImGui::TableHeadersRow();
  const std::size_t rows = std::min<std::size_t>(snap->hypotheses.size(), static_cast<std::size_t>(state.k));
  const std::int64_t truth_rank = metrics ? metrics->true_rank : -1;
  state.shown_rows = nlohmann::json::array();
  for (std::size_t i = 0; i < rows; ++i) {
    const auto& tracked = snap->hypotheses[i];
    const auto& h = tracked.hypothesis;
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    char rank[32];
    std::snprintf(rank, sizeof(rank), "%zu", i + 1);
    const bool selected = h.id == ctx.model.selected_id();
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::Selectable(rank, selected, ImGuiSelectableFlags_SpanAllColumns))
      ctx.model.select_hypothesis(selected ? -1 : h.id);
    note_item("hypotheses.row." + std::to_string(i + 1));  // 1-based rank, as the # column
    ImGui::PopID();
    ImGui::TableNextColumn();
    const std::string& name = i < snap->object_names.size() ? snap->object_names[i] : std::string("?");
    if (static_cast<std::int64_t>(i) == truth_rank)
      ImGui::TextColored(ImVec4(0.4f, 0.9f, 0.45f, 1.0f), "%s", name.c_str());
    else
      ImGui::TextUnformatted(name.c_str());
    const LogWeights logs = log_weights(h.evaluation);
    ImGui::TableNextColumn();
    std::optional<FittedFrom> fitted;
    if (part_fitting) {
      log_weight_cell(logs.weight, h.evaluation.weight, "weight (Eq 9.2)");
      fitted = fitted_from(ctx.model, snap->step, i);
      ImGui::TableNextColumn();
      if (fitted)
        ImGui::Text("%zu", fitted->parts);
      else
        ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      if (fitted)
        ImGui::Text("%d", fitted->points);
      else
        ImGui::TextDisabled("-");
    } else {
      log_weight_cell(logs.weight, h.evaluation.weight, "weight (Eq 5.1)");
      ImGui::TableNextColumn();
      log_weight_cell(logs.wt_cont, h.evaluation.wt_cont, "wt_cont (Eq 4.2 / 5.2)");
      ImGui::TableNextColumn();
      log_weight_cell(logs.wt_free, h.evaluation.wt_free, "wt_free (Eq 5.4)");
    }
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(recognition::to_string(h.origin));
    describe_part_fitting(ctx.model, snap->step, i);  // hover: the region / part matches it came from
    ImGui::TableNextColumn();
    ImGui::Text("%d", h.origin_step >= 0 ? snap->step - h.origin_step : 0);
    const geometry::Pose correction =
        tracked.history.empty() ? geometry::Pose::Identity() : tracked.history.back().icp_correction;
    ImGui::TableNextColumn();
    ImGui::Text("%.2f", 1000.0 * correction.translation().norm());
    ImGui::TableNextColumn();
    ImGui::Text("%.2f", Eigen::AngleAxisd(correction.rotation()).angle() * 180.0 / M_PI);
    ImGui::TableNextColumn();
    const double error = pose_error_mm(ctx.model, h, snap->step);
    state.shown_rows.push_back({{"rank", i + 1},
                                {"object", i < snap->object_names.size() ? snap->object_names[i] : ""},
                                {"pose_error_mm", error >= 0 ? nlohmann::json(error) : nlohmann::json()}});
    if (fitted) {
      state.shown_rows.back()["parts"] = fitted->parts;
      state.shown_rows.back()["points"] = fitted->points;
    }
    if (error >= 0)
      ImGui::Text("%.1f", error);
    else
      ImGui::TextDisabled("-");
    ImGui::TableNextColumn();
    std::vector<float> weights;
    for (const auto& record : tracked.history) weights.push_back(static_cast<float>(record.log_weight));
    if (weights.size() >= 2)
      ImGui::PlotLines("##spark", weights.data(), static_cast<int>(weights.size()), 0, nullptr, 0.0f, FLT_MAX,
                       ImVec2(std::max(ImGui::GetContentRegionAvail().x, 1.0f), ImGui::GetTextLineHeight()));
  }
  ImGui::EndTable();
  if (river_h <= 0) return;
  ImGui::TextDisabled("lineage: rank of each top-%d hypothesis over the steps (colour: object; hover, click)",
                      state.k);
  draw_lineage(ctx, state.lineage, state.k, ImGui::GetContentRegionAvail().x,
               ImGui::GetContentRegionAvail().y);
}

nlohmann::json save_hypotheses_settings(PanelContext& ctx) {
  const auto& state = ctx.ui.panel_state<HypothesesPanelState>("hypotheses");
  // "rows", "columns": what the table showed (rank, object, pose error in mm or null; for part fitting
  // the parts and points it was fitted from) and its headers; not read back.
  return {{"k", state.k}, {"rows", state.shown_rows}, {"columns", state.columns}};
}

void load_hypotheses_settings(PanelContext& ctx, const nlohmann::json& j) {
  if (j.contains("k") && j["k"].is_number_integer())
    ctx.ui.panel_state<HypothesesPanelState>("hypotheses").k = std::clamp(j["k"].get<int>(), 1, 100);
}

}  // namespace haptoscope::widgets
