// The chain recorder -> session -> sensor model -> fusion -> OctoMap -> free-space cloud on a small
// recorded session: no free-space point lies inside the true object, contacts lie on its surface.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/mapping/session_mapper.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/session_store.hpp"

namespace fs = std::filesystem;

namespace haptoscope::mapping {
namespace {

using geometry::Pose;
using geometry::Vec3;

constexpr double kHalf = 0.04;  // 8 cm cube

// Signed distance to the cube's surface in the object frame (negative inside).
double signed_distance(const Vec3& q) {
  const Vec3 d = q.cwiseAbs() - Vec3::Constant(kHalf);
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

class RecordedSession : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_map_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    mesh_ = (dir_ / "cube.obj").string();
    std::ofstream obj(mesh_);
    for (int i = 0; i < 8; ++i)
      obj << "v " << ((i & 1) ? kHalf : -kHalf) << " " << ((i & 2) ? kHalf : -kHalf) << " "
          << ((i & 4) ? kHalf : -kHalf) << "\n";
    obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  session::Session record(const std::string& preset, recording::Strategy strategy, int steps = 5) {
    recording::RecordOptions o;
    o.mesh_path = mesh_;
    o.preset = preset;
    o.strategy = strategy;
    o.steps = steps;
    o.seed = 5;
    o.out_path = (dir_ / (preset + ".hsession")).string();
    const auto summary = recording::record_session(o);
    EXPECT_TRUE(summary.ok()) << (summary.ok() ? "" : summary.error().message);
    auto s = session::read_session(o.out_path);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return s.ok() ? std::move(s).value() : session::Session{};
  }

  fs::path dir_;
  std::string mesh_;
};

// The same measurements in the true world frame: every step's believed poses and free space moved by
// T_world_eef_true * T_world_eef_believed^-1 (what session::true_sensor_pose does for the pads).
session::Session in_true_frame(session::Session s) {
  for (std::size_t t = 0; t < s.steps.size(); ++t) {
    session::Step& step = s.steps[t];
    const Pose C = s.ground_truth.T_world_eef[t] * step.T_world_eef.inverse();
    for (auto& image : step.images) image.T_world_sensor = session::true_sensor_pose(s, t, image);
    const Eigen::Isometry3f Cf = C.cast<float>();
    for (auto* v : {&step.free_space.points, &step.free_space.ray_origins, &step.free_space.ray_ends})
      for (Eigen::Vector3f& p : *v) p = Cf * p;
    step.T_world_eef = s.ground_truth.T_world_eef[t];
  }
  return s;
}

void expect_consistent(const session::Session& s, double free_tolerance, double contact_tolerance) {
  ASSERT_GE(s.steps.size(), 5u);
  ASSERT_TRUE(s.has_ground_truth);
  const std::vector<StepMaps> maps = map_session(s);
  ASSERT_EQ(maps.size(), s.steps.size());
  const StepMaps& last = maps.back();
  ASSERT_GT(last.cumulative_cloud.size(), 20u);
  // Only wholly free res_free cubes give a point: by the last step a few of the 4 cm cubes.
  ASSERT_GE(last.free_space_cloud.size(), 2u);
  const Pose T_object_world = s.ground_truth.T_world_object.back().inverse();  // static object

  std::vector<double> contact;
  for (const Vec3& p : last.cumulative_cloud)
    contact.push_back(std::abs(signed_distance(T_object_world * p)));
  std::nth_element(contact.begin(), contact.begin() + contact.size() / 2, contact.end());
  EXPECT_LT(contact[contact.size() / 2], contact_tolerance) << "contacts are not on the true surface";

  for (const StepMaps& m : maps) {
    int near_object = 0;
    for (const Vec3& p : m.free_space_cloud) {
      const double d = signed_distance(T_object_world * p);
      // A point stands for a wholly free res_free cube at its centre (Eq 5.3's d_thresh =
      // res_free / 2): the surface may cut into its free cells by at most free_tolerance.
      EXPECT_GT(d, 0.5 * MappingParams{}.res_free - free_tolerance)
          << "step " << m.step << ": free-space point " << p.transpose() << " within d_thresh of the surface";
      near_object += d < 0.05 ? 1 : 0;
    }
    if (m.step + 1 == static_cast<int>(maps.size())) {
      EXPECT_GT(near_object, 0) << "no free space near the object: the check would be vacuous";
    }
    EXPECT_TRUE(std::is_sorted(m.acquired_step.begin(), m.acquired_step.end()));
  }
}

TEST_F(RecordedSession, UnderwaterFreeSpaceInTheTrueFrameStaysOutsideTheObject) {
  const session::Session s = record("underwater", recording::Strategy::random_grasps);
  ASSERT_EQ(s.sensors.size(), 1u);
  ASSERT_FALSE(s.steps.front().free_space.ray_origins.empty());
  // In the true frame only the octree cells (half diagonal 8.7 mm) separate free space from the surface.
  expect_consistent(in_true_frame(s), 0.5 * std::sqrt(3.0) * 0.01 + 0.001, 0.003);
}

TEST_F(RecordedSession, GroundFreeSpaceInTheBelievedFrameStaysOutsideTheObject) {
  // The believed frame adds the 2 mm per-axis EEF error of each step (4 sigma over three axes).
  // Ground grasps sweep little free space per step (the distal pre-shape that touches most is kept):
  // 10 steps leave a few wholly free 4 cm cubes near the object.
  const session::Session s = record("ground", recording::Strategy::wuc, 10);
  expect_consistent(s, 0.5 * std::sqrt(3.0) * 0.01 + 4.0 * 0.002 * std::sqrt(3.0), 0.006);
}

TEST_F(RecordedSession, MappingIsDeterministicAndIncremental) {
  const session::Session s = record("underwater", recording::Strategy::random_grasps);
  const std::vector<StepMaps> a = map_session(s);
  const std::vector<StepMaps> b = map_session(s);
  const std::vector<StepMaps> first3 = map_session(s, {}, 2);
  ASSERT_EQ(first3.size(), 3u);
  for (std::size_t t = 0; t < a.size(); ++t) {
    EXPECT_EQ(a[t].cumulative_cloud, b[t].cumulative_cloud);
    EXPECT_EQ(a[t].acquired_step, b[t].acquired_step);
    EXPECT_EQ(a[t].free_space_cloud, b[t].free_space_cloud);
    if (t < 3) {
      EXPECT_EQ(a[t].free_space_cloud, first3[t].free_space_cloud);
    }
  }
}

}  // namespace
}  // namespace haptoscope::mapping
