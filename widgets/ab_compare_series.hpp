#pragma once
// The A/B comparison's data (ab_compare_panel.cpp): per step one value of a run (top-1 pose error in
// mm, METHOD.md §11 bounded at 40 mm; or the 1-based rank of the true object), and the per-rank diff
// of two runs' top-k at one step.

#include <optional>
#include <string>
#include <vector>

#include "core/engine/engine.hpp"
#include "widgets/viewer_model.hpp"

namespace haptoscope::widgets {

enum class AbCurve { pose_error = 0, true_rank = 1 };

struct AbSeries {
  std::vector<double> values;  // one per session step; NaN: not published, no ground truth, or absent
};

[[nodiscard]] AbSeries ab_series(const ViewerModel& model, AbCurve curve);

struct AbRankRow {
  int rank = 0;                    // 0-based
  std::string a_object, b_object;  // "" past the end of a list
  double a_weight = 0.0, b_weight = 0.0;
  int a_object_rank_in_b = -1;         // best rank of A's object among all of B's hypotheses; -1: absent
  double a_object_weight_delta = 0.0;  // B's best weight of that object minus A's weight
};

struct AbStepDiff {
  std::vector<AbRankRow> rows;  // k rows (fewer when both lists are shorter)
  double pose_error_a_mm = 0.0, pose_error_b_mm = 0.0;
  std::optional<double> pose_error_delta_mm;  // B - A; nullopt without ground truth metrics
};

// `metrics_a`/`metrics_b`: the steps' metrics (ViewerModel::metrics, against the annotated ground truth).
[[nodiscard]] AbStepDiff diff_step(const engine::StepResult& a, const engine::StepResult& b, int k,
                                   const std::optional<engine::GroundTruthMetrics>& metrics_a,
                                   const std::optional<engine::GroundTruthMetrics>& metrics_b);

}  // namespace haptoscope::widgets
