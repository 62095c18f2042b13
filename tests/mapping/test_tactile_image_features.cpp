// Tactile-Image features in the mapping (thesis §9.1.2): a synthetic flat and a synthetic curved
// Tactile Image through SessionMapper give, at every interior sensel's PC_cum point, the FPFH computed
// directly on the same points (the sensel positions of Eq 3.1 / 3.3 worked out here) with the pad
// normal; the image's border sensels update nothing; a second observation keeps the running mean.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/features/fpfh.hpp"
#include "core/mapping/session_mapper.hpp"

namespace haptoscope::mapping {
namespace {

using geometry::Vec3;

constexpr double kPitch = 0.005;
constexpr double kFoam = 0.004;

session::SensorLayout pad_12x6() {
  session::SensorLayout l;
  l.rows = 12;
  l.cols = 6;
  l.pitch_row = l.pitch_col = kPitch;
  l.foam_thickness = kFoam;
  l.e_max = 1.0;
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c < l.cols; ++c) l.sensel_xy.emplace_back(kPitch * r, kPitch * c);
  return l;
}

// One step with one Tactile Image whose sensel j touches at height z(x_j, y_j) in the pad frame
// (Eq 3.1 inverted: e_j = e_max (1 - z_j / z_max)); z < 0 leaves the sensel out of contact.
session::Step image_step(int index, const session::SensorLayout& l, const geometry::Pose& T_world_sensor,
                         const std::function<double(double, double)>& z) {
  session::Step s;
  s.index = index;
  sensor::TactileImage img;
  img.sensor_id = l.id;
  img.T_world_sensor = T_world_sensor;
  for (const Eigen::Vector2d& xy : l.sensel_xy) {
    const double h = z(xy.x(), xy.y());
    img.signals.push_back(h < 0.0 ? 0.0f : static_cast<float>(l.e_max * (1.0 - h / kFoam)));
  }
  s.images.push_back(img);
  return s;
}

MappingParams tactile_params() {
  MappingParams p;
  p.voxel_leaf = 0.001;  // below the 5 mm pitch: one PC_cum point per sensel, in sensel order
  p.sigma_sensel = 0.0;
  p.tactile_image_features = true;
  p.feature_radius = 0.010;
  return p;
}

// The reference: the image's points in the world (as the sensor model gives them, computed here from
// the same heights), the pad normal (-z of the pad) at every point, FPFH on these points only.
std::vector<features::Fpfh> direct_fpfh(const session::SensorLayout& l, const geometry::Pose& T,
                                        const std::function<double(double, double)>& z,
                                        geometry::Cloud& points) {
  points.clear();
  for (const Eigen::Vector2d& xy : l.sensel_xy) {
    const double h = z(xy.x(), xy.y());
    if (h < 0.0) continue;
    const float e = static_cast<float>(1.0 - h / kFoam);
    points.push_back(T * Vec3(xy.x(), xy.y(), kFoam * (1.0 - static_cast<double>(e))));
  }
  const std::vector<Eigen::Vector3d> normals(points.size(), T.linear() * Vec3(0, 0, -1));
  return features::compute_fpfh(points, normals, 0.010);
}

bool all_zero(const features::Fpfh& f) {
  for (float v : f)
    if (v != 0.0f) return false;
  return true;
}

void expect_interior_matches_direct(const std::function<double(double, double)>& z, const char* what) {
  const session::SensorLayout l = pad_12x6();
  const geometry::Pose T = geometry::pose_from_xyz_rpy(0.10, -0.05, 0.20, 0.4, -0.7, 1.1);
  SessionMapper mapper({l}, tactile_params());
  const StepMaps m = mapper.add(image_step(0, l, T, z));
  geometry::Cloud points;
  const std::vector<features::Fpfh> direct = direct_fpfh(l, T, z, points);
  ASSERT_EQ(m.cumulative_cloud.size(), points.size()) << what;
  ASSERT_EQ(m.cumulative_features.size(), points.size()) << what;
  ASSERT_EQ(m.step_features.size(), points.size()) << what;
  int interior = 0, k = 0;
  for (int j = 0; j < l.rows * l.cols; ++j) {
    const int r = j / l.cols, c = j % l.cols;
    const Eigen::Vector2d& xy = l.sensel_xy[static_cast<std::size_t>(j)];
    if (z(xy.x(), xy.y()) < 0.0) continue;
    const auto i = static_cast<std::size_t>(k++);
    ASSERT_LT((m.cumulative_cloud[i] - points[i]).norm(), 1e-6) << what << " sensel " << j;
    const bool border = r == 0 || c == 0 || r == l.rows - 1 || c == l.cols - 1;
    if (border) {  // §9.1.1: excluded, although its FPFH on the image exists
      EXPECT_FALSE(all_zero(direct[i])) << what << " sensel " << j;
      EXPECT_TRUE(all_zero(m.cumulative_features[i])) << what << " border sensel " << j;
      EXPECT_TRUE(all_zero(m.step_features[i])) << what << " border sensel " << j;
      continue;
    }
    ++interior;
    EXPECT_FALSE(all_zero(direct[i]));
    for (int b = 0; b < features::kFpfhSize; ++b) {
      EXPECT_NEAR(m.cumulative_features[i][b], direct[i][b], 1e-3) << what << " sensel " << j << " bin " << b;
      EXPECT_EQ(m.step_features[i][b], m.cumulative_features[i][b]);
    }
  }
  EXPECT_GT(interior, 0) << what;
}

TEST(TactileImageFeatures, FlatImageMatchesTheFpfhOfItsOwnPointsWithThePadNormal) {
  expect_interior_matches_direct([](double, double) { return 0.002; }, "flat");
}

TEST(TactileImageFeatures, CurvedImageMatchesTheFpfhOfItsOwnPointsWithThePadNormal) {
  // A cylinder of radius 4 cm along the pad's rows: z = 1 mm + (y - 12.5 mm)^2 / (2 R).
  const auto z = [](double, double y) { return 0.001 + (y - 0.0125) * (y - 0.0125) / (2.0 * 0.04); };
  expect_interior_matches_direct(z, "curved");
  // A partial contact (rows 3..8 only): the features still come from the contact sensels alone.
  const auto patch = [&](double x, double y) {
    return x < 0.015 - 1e-9 || x > 0.040 + 1e-9 ? -1.0 : z(x, y);
  };
  expect_interior_matches_direct(patch, "curved patch");
}

TEST(TactileImageFeatures, FlatAndCurvedImagesHaveDifferentFeatures) {
  // The curvature reaches the features (the pad normal is the same at every sensel).
  const session::SensorLayout l = pad_12x6();
  geometry::Cloud pts;
  const auto flat = direct_fpfh(
      l, geometry::Pose::Identity(), [](double, double) { return 0.002; }, pts);
  const auto curved = direct_fpfh(
      l, geometry::Pose::Identity(),
      [](double, double y) { return 0.001 + (y - 0.0125) * (y - 0.0125) / 0.08; }, pts);
  const int j = 5 * 6 + 1;  // an interior sensel off the cylinder's axis
  EXPECT_GT(
      features::feature_distance(flat[static_cast<std::size_t>(j)], curved[static_cast<std::size_t>(j)]),
      1.0);
}

TEST(TactileImageFeatures, SecondObservationKeepsTheRunningMeanAndOffMeansNoFeatures) {
  const session::SensorLayout l = pad_12x6();
  const auto z = [](double, double y) { return 0.001 + (y - 0.0125) * (y - 0.0125) / (2.0 * 0.04); };
  const geometry::Pose T = geometry::pose_from_xyz_rpy(0.0, 0.0, 0.1, 0.0, 0.3, 0.0);
  SessionMapper mapper({l}, tactile_params());
  const StepMaps first = mapper.add(image_step(0, l, T, z));
  const StepMaps second = mapper.add(image_step(1, l, T, z));  // the same image again
  ASSERT_EQ(second.cumulative_cloud.size(), first.cumulative_cloud.size());
  for (std::size_t i = 0; i < first.cumulative_features.size(); ++i)
    for (int b = 0; b < features::kFpfhSize; ++b)
      EXPECT_NEAR(second.cumulative_features[i][b], first.cumulative_features[i][b], 1e-4);
  MappingParams off = tactile_params();
  off.tactile_image_features = false;
  SessionMapper plain({l}, off);
  const StepMaps m = plain.add(image_step(0, l, T, z));
  EXPECT_EQ(m.cumulative_cloud.size(), first.cumulative_cloud.size());
  EXPECT_TRUE(m.cumulative_features.empty());
  EXPECT_TRUE(m.step_features.empty());
}

}  // namespace
}  // namespace haptoscope::mapping
