#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/sensor/sensor_layouts.hpp"
#include "core/sensor/sensor_model.hpp"

namespace haptoscope::sensor {
namespace {

TactileImage image_with_signals(const SensorLayout& layout, float value) {
  TactileImage image;
  image.sensor_id = layout.id;
  image.signals.assign(layout.sensel_xy.size(), value);
  return image;
}

TEST(SensorModel, CalibratedSignalDividesByTheGain) {
  SensorLayout layout = make_pad_layout(PadKind::standard, 0, "p");
  layout.gain[5] = 2.0;
  TactileImage image = image_with_signals(layout, 0.6f);
  EXPECT_NEAR(calibrated_signal(layout, image, 5), 0.3, 1e-7);
  EXPECT_NEAR(calibrated_signal(layout, image, 4), 0.6, 1e-7);
}

TEST(SensorModel, Eq31GivesTheContactHeightAboveTheFoamBase) {
  SensorLayout layout = make_pad_layout(PadKind::standard, 0, "p");
  TactileImage image = image_with_signals(layout, 0.0f);
  image.signals[0] = 0.5f;    // half compressed: 2 mm
  image.signals[7] = 0.75f;   // 1 mm
  image.signals[8] = 0.05f;   // below the 10 % threshold
  image.signals[9] = 0.099f;  // just below the 10 % threshold
  layout.gain[10] = 0.5;
  image.signals[10] = 0.2f;  // calibrated 0.4: 2.4 mm
  const std::vector<ContactPoint> points = contact_points_local(image, layout, SensorModelParams{});
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].sensel, 0);
  EXPECT_NEAR(points[0].p_sensor.z(), 0.002, 1e-9);
  EXPECT_EQ(points[0].p_sensor.head<2>(), layout.sensel_xy[0]);
  EXPECT_EQ(points[1].sensel, 7);
  EXPECT_NEAR(points[1].p_sensor.z(), 0.001, 1e-9);
  EXPECT_EQ(points[2].sensel, 10);
  EXPECT_NEAR(points[2].p_sensor.z(), 0.0024, 1e-9);
}

TEST(SensorModel, ContactThresholdIsTunable) {
  const SensorLayout layout = make_pad_layout(PadKind::standard, 0, "p");
  const TactileImage image = image_with_signals(layout, 0.3f);
  SensorModelParams params;
  EXPECT_EQ(contact_points_local(image, layout, params).size(), 72u);
  params.contact_threshold = 0.35;
  EXPECT_TRUE(contact_points_local(image, layout, params).empty());
}

TEST(SensorModel, Eq32NoiseHasTheRequestedMeanAndSpread) {
  const SensorLayout layout = make_pad_layout(PadKind::hi_res, 0, "p");
  const TactileImage image = image_with_signals(layout, 0.5f);  // z* = 2 mm everywhere
  SensorModelParams params;
  params.sigma_sensel = 0.0005;
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (unsigned long long seed = 1; seed <= 40; ++seed) {
    for (const ContactPoint& p : contact_points_local(image, layout, params, seed)) {
      const double dz = p.p_sensor.z() - 0.002;
      sum += dz;
      sum_sq += dz * dz;
      ++n;
    }
  }
  ASSERT_EQ(n, 40 * 324);
  const double mean = sum / n;
  const double stddev = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_LT(std::abs(mean), 3.0 * params.sigma_sensel / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(stddev, params.sigma_sensel, 0.05 * params.sigma_sensel);
}

TEST(SensorModel, NoiseIsDeterministicPerSeed) {
  const SensorLayout layout = make_pad_layout(PadKind::standard, 0, "p");
  const TactileImage image = image_with_signals(layout, 0.4f);
  SensorModelParams params;
  params.sigma_sensel = 0.001;
  const auto a = contact_points_local(image, layout, params, 7);
  const auto b = contact_points_local(image, layout, params, 7);
  const auto c = contact_points_local(image, layout, params, 8);
  ASSERT_EQ(a.size(), b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].p_sensor, b[i].p_sensor);
    differs = differs || a[i].p_sensor != c[i].p_sensor;
  }
  EXPECT_TRUE(differs);
}

TEST(SensorModel, Eq33MapsContactPointsThroughThePose) {
  const SensorLayout layout = make_pad_layout(PadKind::standard, 0, "p");
  TactileImage image = image_with_signals(layout, 0.0f);
  image.signals[13] = 0.25f;  // 3 mm above the base
  image.T_world_sensor = geometry::pose_from_xyz_rpy(0.1, -0.2, 0.3, 0.0, std::numbers::pi / 2, 0.0);
  const geometry::Cloud world = contact_points_world(image, layout, SensorModelParams{});
  ASSERT_EQ(world.size(), 1u);
  const Eigen::Vector3d local(layout.sensel_xy[13].x(), layout.sensel_xy[13].y(), 0.003);
  EXPECT_LT((world[0] - image.T_world_sensor * local).norm(), 1e-9);
  // Rotation of +90 deg about y: local z maps to world +x.
  EXPECT_NEAR(world[0].x(), 0.1 + 0.003, 1e-9);
}

}  // namespace
}  // namespace haptoscope::sensor
