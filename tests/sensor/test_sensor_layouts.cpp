#include <gtest/gtest.h>

#include <cmath>

#include "core/sensor/sensor_layouts.hpp"

namespace haptoscope::sensor {
namespace {

Eigen::Vector2d centroid(const SensorLayout& layout) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : layout.sensel_xy) sum += p;
  return sum / static_cast<double>(layout.sensel_xy.size());
}

TEST(SensorLayouts, StandardIs12x6At5mmPitchCentred) {
  const SensorLayout layout = make_pad_layout(PadKind::standard, 3, "finger1_distal");
  EXPECT_EQ(layout.id, 3);
  EXPECT_EQ(layout.name, "finger1_distal");
  EXPECT_EQ(layout.rows, 12);
  EXPECT_EQ(layout.cols, 6);
  EXPECT_DOUBLE_EQ(layout.pitch_row, 0.005);
  EXPECT_DOUBLE_EQ(layout.pitch_col, 0.005);
  EXPECT_DOUBLE_EQ(layout.foam_thickness, 0.004);
  EXPECT_DOUBLE_EQ(layout.e_max, 1.0);
  ASSERT_EQ(layout.sensel_xy.size(), 72u);
  ASSERT_EQ(layout.gain.size(), 72u);
  for (double g : layout.gain) EXPECT_EQ(g, 1.0);
  EXPECT_LT(centroid(layout).norm(), 1e-12);
  // Row-major: j = row * cols + col; x along rows, y along columns; extreme centres 27.5 / 12.5 mm.
  EXPECT_NEAR(layout.sensel_xy[0].x(), -0.0275, 1e-12);
  EXPECT_NEAR(layout.sensel_xy[0].y(), -0.0125, 1e-12);
  EXPECT_NEAR(layout.sensel_xy[1].y() - layout.sensel_xy[0].y(), 0.005, 1e-12);
  EXPECT_NEAR(layout.sensel_xy[6].x() - layout.sensel_xy[0].x(), 0.005, 1e-12);
  EXPECT_NEAR(layout.sensel_xy[71].x(), 0.0275, 1e-12);
  EXPECT_NEAR(layout.sensel_xy[71].y(), 0.0125, 1e-12);
}

TEST(SensorLayouts, HiResIs27x12CoveringTheSame60x30Base) {
  const SensorLayout layout = make_pad_layout(PadKind::hi_res, 0, "p");
  EXPECT_EQ(layout.rows, 27);
  EXPECT_EQ(layout.cols, 12);
  ASSERT_EQ(layout.sensel_xy.size(), 324u);
  EXPECT_NEAR(layout.pitch_row * layout.rows, 0.060, 1e-12);
  EXPECT_NEAR(layout.pitch_col * layout.cols, 0.030, 1e-12);
  EXPECT_NEAR(layout.pitch_row, 0.00222, 1e-5);
  EXPECT_NEAR(layout.pitch_col, 0.0025, 1e-12);
  EXPECT_LT(centroid(layout).norm(), 1e-12);
  // The outermost sensel centres sit half a pitch inside the 60 x 30 mm base.
  EXPECT_NEAR(layout.sensel_xy.back().x(), 0.030 - 0.5 * layout.pitch_row, 1e-12);
  EXPECT_NEAR(layout.sensel_xy.back().y(), 0.015 - 0.5 * layout.pitch_col, 1e-12);
}

TEST(SensorLayouts, ParsesPadKinds) {
  PadKind kind = PadKind::standard;
  EXPECT_TRUE(parse_pad_kind("hi-res", kind));
  EXPECT_EQ(kind, PadKind::hi_res);
  EXPECT_TRUE(parse_pad_kind("standard", kind));
  EXPECT_EQ(kind, PadKind::standard);
  EXPECT_FALSE(parse_pad_kind("hires", kind));
  EXPECT_FALSE(parse_pad_kind("", kind));
  EXPECT_STREQ(to_string(PadKind::hi_res), "hi-res");
  EXPECT_STREQ(to_string(PadKind::standard), "standard");
}

TEST(SignalCurve, IsNonMonotonicWithPeakAt80Percent) {
  const SignalCurve curve = default_signal_curve();
  ASSERT_EQ(curve.compression.size(), curve.signal.size());
  ASSERT_GE(curve.compression.size(), 20u);
  for (std::size_t i = 1; i < curve.compression.size(); ++i)
    EXPECT_GT(curve.compression[i], curve.compression[i - 1]);
  double best_c = -1.0;
  double best_e = -1.0;
  for (int k = 0; k <= 10000; ++k) {
    const double c = k / 10000.0;
    const double e = signal_at(curve, c);
    if (e > best_e) {
      best_e = e;
      best_c = c;
    }
  }
  EXPECT_NEAR(best_c, 0.8, 1e-3);
  EXPECT_NEAR(best_e, 0.8, 1e-9);
  EXPECT_NEAR(signal_at(curve, 1.0), 0.55, 0.02);
  EXPECT_LT(signal_at(curve, 0.9), signal_at(curve, 0.8));
  EXPECT_GT(signal_at(curve, 0.9), signal_at(curve, 1.0));
}

TEST(SignalCurve, RisingPartIsTheCompressionSoEq31InvertsIt) {
  const SignalCurve curve = default_signal_curve();
  for (int k = 0; k <= 800; ++k) {
    const double c = k / 1000.0;
    EXPECT_NEAR(signal_at(curve, c), c, 1e-12) << "c = " << c;
  }
  EXPECT_DOUBLE_EQ(signal_at(curve, -0.5), 0.0);                 // clamped below
  EXPECT_DOUBLE_EQ(signal_at(curve, 2.0), curve.signal.back());  // clamped above
  EXPECT_DOUBLE_EQ(signal_at(SignalCurve{}, 0.5), 0.0);          // empty curve
}

TEST(SignalCurve, InterpolatesLinearlyBetweenSamples) {
  const SignalCurve curve{{0.0, 0.5, 1.0}, {0.0, 1.0, 0.0}};
  EXPECT_DOUBLE_EQ(signal_at(curve, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(signal_at(curve, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(signal_at(curve, 0.75), 0.5);
}

}  // namespace
}  // namespace haptoscope::sensor
