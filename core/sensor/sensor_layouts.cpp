#include "core/sensor/sensor_layouts.hpp"

#include <algorithm>
#include <cstddef>

namespace haptoscope::sensor {

namespace {

// Preset geometry (METHOD.md §1, thesis §3.1): both presets share the 60 x 30 mm base.
constexpr double kBaseLength = 0.060;  // along the rows (pad x)
constexpr double kBaseWidth = 0.030;   // along the columns (pad y)
constexpr double kFoamThickness = 0.004;

// Fig. 3.4 as used here: the signal equals the compression up to the peak at 80 % compression
// (so that Eq 3.1 with e_max = 1 inverts the rising part exactly), then falls smoothly
// (quadratically) to 0.55 at full compression.
constexpr double kPeakCompression = 0.8;
constexpr double kSignalAtFullCompression = 0.55;
constexpr int kCurveSamples = 100;  // intervals of 1 % compression

double curve_value(double c) {
  if (c <= kPeakCompression) return c;
  const double s = (c - kPeakCompression) / (1.0 - kPeakCompression);
  return kPeakCompression - (kPeakCompression - kSignalAtFullCompression) * s * s;
}

}  // namespace

bool parse_pad_kind(const std::string& text, PadKind& out) {
  if (text == "standard") {
    out = PadKind::standard;
    return true;
  }
  if (text == "hi-res") {
    out = PadKind::hi_res;
    return true;
  }
  return false;
}

const char* to_string(PadKind kind) { return kind == PadKind::standard ? "standard" : "hi-res"; }

SignalCurve default_signal_curve() {
  SignalCurve curve;
  curve.compression.reserve(kCurveSamples + 1);
  curve.signal.reserve(kCurveSamples + 1);
  for (int k = 0; k <= kCurveSamples; ++k) {
    const double c = static_cast<double>(k) / kCurveSamples;
    curve.compression.push_back(c);
    curve.signal.push_back(curve_value(c));
  }
  return curve;
}

double signal_at(const SignalCurve& curve, double compression) {
  const std::vector<double>& xs = curve.compression;
  const std::vector<double>& ys = curve.signal;
  if (xs.empty() || xs.size() != ys.size()) return 0.0;
  if (compression <= xs.front()) return ys.front();
  if (compression >= xs.back()) return ys.back();
  const auto upper = std::upper_bound(xs.begin(), xs.end(), compression);
  const std::size_t i = static_cast<std::size_t>(upper - xs.begin());  // xs[i-1] <= c < xs[i]
  const double t = (compression - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

SensorLayout make_pad_layout(PadKind kind, int id, const std::string& name) {
  SensorLayout layout;
  layout.id = id;
  layout.name = name;
  if (kind == PadKind::standard) {
    layout.rows = 12;
    layout.cols = 6;
    layout.pitch_row = 0.005;
    layout.pitch_col = 0.005;
  } else {
    layout.rows = 27;
    layout.cols = 12;
    layout.pitch_row = kBaseLength / 27.0;  // ~2.22 mm
    layout.pitch_col = kBaseWidth / 12.0;   // 2.5 mm
  }
  layout.foam_thickness = kFoamThickness;
  layout.e_max = 1.0;
  const std::size_t n = static_cast<std::size_t>(layout.rows * layout.cols);
  layout.sensel_xy.reserve(n);
  for (int r = 0; r < layout.rows; ++r) {
    for (int c = 0; c < layout.cols; ++c) {
      layout.sensel_xy.emplace_back((r - 0.5 * (layout.rows - 1)) * layout.pitch_row,
                                    (c - 0.5 * (layout.cols - 1)) * layout.pitch_col);
    }
  }
  layout.gain.assign(n, 1.0);
  layout.curve = default_signal_curve();
  return layout;
}

}  // namespace haptoscope::sensor
