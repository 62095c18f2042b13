// Contact normals and patch borders per Tactile Image (contact_normals.hpp): borders of hand-made
// sensel patches, the fusion in the ContactMap, and the normals of a recorded cube session against
// the cube's face normals.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "core/mapping/contact_map.hpp"
#include "core/mapping/contact_normals.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/session_store.hpp"

namespace fs = std::filesystem;

namespace haptoscope::mapping {
namespace {

using geometry::Vec3;

session::SensorLayout pad_12x6() {
  session::SensorLayout l;
  l.rows = 12;
  l.cols = 6;
  l.pitch_row = l.pitch_col = 0.005;
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c < l.cols; ++c) l.sensel_xy.emplace_back(0.005 * r, 0.005 * c);
  return l;
}

// Contact sensels of rows [r0, r1) x cols [c0, c1) on the plane z = z0 + sx x + sy y (pad frame).
std::vector<sensor::ContactPoint> plane_patch(const session::SensorLayout& l, int r0, int r1, int c0, int c1,
                                              double sx, double sy) {
  std::vector<sensor::ContactPoint> out;
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c) {
      const int j = r * l.cols + c;
      const Eigen::Vector2d xy = l.sensel_xy[static_cast<std::size_t>(j)];
      out.push_back({j, Vec3(xy.x(), xy.y(), 0.002 + sx * xy.x() + sy * xy.y())});
    }
  return out;
}

TEST(ContactNormals, PatchBorderIsEverySenselWithAMissingGridNeighbour) {
  const session::SensorLayout l = pad_12x6();
  const auto patch = plane_patch(l, 2, 7, 1, 5, 0.1, 0.0);  // 5 x 4 sensels
  const std::vector<std::uint8_t> border = patch_border(patch, l);
  ASSERT_EQ(border.size(), patch.size());
  int interior = 0;
  for (std::size_t i = 0; i < patch.size(); ++i) {
    const int r = patch[i].sensel / l.cols, c = patch[i].sensel % l.cols;
    const bool on_border = r == 2 || r == 6 || c == 1 || c == 4;
    EXPECT_EQ(border[i], on_border ? 1 : 0) << "sensel " << patch[i].sensel;
    interior += on_border ? 0 : 1;
  }
  EXPECT_EQ(interior, 3 * 2);
  // The whole pad in contact: only the pad's own edge rows and columns are border (outside the pad).
  const auto full = plane_patch(l, 0, 12, 0, 6, 0.0, 0.0);
  const std::vector<std::uint8_t> fb = patch_border(full, l);
  int full_interior = 0;
  for (std::uint8_t b : fb) full_interior += b == 0 ? 1 : 0;
  EXPECT_EQ(full_interior, 10 * 4);
  // One row of sensels: every sensel is border.
  for (std::uint8_t b : patch_border(plane_patch(l, 4, 5, 0, 6, 0.0, 0.0), l)) EXPECT_EQ(b, 1);
}

TEST(ContactMap, FusesNormalsAndKeepsABorderOnlyWhenEveryTouchSawABorder) {
  ContactMap map(0.005);
  const geometry::Cloud a = {{0.001, 0.001, 0.001}, {0.021, 0.001, 0.001}};
  map.add(a, 0, {Vec3(0, 0, 1), Vec3(1, 0, 0)}, {1, 1});
  const geometry::Cloud b = {{0.002, 0.002, 0.002}};  // same voxel as a[0]
  map.add(b, 1, {Vec3(0, 1, 0)}, {0});
  ASSERT_EQ(map.size(), 2u);
  const auto normals = map.normals();
  EXPECT_NEAR((normals[0] - Vec3(0, 1, 1).normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((normals[1] - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(map.boundary()[0], 0);  // interior in step 1
  EXPECT_EQ(map.boundary()[1], 1);
  map.add({{0.041, 0.0, 0.0}}, 2);  // without normals: no normal, border
  EXPECT_EQ(map.normals()[2], Vec3::Zero());
  EXPECT_EQ(map.boundary()[2], 1);
  EXPECT_THROW(map.add(a, 3, {Vec3(0, 0, 1)}, {0, 0}), std::invalid_argument);
}

constexpr double kHalf = 0.04;  // 8 cm cube

TEST(ContactNormals, RecordedCubeNormalsMatchTheFaceNormals) {
  const fs::path dir = fs::temp_directory_path() / ("haptoscope_normals_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string mesh = (dir / "cube.obj").string();
  {
    std::ofstream obj(mesh);
    for (int i = 0; i < 8; ++i)
      obj << "v " << ((i & 1) ? kHalf : -kHalf) << " " << ((i & 2) ? kHalf : -kHalf) << " "
          << ((i & 4) ? kHalf : -kHalf) << "\n";
    obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  recording::RecordOptions o;
  o.mesh_path = mesh;
  o.preset = "ground";
  o.strategy = recording::Strategy::random_grasps;
  o.steps = 4;
  o.seed = 7;
  o.out_path = (dir / "ground.hsession").string();
  ASSERT_TRUE(recording::record_session(o).ok());
  auto s = session::read_session(o.out_path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  MappingParams p;
  p.voxel_leaf = 0.005;
  const std::vector<StepMaps> maps = map_session(*s, p);
  fs::remove_all(dir);
  const StepMaps& last = maps.back();
  ASSERT_EQ(last.cumulative_normals.size(), last.cumulative_cloud.size());
  ASSERT_EQ(last.cumulative_boundary.size(), last.cumulative_cloud.size());
  const geometry::Pose T_object_world = s->ground_truth.T_world_object.back().inverse();
  std::vector<double> angles;
  int outward = 0, interior = 0;
  for (std::size_t i = 0; i < last.cumulative_cloud.size(); ++i) {
    const Vec3 q = T_object_world * last.cumulative_cloud[i];
    const Vec3 a = q.cwiseAbs();
    int axis = 0;
    a.maxCoeff(&axis);
    Vec3 sorted = a;
    std::sort(sorted.data(), sorted.data() + 3);
    if (sorted[2] - sorted[1] < 0.01) continue;  // within 1 cm of an edge: no single face normal
    Vec3 face = Vec3::Zero();
    face[axis] = q[axis] > 0 ? 1.0 : -1.0;
    const Vec3 n = T_object_world.linear() * last.cumulative_normals[i];
    ASSERT_NEAR(n.norm(), 1.0, 1e-9);
    outward += n.dot(face) > 0 ? 1 : 0;
    angles.push_back(std::acos(std::clamp(n.dot(face), -1.0, 1.0)));
    interior += last.cumulative_boundary[i] == 0 ? 1 : 0;
  }
  ASSERT_GT(angles.size(), 20u);
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  EXPECT_LT(angles[angles.size() / 2], 10.0 * std::numbers::pi / 180.0) << "median angle to the face normal";
  EXPECT_EQ(outward, static_cast<int>(angles.size())) << "every normal faces out of the cube";
  EXPECT_GT(interior, 0) << "no interior sensel: the border mask would hide every point";
}

}  // namespace
}  // namespace haptoscope::mapping
