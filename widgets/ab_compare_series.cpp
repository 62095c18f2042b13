#include "widgets/ab_compare_series.hpp"

#include <algorithm>
#include <limits>

namespace haptoscope::widgets {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string object_at(const engine::StepResult& r, std::size_t i) {
  return i < r.object_names.size() ? r.object_names[i] : std::string("object " + std::to_string(i));
}
}  // namespace

AbSeries ab_series(const ViewerModel& model, AbCurve curve) {
  AbSeries s;
  s.values.assign(static_cast<std::size_t>(model.steps()), kNaN);
  for (int step = 0; step < model.steps(); ++step) {
    const auto snap = model.snapshot(step);
    const auto metrics = snap ? model.metrics(step) : std::nullopt;  // against the annotated ground truth
    if (!metrics) continue;
    const auto& m = *metrics;
    if (curve == AbCurve::pose_error)
      s.values[static_cast<std::size_t>(step)] = m.pose_error_m * 1000.0;
    else if (m.true_rank >= 0)
      s.values[static_cast<std::size_t>(step)] = m.true_rank + 1;
  }
  return s;
}

AbStepDiff diff_step(const engine::StepResult& a, const engine::StepResult& b, int k,
                     const std::optional<engine::GroundTruthMetrics>& metrics_a,
                     const std::optional<engine::GroundTruthMetrics>& metrics_b) {
  AbStepDiff d;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(0, k)),
                                              std::max(a.hypotheses.size(), b.hypotheses.size()));
  for (std::size_t i = 0; i < n; ++i) {
    AbRankRow row;
    row.rank = static_cast<int>(i);
    if (i < a.hypotheses.size()) {
      row.a_object = object_at(a, i);
      row.a_weight = a.hypotheses[i].hypothesis.weight();
      for (std::size_t j = 0; j < b.hypotheses.size(); ++j)  // ranked best first: the first match is the best
        if (b.hypotheses[j].hypothesis.object == a.hypotheses[i].hypothesis.object) {
          row.a_object_rank_in_b = static_cast<int>(j);
          row.a_object_weight_delta = b.hypotheses[j].hypothesis.weight() - row.a_weight;
          break;
        }
    }
    if (i < b.hypotheses.size()) {
      row.b_object = object_at(b, i);
      row.b_weight = b.hypotheses[i].hypothesis.weight();
    }
    d.rows.push_back(std::move(row));
  }
  if (metrics_a && metrics_b) {
    d.pose_error_a_mm = metrics_a->pose_error_m * 1000.0;
    d.pose_error_b_mm = metrics_b->pose_error_m * 1000.0;
    d.pose_error_delta_mm = d.pose_error_b_mm - d.pose_error_a_mm;
  }
  return d;
}

}  // namespace haptoscope::widgets
