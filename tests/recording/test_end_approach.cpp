// The edge follower's end approach (EdgeFollowingParams::end_approach, docs/parts.md "Session 9"): on a
// cylinder, whose side shows only contact peripheries, the follower with the periphery test on goes to
// the end faces and sees the rims; without the end approach it slides on the side. Measured on the
// recorded session against the analytic rims (true sensor poses, the replay's periphery test).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/mapping/session_edges.hpp"
#include "core/recording/recorder.hpp"
#include "core/sensor/edge_periphery.hpp"
#include "core/session/session_store.hpp"

namespace fs = std::filesystem;
using namespace haptoscope;

namespace {

constexpr double kRadius = 0.03, kHalfHeight = 0.05;  // cylinder r = 3 cm, h = 10 cm, axis z
constexpr int kFacets = 72;

void write_cylinder(const std::string& path) {
  std::ofstream obj(path);
  for (int i = 0; i < kFacets; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kFacets;
    obj << "v " << kRadius * std::cos(a) << " " << kRadius * std::sin(a) << " " << -kHalfHeight << "\n";
    obj << "v " << kRadius * std::cos(a) << " " << kRadius * std::sin(a) << " " << kHalfHeight << "\n";
  }
  obj << "v 0 0 " << -kHalfHeight << "\nv 0 0 " << kHalfHeight << "\n";
  const int bottom = 2 * kFacets + 1, top = bottom + 1;
  for (int i = 0; i < kFacets; ++i) {
    const int j = (i + 1) % kFacets;
    const int b0 = 2 * i + 1, t0 = 2 * i + 2, b1 = 2 * j + 1, t1 = 2 * j + 2;
    obj << "f " << b0 << " " << b1 << " " << t1 << " " << t0 << "\n";
    obj << "f " << bottom << " " << b1 << " " << b0 << "\n";
    obj << "f " << top << " " << t0 << " " << t1 << "\n";
  }
}

struct Observed {
  int end_approaches = 0;
  int end_face_presses = 0;  // steps whose true pad normal is within 30 deg of the axis
  double rim_share = 0.0;    // share of the two rims' length within 5 mm of a kept edge point
};

class EndApproachTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_end_approach_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    mesh_ = (dir_ / "cylinder.obj").string();
    write_cylinder(mesh_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Observed record(bool end_approach, std::uint64_t seed) {
    recording::RecordOptions o;
    o.mesh_path = mesh_;
    o.preset = "ground";
    o.strategy = recording::Strategy::edge_following;
    o.steps = 20;
    o.seed = seed;
    o.T_world_object = geometry::pose_from_xyz_rpy(0.01, -0.02, 0.015, 0.3, 0.2, 0.1);
    o.edge_max_rise = 0.05;
    o.end_approach = end_approach;
    o.out_path = (dir_ / (std::string(end_approach ? "on" : "off") + std::to_string(seed))).string();
    auto summary = recording::record_session(o);
    EXPECT_TRUE(summary.ok()) << (summary.ok() ? "" : summary.error().message);
    auto s = session::read_session(o.out_path);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    Observed out;
    if (!s.ok()) return out;
    EXPECT_EQ(session::recording_param(s->metadata, "end_approach"), end_approach ? 1.0 : 0.0);
    const geometry::Pose T = *o.T_world_object;
    const Eigen::Vector3d axis = T.linear().col(2);
    std::vector<mapping::Segment> rims;
    for (const double z : {-kHalfHeight, kHalfHeight})
      for (int i = 0; i < kFacets; ++i) {
        const double a0 = 2.0 * std::numbers::pi * i / kFacets,
                     a1 = 2.0 * std::numbers::pi * (i + 1) / kFacets;
        rims.push_back({T * Eigen::Vector3d(kRadius * std::cos(a0), kRadius * std::sin(a0), z),
                        T * Eigen::Vector3d(kRadius * std::cos(a1), kRadius * std::sin(a1), z)});
      }
    geometry::Cloud edge_points;
    sensor::EdgeDetectionParams detection;
    sensor::SensorModelParams model;
    for (std::size_t k = 0; k < s->steps.size(); ++k) {
      const session::Step& step = s->steps[k];
      out.end_approaches += step.action.rfind("end-approach", 0) == 0 ? 1 : 0;
      for (const sensor::TactileImage& image : step.images) {
        const geometry::Pose sensor_true = session::true_sensor_pose(*s, k, image);
        if (std::abs(sensor_true.linear().col(2).dot(axis)) > std::cos(std::numbers::pi / 6.0))
          ++out.end_face_presses;
        sensor::TactileImage truth = image;  // the analytic comparison uses the true sensor pose
        truth.T_world_sensor = sensor_true;
        const auto edges = sensor::detect_edges_without_peripheries(truth, s->sensors[0], detection, 0.05);
        for (const auto& e : sensor::edges_to_world(edges, truth, s->sensors[0], model))
          edge_points.insert(edge_points.end(), e.points.begin(), e.points.end());
      }
    }
    out.rim_share = mapping::covered_length_share(rims, edge_points, 0.005);
    return out;
  }

  fs::path dir_;
  std::string mesh_;
};

TEST_F(EndApproachTest, ACylindersRimsAreReachedFromItsSide) {
  int on_presses = 0, off_presses = 0;
  double on_share = 0.0, off_share = 0.0;
  for (const std::uint64_t seed : {5u, 6u}) {
    const Observed on = record(true, seed), off = record(false, seed);
    EXPECT_GT(on.end_approaches, 0) << "seed " << seed;
    EXPECT_EQ(off.end_approaches, 0) << "seed " << seed;
    on_presses += on.end_face_presses;
    off_presses += off.end_face_presses;
    on_share += on.rim_share;
    off_share += off.rim_share;
    std::printf(
        "seed %llu: end approaches %d; presses on an end face %d / %d; rims covered %.1f %% / %.1f %%\n",
        static_cast<unsigned long long>(seed), on.end_approaches, on.end_face_presses, off.end_face_presses,
        100.0 * on.rim_share, 100.0 * off.rim_share);
  }
  EXPECT_GT(on_presses, off_presses);
  EXPECT_GT(on_share, off_share);
}

}  // namespace
