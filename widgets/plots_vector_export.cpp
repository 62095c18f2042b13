#include "widgets/plots_vector_export.hpp"

#include <vtkAxis.h>
#include <vtkChartMatrix.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkGL2PSExporter.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkVector.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/engine/metrics.hpp"

namespace haptoscope::widgets {

namespace {

struct ChartSpec {
  const char* title;
  const char* y_title;
  const std::vector<double>* values;
  double y_min, y_max;
  bool inverted;  // rank: 1 at the top (plotted as -rank with relabelled ticks)
};

vtkSmartPointer<vtkTable> two_column_table(const std::vector<double>& x, const std::vector<double>& y) {
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> xs, ys;
  xs->SetName("step");
  ys->SetName("value");
  for (std::size_t i = 0; i < x.size(); ++i) {
    xs->InsertNextValue(x[i]);
    ys->InsertNextValue(y[i]);
  }
  table->AddColumn(xs);
  table->AddColumn(ys);
  return table;
}

// A polyline without markers: VTK writes plot markers through GL2PS as paths with an undefined
// ExtGState (PDF readers report syntax errors), so the vector figure has none.
void add_line(vtkChartXY* chart, const std::vector<double>& x, const std::vector<double>& y,
              const unsigned char rgb[3], float width) {
  vtkPlot* plot = chart->AddPlot(vtkChart::LINE);
  plot->SetInputData(two_column_table(x, y), 0, 1);
  plot->SetColor(rgb[0], rgb[1], rgb[2], 255);
  plot->SetWidth(width);
  if (auto* points = vtkPlotPoints::SafeDownCast(plot)) points->SetMarkerStyle(vtkPlotPoints::NONE);
}

void fill_chart(vtkChartXY* chart, const ChartSpec& spec, const VectorPlotsRequest& r) {
  static constexpr unsigned char kSeries[3] = {31, 119, 180}, kCurrent[3] = {255, 120, 40};
  const auto& steps = r.series.step;
  const auto& v = *spec.values;
  auto plotted = [&](double value) { return spec.inverted ? -value : value; };
  // One line per run of consecutive finite values: a value missing at a step (the true object not
  // among the hypotheses) leaves a gap, as in the panel.
  std::vector<double> xs, ys;
  auto flush = [&] {
    if (xs.size() == 1) {  // a lone value: a short level tick so that it shows
      xs = {xs[0] - 0.15, xs[0] + 0.15};
      ys = {ys[0], ys[0]};
    }
    if (!xs.empty()) add_line(chart, xs, ys, kSeries, 2.0f);
    xs.clear();
    ys.clear();
  };
  for (std::size_t i = 0; i < v.size() && i < steps.size(); ++i) {
    if (!std::isfinite(v[i])) {
      flush();
      continue;
    }
    xs.push_back(steps[i]);
    ys.push_back(plotted(std::clamp(v[i], spec.y_min, spec.y_max)));
  }
  flush();
  const double lo = spec.inverted ? -spec.y_max - 0.5 : spec.y_min;
  // Headroom above the data: the chart title sits at the top of the plot area.
  const double hi = spec.inverted ? -spec.y_min + 0.5 : spec.y_max + 0.08 * (spec.y_max - spec.y_min);
  add_line(chart, {static_cast<double>(r.current_step), static_cast<double>(r.current_step)}, {lo, hi},
           kCurrent, 1.5f);

  chart->SetTitle(spec.title);
  chart->GetTitleProperties()->SetFontSize(14);
  const int last = std::max(1, r.total_steps - 1);
  vtkAxis* x = chart->GetAxis(vtkAxis::BOTTOM);
  x->SetTitle("step");
  x->SetBehavior(vtkAxis::FIXED);
  x->SetRange(0.0, last);
  vtkAxis* y = chart->GetAxis(vtkAxis::LEFT);
  y->SetTitle(spec.y_title);
  y->SetBehavior(vtkAxis::FIXED);
  y->SetRange(lo, hi);
  if (spec.inverted) {  // ticks at -1, -2, ... labelled 1, 2, ...
    vtkNew<vtkDoubleArray> positions;
    vtkNew<vtkStringArray> labels;
    const int max_rank = static_cast<int>(std::lround(spec.y_max));
    const int every = std::max(1, max_rank / 8);
    for (int k = 1; k <= max_rank; k = k == 1 && every > 1 ? every : k + every) {  // 1, every, 2 every, ...
      positions->InsertNextValue(-k);
      labels->InsertNextValue(std::to_string(k));
    }
    y->SetCustomTickPositions(positions, labels);
  }
}

}  // namespace

bool parse_vector_format(const std::string& extension, VectorFormat& format) {
  std::string e = extension;
  if (!e.empty() && e.front() == '.') e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  if (e == "pdf") {
    format = VectorFormat::pdf;
    return true;
  }
  if (e == "eps") {
    format = VectorFormat::eps;
    return true;
  }
  return false;
}

Status write_vector_plots(const VectorPlotsRequest& r, VectorFormat format, const std::string& path) {
  namespace fs = std::filesystem;
  if (r.series.step.empty()) return make_error(path, "", "no computed steps to plot");
  if (r.width < 16 || r.height < 16) return make_error(path, "", "page size below 16x16 points");
  double max_rank = 5.0, max_weight = 0.0;  // as the panel: ranks 1..5 at least
  for (double v : r.series.true_rank)
    if (std::isfinite(v)) max_rank = std::max(max_rank, v);
  for (double w : r.series.top1_weight)
    if (std::isfinite(w)) max_weight = std::max(max_weight, w);
  std::vector<ChartSpec> specs;
  if (r.has_ground_truth)
    specs.push_back({"rank of the true object (gap: not among the hypotheses)", "rank", &r.series.true_rank,
                     1.0, max_rank, true});
  specs.push_back({"top-1 weight (Eq 5.1)", "weight", &r.series.top1_weight, 0.0,
                   max_weight > 0 ? max_weight * 1.05 : 1.0, false});
  if (r.has_ground_truth)
    specs.push_back({"top-1 pose error (bounded at 40 mm, METHOD.md 11)", "mm", &r.series.pose_error_mm, 0.0,
                     1000.0 * engine::kPoseErrorBound, false});

  vtkNew<vtkGenericOpenGLRenderWindow> window;  // on the provider's current context (DESIGN.md)
  window->SetOwnContext(false);
  window->SetIsCurrent(true);
  window->SetMultiSamples(0);
  window->SetFrameBlitModeToNoBlit();
  window->SetMapped(1);
  window->SwapBuffersOff();
  window->SetSize(r.width, r.height);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->SetBackgroundAlpha(1.0);
  window->AddRenderer(renderer);
  vtkNew<vtkContextActor> actor;
  vtkNew<vtkChartMatrix> matrix;
  const int n = static_cast<int>(specs.size());
  matrix->SetSize(vtkVector2i(1, n));
  matrix->SetGutter(vtkVector2f(30.0f, 60.0f));
  for (int i = 0; i < n; ++i) {  // row 0 is the bottom chart: the first spec goes on top
    auto* chart = vtkChartXY::SafeDownCast(matrix->GetChart(vtkVector2i(0, n - 1 - i)));
    if (!chart) return make_error(path, "", "VTK could not create a chart");
    fill_chart(chart, specs[static_cast<std::size_t>(i)], r);
  }
  actor->GetScene()->AddItem(matrix);
  renderer->AddActor(actor);
  window->Render();

  vtkNew<vtkGL2PSExporter> exporter;
  exporter->SetRenderWindow(window);
  if (format == VectorFormat::pdf)
    exporter->SetFileFormatToPDF();
  else
    exporter->SetFileFormatToEPS();
  const fs::path target(path);
  const fs::path prefix = target.parent_path() / target.stem();
  exporter->SetFilePrefix(prefix.string().c_str());
  exporter->SetTitle(r.title.empty() ? "Haptoscope plots" : r.title.c_str());
  exporter->CompressOff();  // plain content streams: readable, and diffable between runs
  exporter->SetSortToOff();
  exporter->DrawBackgroundOn();
  exporter->TextAsPathOff();
  exporter->Write3DPropsAsRasterImageOff();
  exporter->SilentOn();
  std::error_code ec;
  const fs::path written = fs::path(prefix.string() + (format == VectorFormat::pdf ? ".pdf" : ".eps"));
  fs::remove(written, ec);
  exporter->Write();
  window->Finalize();
  if (!fs::exists(written, ec) || fs::file_size(written, ec) == 0)
    return make_error(written.string(), "", "the GL2PS exporter wrote nothing");
  return ok_status();
}

}  // namespace haptoscope::widgets
