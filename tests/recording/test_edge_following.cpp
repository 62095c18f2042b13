// Edge following (thesis §8.4-8.5) end to end on a cube: the cumulative edges built from the recorded
// Tactile Images cover the cube's 12 true edges (analytic), and recogniser requests steer the explorer
// and are recorded in the session.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/exploration/exploration_request.hpp"
#include "core/mapping/session_edges.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/session_store.hpp"

namespace fs = std::filesystem;
using namespace haptoscope;

namespace {

constexpr double kHalf = 0.05;  // 10 cm cube

class EdgeFollowingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_ef_" + std::to_string(::getpid()) + "_" +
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

  recording::RecordOptions options(const std::string& name, int steps, std::uint64_t seed) {
    recording::RecordOptions o;
    o.mesh_path = mesh_;
    o.preset = "ground";
    o.strategy = recording::Strategy::edge_following;
    o.steps = steps;
    o.seed = seed;
    o.T_world_object = geometry::pose_from_xyz_rpy(0.01, -0.02, 0.015, 0.3, 0.2, 0.1);
    o.out_path = (dir_ / name).string();
    return o;
  }
  session::Session record_and_read(const recording::RecordOptions& o) {
    auto summary = recording::record_session(o);
    EXPECT_TRUE(summary.ok()) << (summary.ok() ? "" : summary.error().message);
    auto s = session::read_session(o.out_path);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return s.ok() ? std::move(s).value() : session::Session{};
  }

  fs::path dir_;
  std::string mesh_;
};

geometry::Cloud all_edge_points(const mapping::CumulativeEdges& edges) {
  geometry::Cloud out;
  for (const auto& e : edges.edges()) out.insert(out.end(), e.points.begin(), e.points.end());
  return out;
}

TEST_F(EdgeFollowingTest, OneHiResSensorRecordsOneImagePerStep) {
  const session::Session s = record_and_read(options("one.hsession", 5, 3));
  ASSERT_EQ(s.steps.size(), 5u);
  EXPECT_EQ(s.metadata.strategy, "edge-following");
  EXPECT_EQ(s.metadata.sensor_kind, "hi-res");
  ASSERT_EQ(s.sensors.size(), 1u);
  EXPECT_EQ(s.sensors[0].rows, 27);
  EXPECT_EQ(s.sensors[0].cols, 12);
  for (const session::Step& step : s.steps) {
    ASSERT_EQ(step.images.size(), 1u);
    // The sensor link is the end effector: the recorded wrist pose is the sensor pose.
    EXPECT_TRUE(step.images[0].T_world_sensor.isApprox(step.T_world_eef));
    EXPECT_FALSE(step.free_space.ray_origins.empty());
  }
}

TEST_F(EdgeFollowingTest, CumulativeEdgesCoverTheCubesEdges) {
  const int steps = 60;
  const session::Session s = record_and_read(options("cube.hsession", steps, 1));
  ASSERT_EQ(static_cast<int>(s.steps.size()), steps);
  const auto truth =
      mapping::box_edges(Eigen::Vector3d::Constant(2 * kHalf), s.ground_truth.T_world_object[0]);
  ASSERT_EQ(truth.size(), 12u);
  // Edge points lie on the contact side of the edge (up to one hi-res pitch, 2.5 mm), under 2 mm EEF
  // error and 1 mm sensel noise per axis: 6 mm tolerance.
  const double tolerance = 0.006;
  const auto edges = mapping::cumulative_edges_of(s.steps, s.sensors);
  const double share = mapping::covered_length_share(truth, all_edge_points(edges), tolerance);
  int followed = 0, distinct_edges = 0;
  for (const session::Step& step : s.steps) followed += step.action.rfind("follow-edge", 0) == 0 ? 1 : 0;
  for (const auto& seg : truth) {
    if (mapping::covered_length_share({seg}, all_edge_points(edges), tolerance) > 0.2) ++distinct_edges;
  }
  std::printf(
      "[ coverage ] %d steps: %.1f %% of the 12 edges' length, %d edges > 20 %%, %d follow steps, %zu "
      "cumulative edges\n",
      steps, 100.0 * share, distinct_edges, followed, edges.edges().size());
  EXPECT_GE(share, 0.30);
  EXPECT_GE(distinct_edges, 4);
  EXPECT_GE(followed, steps / 2);
  // Most edge points are near a true edge (measured 71 %: the rest are contact-patch peripheries).
  const geometry::Cloud points = all_edge_points(edges);
  int near = 0;
  for (const auto& p : points) {
    double best = 1.0;
    for (const auto& seg : truth) {
      const Eigen::Vector3d d = seg.b - seg.a;
      const double t = std::clamp((p - seg.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (seg.a + t * d)).norm());
    }
    near += best <= tolerance ? 1 : 0;
  }
  ASSERT_FALSE(points.empty());
  std::printf("[ coverage ] %.1f %% of %zu edge points within 6 mm of a true edge\n",
              100.0 * near / points.size(), points.size());
  EXPECT_GE(static_cast<double>(near) / points.size(), 0.6);
}

TEST_F(EdgeFollowingTest, RequestsSteerTheExplorerAndAreRecorded) {
  auto o = options("requests.hsession", 8, 2);
  const Eigen::Vector3d far_point(0.0, 0.0, -0.2);  // below the cube, in the believed world frame
  std::vector<int> asked_at;
  o.request_source = [&](int step, const mapping::CumulativeEdges& edges,
                         const geometry::Cloud&) -> std::optional<exploration::ExplorationRequest> {
    if (step == 3) {
      asked_at.push_back(step);
      return exploration::ExplorationRequest{exploration::ExplorationRequest::Kind::go_to_point, -1,
                                             far_point};
    }
    if (step == 6 && !edges.edges().empty()) {
      asked_at.push_back(step);
      return exploration::ExplorationRequest{
          exploration::ExplorationRequest::Kind::explore_region, edges.edges().front().id, {}};
    }
    return std::nullopt;
  };
  const session::Session s = record_and_read(o);
  ASSERT_EQ(s.steps.size(), 8u);
  for (const session::Step& step : s.steps) {
    const auto request = exploration::parse_request(step.action);
    const bool asked = std::find(asked_at.begin(), asked_at.end(), step.index) != asked_at.end();
    EXPECT_EQ(request.has_value(), asked) << "step " << step.index << ": " << step.action;
  }
  const auto request = exploration::parse_request(s.steps[3].action);
  ASSERT_TRUE(request.has_value());
  EXPECT_EQ(request->kind, exploration::ExplorationRequest::Kind::go_to_point);
  EXPECT_LT((request->point - far_point).norm(), 1e-6);
  EXPECT_EQ(s.steps[3].action.rfind("go-to-point", 0), 0u) << s.steps[3].action;
  // Go to a point below the cube: the sensor approached from below, so it touched the cube's lower
  // half (true frame, ground truth), facing upwards.
  const geometry::Pose& pad = s.ground_truth.T_world_eef[3];
  EXPECT_LT(pad.translation().z(), s.ground_truth.T_world_object[3].translation().z());
  EXPECT_GT(pad.linear().col(2).z(), 0.3);
}

TEST_F(EdgeFollowingTest, MovablePresetIsRefused) {
  auto o = options("movable.hsession", 2, 1);
  o.preset = "movable";
  auto summary = recording::record_session(o);
  ASSERT_FALSE(summary.ok());
  EXPECT_NE(summary.error().message.find("movable"), std::string::npos) << summary.error().message;
}

}  // namespace
