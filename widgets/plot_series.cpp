#include "widgets/plot_series.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

namespace haptoscope::widgets {

PlotSeries plot_series(const ViewerModel& model) {
  PlotSeries s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < model.steps(); ++k) {
    const auto snap = model.snapshot(k);
    if (!snap) break;
    s.step.push_back(k);
    s.top1_weight.push_back(snap->hypotheses.empty() ? 0.0 : snap->hypotheses.front().hypothesis.weight());
    if (const auto m = model.metrics(k)) {  // against the annotated ground truth
      s.true_rank.push_back(m->true_rank >= 0 ? m->true_rank + 1.0 : nan);
      s.pose_error_mm.push_back(1000.0 * m->pose_error_m);
    } else {
      s.true_rank.push_back(nan);
      s.pose_error_mm.push_back(nan);
    }
  }
  return s;
}

std::string plot_series_csv(const PlotSeries& s) {
  std::string out = "step,true_rank,top1_weight,pose_error_mm\n";
  char line[256];
  auto field = [](double v, char* buf, std::size_t n) {
    if (std::isnan(v))
      buf[0] = 0;
    else
      std::snprintf(buf, n, "%.17g", v);  // round-trips the double exactly
  };
  for (std::size_t i = 0; i < s.step.size(); ++i) {
    char rank[32], weight[32], error[32];
    field(s.true_rank[i], rank, sizeof(rank));
    field(s.top1_weight[i], weight, sizeof(weight));
    field(s.pose_error_mm[i], error, sizeof(error));
    std::snprintf(line, sizeof(line), "%d,%s,%s,%s\n", static_cast<int>(s.step[i]), rank, weight, error);
    out += line;
  }
  return out;
}

Status write_plot_series_csv(const PlotSeries& series, const std::string& path) {
  std::ofstream out(path);
  if (!out) return make_error(path, "", "cannot write the CSV");
  out << plot_series_csv(series);
  if (!out) return make_error(path, "", "write failed");
  return ok_status();
}

}  // namespace haptoscope::widgets
