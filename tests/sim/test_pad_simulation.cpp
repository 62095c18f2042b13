// Pad simulation (compressions along the pad normal, noise, curve) checked against analytic contacts.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "core/sensor/sensor_layouts.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/sim/grasp.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "tests/sim/test_pad_helpers.hpp"

namespace haptoscope::sim {
namespace {

constexpr double kFoam = 0.004;

const sensor::SensorLayout& standard_pad() {
  static const sensor::SensorLayout layout = sensor::make_pad_layout(sensor::PadKind::standard, 0, "p");
  return layout;
}
const sensor::SensorLayout& hires_pad() {
  static const sensor::SensorLayout layout = sensor::make_pad_layout(sensor::PadKind::hi_res, 0, "p");
  return layout;
}

// A big floor (z = 0, facing up) and a pad looking down at it from a random-ish world pose.
struct Floor {
  geometry::Pose T_world_floor = geometry::pose_from_xyz_rpy(0.3, -0.1, 0.5, 0.4, -0.7, 1.1);
  // The plane's diagonal edge is kept off the sensel grid (rays exactly through a shared edge may miss).
  RayCaster caster{test::transform(
      test::make_plane(Eigen::Vector3d(0.0123, -0.0071, 0.0), Eigen::Vector3d::UnitZ(), 1.0), T_world_floor)};
  [[nodiscard]] geometry::Pose pad_at_height(double h) const {
    return T_world_floor * test::pad_facing_down(h);
  }
};

TEST(PadSimulation, FlatPlaneAtKnownDepthGivesThatHeightNoiseless) {
  const Floor floor;
  for (const sensor::SensorLayout* layout : {&standard_pad(), &hires_pad()}) {
    for (double depth : {0.0008, 0.002, 0.003}) {  // compression 0.2 .. 0.75: the rising part
      const double h = kFoam - depth;
      const geometry::Pose T = floor.pad_at_height(h);
      for (double c : pad_compressions(*layout, T, floor.caster)) EXPECT_NEAR(c, depth / kFoam, 1e-9);
      Rng rng(1);
      const sensor::TactileImage image = simulate_pad(*layout, T, floor.caster, SenselNoise{}, rng);
      EXPECT_EQ(image.T_world_sensor.matrix(), T.matrix());
      const auto points = sensor::contact_points_local(image, *layout, sensor::SensorModelParams{});
      ASSERT_EQ(points.size(), layout->sensel_xy.size()) << "depth " << depth;
      for (const auto& p : points) EXPECT_NEAR(p.p_sensor.z(), h, 1e-6);
      // In the world the points lie on the floor.
      for (const Eigen::Vector3d& w :
           sensor::contact_points_world(image, *layout, sensor::SensorModelParams{}))
        EXPECT_NEAR((floor.T_world_floor.inverse() * w).z(), 0.0, 1e-6);
    }
  }
}

TEST(PadSimulation, FlatPlaneWithNoiseIsUnbiasedWithinThreeSigmaOverRootN) {
  const Floor floor;
  const double h = 0.002;
  SenselNoise noise;
  noise.sigma_x = 0.001;
  noise.sigma_y = 0.001;
  noise.sigma_z = 0.0003;  // keeps the heights inside (0.2, 0.9) z_max: no threshold or peak clipping
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng(derive_seed(7, 1, seed));
    const sensor::TactileImage image =
        simulate_pad(hires_pad(), floor.pad_at_height(h), floor.caster, noise, rng);
    for (const auto& p : sensor::contact_points_local(image, hires_pad(), sensor::SensorModelParams{})) {
      sum += p.p_sensor.z() - h;
      sum_sq += (p.p_sensor.z() - h) * (p.p_sensor.z() - h);
      ++n;
    }
  }
  ASSERT_EQ(n, 3240);
  const double mean = sum / n;
  EXPECT_LT(std::abs(mean), 3.0 * noise.sigma_z / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), noise.sigma_z, 0.05 * noise.sigma_z);
}

TEST(PadSimulation, BaseInsideTheObjectIsFullCompressionReadPastThePeak) {
  const Floor floor;
  const geometry::Pose T = floor.pad_at_height(-0.001);  // base 1 mm below the surface
  for (double c : pad_compressions(standard_pad(), T, floor.caster)) EXPECT_EQ(c, 1.0);
  Rng rng(2);
  const sensor::TactileImage image = simulate_pad(standard_pad(), T, floor.caster, SenselNoise{}, rng);
  for (float e : image.signals) EXPECT_NEAR(e, 0.55, 1e-6);  // Fig. 3.4: the signal falls past 80 %
  // Out of reach: nothing.
  for (double c : pad_compressions(standard_pad(), floor.pad_at_height(0.0041), floor.caster))
    EXPECT_EQ(c, 0.0);
}

TEST(PadSimulation, TiltedPlaneIsRecoveredByEq31) {
  // The plane in the pad frame: height h(y) = 2.2 mm + 0.08 y over the pad (1.2 .. 3.2 mm at the sensels),
  // object on the far side (its outward normal faces the pad).
  const double slope = 0.08;
  const Eigen::Vector3d n_plane = Eigen::Vector3d(0.0, slope, -1.0).normalized();
  const Mesh plane_pad = test::make_plane(Eigen::Vector3d(0.0, 0.0, 0.0022), n_plane, 0.2);
  const geometry::Pose T_world_pad = geometry::pose_from_xyz_rpy(-0.2, 0.4, 0.1, 1.0, 0.3, -2.0);
  const RayCaster caster(test::transform(plane_pad, T_world_pad));
  Rng rng(3);
  const sensor::TactileImage image = simulate_pad(hires_pad(), T_world_pad, caster, SenselNoise{}, rng);
  const auto points = sensor::contact_points_local(image, hires_pad(), sensor::SensorModelParams{});
  ASSERT_EQ(points.size(), hires_pad().sensel_xy.size());
  for (const auto& p : points) {
    const double expected = 0.0022 + slope * p.p_sensor.y();
    ASSERT_GT(expected, 0.2 * kFoam);  // compression < 0.8
    EXPECT_NEAR(p.p_sensor.z(), expected, 1e-6);
  }
}

TEST(PadSimulation, SpherePressedByDepthGivesTheCircularContactPatch) {
  const double R = 0.05;
  const RayCaster sphere(make_icosphere(R, 5));
  for (const sensor::SensorLayout* layout : {&standard_pad(), &hires_pad()}) {
    for (double d : {0.001, 0.002, 0.003}) {
      // Foam top at R - d: the sphere's top is pressed d into the foam at the pad centre.
      const double base = R - d + kFoam;
      const std::vector<double> c = pad_compressions(*layout, test::pad_facing_down(base), sphere);
      const double rho2 = R * R - (R - d) * (R - d);  // analytic patch radius^2
      const double pitch = std::max(layout->pitch_row, layout->pitch_col);
      int contacts = 0;
      for (std::size_t j = 0; j < c.size(); ++j) {
        const double r = layout->sensel_xy[j].norm();
        const bool contact = c[j] > 0.0;
        contacts += contact ? 1 : 0;
        if (r < std::sqrt(rho2) - pitch) {
          EXPECT_TRUE(contact) << "r = " << r;
        }
        if (r > std::sqrt(rho2) + pitch) {
          EXPECT_FALSE(contact) << "r = " << r;
        }
        if (contact) {
          const double height = base - std::sqrt(R * R - r * r);  // surface height above the foam base
          EXPECT_NEAR(c[j], 1.0 - height / kFoam, 0.02);          // icosphere facets: < 0.1 mm
        }
      }
      // Counts match the analytic area pi rho^2 / cell within a quarter of the one-pitch perimeter band.
      const double cell = layout->pitch_row * layout->pitch_col;
      const double expected = std::numbers::pi * rho2 / cell;
      const double band = 2.0 * std::numbers::pi * std::sqrt(rho2) * pitch / cell;
      EXPECT_NEAR(contacts, expected, 0.25 * band + 2.0) << "d = " << d;
      EXPECT_GT(contacts, 0);
    }
  }
}

TEST(PadSimulation, SameSeedGivesBitIdenticalImages) {
  const RayCaster sphere(make_icosphere(0.05, 4));
  SenselNoise noise;
  noise.sigma_x = noise.sigma_y = 0.001;
  noise.sigma_z = 0.0008;
  noise.signal_sigma = 0.005;
  const geometry::Pose T = test::pad_facing_down(0.05 + 0.002);
  Rng a(42);
  Rng b(42);
  Rng c(43);
  const auto ia = simulate_pad(hires_pad(), T, sphere, noise, a);
  const auto ib = simulate_pad(hires_pad(), T, sphere, noise, b);
  const auto ic = simulate_pad(hires_pad(), T, sphere, noise, c);
  ASSERT_EQ(ia.signals.size(), ib.signals.size());
  EXPECT_EQ(std::memcmp(ia.signals.data(), ib.signals.data(), ia.signals.size() * sizeof(float)), 0);
  EXPECT_NE(std::memcmp(ia.signals.data(), ic.signals.data(), ia.signals.size() * sizeof(float)), 0);
}

TEST(PadSimulation, GainsScaleTheRawSignal) {
  const Floor floor;
  sensor::SensorLayout layout = standard_pad();
  layout.gain[3] = 1.5;
  Rng rng(4);
  const auto image = simulate_pad(layout, floor.pad_at_height(0.002), floor.caster, SenselNoise{}, rng);
  EXPECT_NEAR(image.signals[3], 0.75, 1e-6);
  EXPECT_NEAR(image.signals[2], 0.5, 1e-6);
  EXPECT_NEAR(sensor::calibrated_signal(layout, image, 3), 0.5, 1e-6);
}

TEST(SenselFreeRays, StopAtTheBaseOfContactsAndCrossTheFoamOtherwise) {
  const double slope = 0.2;  // contact on one side of the pad only
  const Mesh plane =
      test::make_plane(Eigen::Vector3d(0.0, 0.0, 0.003), Eigen::Vector3d(0, slope, -1).normalized(), 0.2);
  const geometry::Pose T = geometry::pose_from_xyz_rpy(0.1, 0.2, 0.3, 0.2, 0.1, 0.0);
  const RayCaster caster(test::transform(plane, T));
  const std::vector<double> c = pad_compressions(standard_pad(), T, caster);
  std::vector<Eigen::Vector3f> origins = {Eigen::Vector3f::Zero()};  // appended to, not cleared
  std::vector<Eigen::Vector3f> ends = {Eigen::Vector3f::Zero()};
  sensel_free_rays(standard_pad(), T, c, 0.05, origins, ends);
  ASSERT_EQ(origins.size(), 73u);
  ASSERT_EQ(ends.size(), 73u);
  int in_contact = 0;
  for (std::size_t j = 0; j < c.size(); ++j) {
    const Eigen::Vector3d o = T.inverse() * origins[j + 1].cast<double>();
    const Eigen::Vector3d e = T.inverse() * ends[j + 1].cast<double>();
    const Eigen::Vector2d& xy = standard_pad().sensel_xy[j];
    EXPECT_LT((o - Eigen::Vector3d(xy.x(), xy.y(), -0.05)).norm(), 1e-6);
    const double end_z = c[j] > 0.0 ? 0.0 : kFoam;
    EXPECT_LT((e - Eigen::Vector3d(xy.x(), xy.y(), end_z)).norm(), 1e-6);
    in_contact += c[j] > 0.0 ? 1 : 0;
  }
  EXPECT_GT(in_contact, 0);
  EXPECT_LT(in_contact, 72);
}

}  // namespace
}  // namespace haptoscope::sim
