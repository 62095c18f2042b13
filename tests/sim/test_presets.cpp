// Scenario presets (METHOD.md §10): values, name lookup, EEF error / object motion statistics, gains.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/sim/scenario_presets.hpp"

namespace haptoscope::sim {
namespace {

constexpr double kMm = 0.001;

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d stddev = Eigen::Vector3d::Zero();
};

Moments moments(const std::vector<Eigen::Vector3d>& xs) {
  Moments m;
  for (const Eigen::Vector3d& x : xs) m.mean += x;
  m.mean /= static_cast<double>(xs.size());
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : xs) var += (x - m.mean).cwiseAbs2();
  m.stddev = (var / static_cast<double>(xs.size() - 1)).cwiseSqrt();
  return m;
}

TEST(ScenarioPresets, MatchTheMethodTable) {
  const ScenarioPreset ground = preset_by_name("ground").value();
  EXPECT_FALSE(ground.single_contact_pad);
  EXPECT_DOUBLE_EQ(ground.sensel_noise.sigma_x, 1.0 * kMm);
  EXPECT_DOUBLE_EQ(ground.sensel_noise.sigma_y, 1.0 * kMm);
  EXPECT_DOUBLE_EQ(ground.sensel_noise.sigma_z, 0.8 * kMm);
  EXPECT_DOUBLE_EQ(ground.eef_sigma, 2.0 * kMm);
  EXPECT_FALSE(ground.movable);
  EXPECT_FALSE(ground.corroded);
  EXPECT_EQ(ground.default_pad, sensor::PadKind::standard);

  const ScenarioPreset underwater = preset_by_name("underwater").value();
  EXPECT_TRUE(underwater.single_contact_pad);
  EXPECT_DOUBLE_EQ(underwater.sensel_noise.sigma_z, 0.8 * kMm);
  EXPECT_DOUBLE_EQ(underwater.eef_sigma, 10.0 * kMm);

  const ScenarioPreset deep = preset_by_name("deep-sea").value();
  EXPECT_TRUE(deep.single_contact_pad);
  EXPECT_DOUBLE_EQ(deep.sensel_noise.sigma_x, 2.0 * kMm);
  EXPECT_DOUBLE_EQ(deep.sensel_noise.sigma_y, 2.0 * kMm);
  EXPECT_DOUBLE_EQ(deep.sensel_noise.sigma_z, 2.0 * kMm);
  EXPECT_DOUBLE_EQ(deep.eef_sigma, 10.0 * kMm);

  const ScenarioPreset movable = preset_by_name("movable").value();
  EXPECT_TRUE(movable.movable);
  EXPECT_FALSE(movable.single_contact_pad);
  EXPECT_EQ(movable.default_pad, sensor::PadKind::hi_res);
  EXPECT_DOUBLE_EQ(movable.motion_sigma_t, 10.0 * kMm);
  EXPECT_NEAR(movable.motion_sigma_r, 5.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(movable.sensel_noise.sigma_z, 0.8 * kMm);

  const ScenarioPreset corroded = preset_by_name("corroded").value();
  EXPECT_TRUE(corroded.corroded);
  EXPECT_FALSE(corroded.single_contact_pad);
  EXPECT_DOUBLE_EQ(corroded.eef_sigma, 10.0 * kMm);
  EXPECT_DOUBLE_EQ(corroded.sensel_noise.sigma_x, 1.0 * kMm);

  EXPECT_EQ(kSingleContactPadId, 5);  // middle finger (2), distal link (1)
}

TEST(ScenarioPresets, NamesRoundTripAndUnknownNamesListTheValidOnes) {
  ASSERT_EQ(preset_names().size(), 5u);
  for (const std::string& name : preset_names()) {
    const Result<ScenarioPreset> p = preset_by_name(name);
    ASSERT_TRUE(p.ok()) << name;
    EXPECT_EQ(p->name, name);
  }
  const Result<ScenarioPreset> bad = preset_by_name("Ground");
  ASSERT_FALSE(bad.ok());
  for (const std::string& name : preset_names())
    EXPECT_NE(bad.error().message.find(name), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("Ground"), std::string::npos);
}

class EefErrorStatistics : public ::testing::TestWithParam<std::string> {};

TEST_P(EefErrorStatistics, MatchThePresetSigma) {
  const ScenarioPreset preset = preset_by_name(GetParam()).value();
  Rng rng(derive_seed(11, 1, 0));
  std::vector<Eigen::Vector3d> t;
  for (int i = 0; i < 10000; ++i) {
    const geometry::Pose e = sample_eef_error(preset, rng);
    EXPECT_TRUE(e.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
    t.push_back(e.translation());
  }
  const Moments m = moments(t);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(m.stddev[axis], preset.eef_sigma, 0.05 * preset.eef_sigma) << "axis " << axis;
    EXPECT_LT(std::abs(m.mean[axis]), 4.0 * preset.eef_sigma / 100.0) << "axis " << axis;
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, EefErrorStatistics, ::testing::Values("ground", "underwater", "deep-sea"));

TEST(ObjectMotion, TranslationAndRotationStatisticsMatchTheSigmas) {
  const double sigma_t = 0.02;
  const double sigma_r = 5.0 * std::numbers::pi / 180.0;
  Rng rng(derive_seed(12, 2, 0));
  std::vector<Eigen::Vector3d> t;
  std::vector<Eigen::Vector3d> w;
  for (int i = 0; i < 10000; ++i) {
    const geometry::Pose m = sample_object_motion(sigma_t, sigma_r, rng);
    ASSERT_TRUE(geometry::is_valid_rigid(m.matrix()));
    t.push_back(m.translation());
    const Eigen::AngleAxisd aa(m.linear());
    w.push_back(aa.angle() * aa.axis());
  }
  const Moments mt = moments(t);
  const Moments mw = moments(w);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(mt.stddev[axis], sigma_t, 0.05 * sigma_t);
    EXPECT_LT(std::abs(mt.mean[axis]), 4.0 * sigma_t / 100.0);
    EXPECT_NEAR(mw.stddev[axis], sigma_r, 0.05 * sigma_r);
    EXPECT_LT(std::abs(mw.mean[axis]), 4.0 * sigma_r / 100.0);
  }
}

TEST(ObjectMotion, ZeroSigmasGiveTheIdentityAndSeedsRepeat) {
  Rng a(5);
  EXPECT_TRUE(sample_object_motion(0.0, 0.0, a).isApprox(geometry::Pose::Identity()));
  Rng b(99);
  Rng c(99);
  EXPECT_EQ(sample_object_motion(0.01, 0.1, b).matrix(), sample_object_motion(0.01, 0.1, c).matrix());
}

TEST(CalibrationGains, HaveTheRequestedSpreadAndStayPositive) {
  sensor::SensorLayout layout = sensor::make_pad_layout(sensor::PadKind::hi_res, 0, "p");
  std::vector<double> all;
  for (std::uint64_t s = 0; s < 40; ++s) {
    Rng rng(derive_seed(3, 4, s));
    draw_calibration_gains(layout, 0.10, rng);
    ASSERT_EQ(layout.gain.size(), layout.sensel_xy.size());
    all.insert(all.end(), layout.gain.begin(), layout.gain.end());
  }
  double mean = 0.0;
  for (double g : all) mean += g;
  mean /= static_cast<double>(all.size());
  double var = 0.0;
  for (double g : all) {
    EXPECT_GT(g, 0.0);
    var += (g - mean) * (g - mean);
  }
  const double stddev = std::sqrt(var / static_cast<double>(all.size() - 1));
  EXPECT_NEAR(mean, 1.0, 0.005);
  EXPECT_NEAR(stddev, 0.10, 0.005);
  Rng rng(1);
  draw_calibration_gains(layout, 0.0, rng);
  for (double g : layout.gain) EXPECT_EQ(g, 1.0);
}

}  // namespace
}  // namespace haptoscope::sim
