// Edges on synthetic Tactile Images (METHOD.md §1, thesis §8.2): a step edge, a slanted step, a
// corner and a flat patch, against the analytic edge, end points and propagation directions.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "core/sensor/sensor_layouts.hpp"
#include "core/sensor/tactile_edges.hpp"

namespace haptoscope::sensor {
namespace {

// 27 rows x 12 cols; row r runs along pad x, col c along pad y.
SensorLayout hi_res() { return make_pad_layout(PadKind::hi_res, 0, "pad"); }

std::vector<double> image_where(const SensorLayout& l, double value, auto&& pressed) {
  std::vector<double> c(static_cast<std::size_t>(l.rows * l.cols), 0.0);
  for (int r = 0; r < l.rows; ++r)
    for (int col = 0; col < l.cols; ++col)
      if (pressed(r, col)) c[static_cast<std::size_t>(r * l.cols + col)] = value;
  return c;
}

const EdgeEndPoint2d* end_at(const TactileEdge2d& e, int sensel) {
  for (const EdgeEndPoint2d& p : e.end_points)
    if (p.sensel == sensel) return &p;
  return nullptr;
}

double angle_deg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

TEST(TactileEdges, StepEdgeIsTheLastPressedColumnWithEndsOnTheBorderPointingOut) {
  const SensorLayout l = hi_res();
  // Pad half over a face: columns 0..5 pressed 60 %, 6..11 past the object's edge.
  const auto edges = detect_edges(image_where(l, 0.6, [](int, int c) { return c <= 5; }), l);
  ASSERT_EQ(edges.size(), 1u);
  const TactileEdge2d& e = edges[0];
  std::set<int> expected;
  for (int r = 0; r < l.rows; ++r) expected.insert(r * l.cols + 5);
  EXPECT_EQ(std::set<int>(e.sensels.begin(), e.sensels.end()), expected);
  ASSERT_EQ(e.end_points.size(), 2u);
  const EdgeEndPoint2d* top = end_at(e, 0 * l.cols + 5);
  const EdgeEndPoint2d* bottom = end_at(e, 26 * l.cols + 5);
  ASSERT_NE(top, nullptr);
  ASSERT_NE(bottom, nullptr);
  EXPECT_TRUE(top->on_border);
  EXPECT_TRUE(bottom->on_border);
  // Row 0 is the -x end of the pad: the edge propagates beyond it along -x, and along +x at row 26.
  EXPECT_LT(angle_deg(top->direction, Eigen::Vector2d(-1, 0)), 1e-6);
  EXPECT_LT(angle_deg(bottom->direction, Eigen::Vector2d(1, 0)), 1e-6);
  EXPECT_NEAR(top->direction.norm(), 1.0, 1e-12);
}

TEST(TactileEdges, SlantedStepFollowsTheAnalyticLineAndItsDirection) {
  const SensorLayout l = hi_res();
  // Half-plane boundary through the pad centre at 30 deg to the pad x axis (metric pad coordinates).
  const double a = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Vector2d along(std::cos(a), std::sin(a));
  const Eigen::Vector2d normal(-along.y(), along.x());
  auto pressed = [&](int r, int c) {
    return normal.dot(l.sensel_xy[static_cast<std::size_t>(r * l.cols + c)]) < 0.0;
  };
  const std::vector<double> image = image_where(l, 0.7, pressed);
  const auto edges = detect_edges(image, l);
  ASSERT_EQ(edges.size(), 1u);
  const TactileEdge2d& e = edges[0];
  EXPECT_GE(e.sensels.size(), 10u);
  const double pitch = std::max(l.pitch_row, l.pitch_col);
  for (int j : e.sensels) {
    EXPECT_GT(image[static_cast<std::size_t>(j)], 0.0) << "edge sensel " << j << " not in contact";
    EXPECT_LT(std::abs(normal.dot(l.sensel_xy[static_cast<std::size_t>(j)])), 1.5 * pitch) << j;
  }
  ASSERT_EQ(e.end_points.size(), 2u);
  for (const EdgeEndPoint2d& p : e.end_points) {
    EXPECT_TRUE(p.on_border);
    const Eigen::Vector2d xy = l.sensel_xy[static_cast<std::size_t>(p.sensel)];
    // Each end points away from the pad centre, along the line within 10 degrees.
    const Eigen::Vector2d expected = xy.dot(along) > 0 ? along : Eigen::Vector2d(-along);
    EXPECT_LT(angle_deg(p.direction, expected), 10.0) << "end sensel " << p.sensel;
  }
}

TEST(TactileEdges, CornerIsOneLShapedEdgeWithBothEndsOnTheBorder) {
  const SensorLayout l = hi_res();
  // A cube corner under the pad: rows 0..13 and cols 0..5 pressed (two of the cube's edges cross).
  const auto edges = detect_edges(image_where(l, 0.6, [](int r, int c) { return r <= 13 && c <= 5; }), l);
  ASSERT_EQ(edges.size(), 1u);
  const TactileEdge2d& e = edges[0];
  int on_l = 0;
  for (int j : e.sensels) {
    const int r = j / l.cols, c = j % l.cols;
    const bool on_row = r == 13 && c <= 5, on_col = c == 5 && r <= 13;
    EXPECT_TRUE(on_row || on_col) << "sensel (" << r << ", " << c << ") is off the corner's edges";
    on_l += 1;
  }
  EXPECT_GE(on_l, 14 + 6 - 2);  // the L has 19 sensels; thinning may cut the corner sensel
  ASSERT_EQ(e.end_points.size(), 2u);
  const EdgeEndPoint2d* along_y = end_at(e, 13 * l.cols + 0);  // row 13 runs out at col 0: -y
  const EdgeEndPoint2d* along_x = end_at(e, 0 * l.cols + 5);   // col 5 runs out at row 0: -x
  ASSERT_NE(along_y, nullptr);
  ASSERT_NE(along_x, nullptr);
  EXPECT_LT(angle_deg(along_y->direction, Eigen::Vector2d(0, -1)), 1e-6);
  EXPECT_LT(angle_deg(along_x->direction, Eigen::Vector2d(-1, 0)), 1e-6);
}

TEST(TactileEdges, FlatPatchCoveringThePadHasNoEdgeTheBorderIsNotAnEdge) {
  const SensorLayout l = hi_res();
  EXPECT_TRUE(detect_edges(image_where(l, 0.6, [](int, int) { return true; }), l).empty());
  // A gentle tilt (compression 0.3 .. 0.7 over the pad) is a flat face too: no edge either.
  std::vector<double> tilted(static_cast<std::size_t>(l.rows * l.cols));
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c < l.cols; ++c) tilted[static_cast<std::size_t>(r * l.cols + c)] = 0.3 + 0.4 * r / 26.0;
  EXPECT_TRUE(detect_edges(tilted, l).empty());
  // No contact at all.
  EXPECT_TRUE(detect_edges(std::vector<double>(tilted.size(), 0.0), l).empty());
}

TEST(TactileEdges, StepEdgeHasNoSenselOnThePressedBorder) {
  const SensorLayout l = hi_res();
  const auto edges = detect_edges(image_where(l, 0.6, [](int, int c) { return c <= 5; }), l);
  ASSERT_EQ(edges.size(), 1u);
  for (int j : edges[0].sensels) EXPECT_NE(j % l.cols, 0) << "the pressed border column is not an edge";
}

TEST(TactileEdges, IsolatedNoiseSenselsAreNotEdges) {
  const SensorLayout l = hi_res();
  const auto edges = detect_edges(image_where(l, 0.6, [](int r, int c) { return r == 10 && c == 4; }), l);
  EXPECT_TRUE(edges.empty());
}

TEST(TactileEdges, WorldEdgeUsesTheSensorModelAndPose) {
  const SensorLayout l = hi_res();
  TactileImage image;
  image.signals.assign(static_cast<std::size_t>(l.rows * l.cols), 0.0f);
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c <= 5; ++c) image.signals[static_cast<std::size_t>(r * l.cols + c)] = 0.5f;  // z* = 2 mm
  image.T_world_sensor = geometry::pose_from_xyz_rpy(0.1, -0.2, 0.3, 0.4, -0.5, 1.2);
  const auto edges2 = detect_edges(image, l);
  ASSERT_EQ(edges2.size(), 1u);
  const auto edges3 = edges_to_world(edges2, image, l, SensorModelParams{});
  ASSERT_EQ(edges3.size(), 1u);
  const TactileEdge3d& e = edges3[0];
  ASSERT_EQ(e.points.size(), 27u);
  for (std::size_t i = 0; i < e.sensels.size(); ++i) {
    const Eigen::Vector2d xy = l.sensel_xy[static_cast<std::size_t>(e.sensels[i])];
    const Eigen::Vector3d expected = image.T_world_sensor * Eigen::Vector3d(xy.x(), xy.y(), 0.002);  // Eq 3.3
    EXPECT_LT((e.points[i] - expected).norm(), 1e-9);
  }
  ASSERT_EQ(e.end_points.size(), 2u);
  for (const EdgeEndPoint3d& p : e.end_points) {
    const int r = p.sensel / l.cols;
    const Eigen::Vector3d expected_dir =
        image.T_world_sensor.linear() * Eigen::Vector3d(r == 0 ? -1 : 1, 0, 0);
    EXPECT_LT((p.direction - expected_dir).norm(), 1e-9);
    const Eigen::Vector2d xy = l.sensel_xy[static_cast<std::size_t>(p.sensel)];
    EXPECT_LT((p.position - image.T_world_sensor * Eigen::Vector3d(xy.x(), xy.y(), 0.002)).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace haptoscope::sensor

namespace haptoscope::sensor {
namespace {

// The ground preset's 20 % noise (sigma_z 0.8 mm = 0.2 compression per contacting sensel), seeded:
// the step is still found as one long edge and a flat patch stays (almost) edge-free.
TEST(TactileEdges, StepAndFlatPatchUnderGroundPresetNoise) {
  const SensorLayout l = hi_res();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.2);
  auto noisy = [&](double c) { return std::clamp(c + noise(rng), 0.11, 1.0); };
  int steps_found = 0, flat_edges = 0;
  const int images = 100;
  for (int k = 0; k < images; ++k) {
    std::vector<double> step(static_cast<std::size_t>(l.rows * l.cols), 0.0), flat(step.size());
    for (std::size_t j = 0; j < step.size(); ++j) {
      flat[j] = noisy(0.6);
      if (static_cast<int>(j) % l.cols <= 5) step[j] = noisy(0.6);
    }
    int long_edges = 0;
    for (const TactileEdge2d& e : detect_edges(step, l))
      if (e.sensels.size() >= 20) ++long_edges;
    steps_found += long_edges == 1 ? 1 : 0;
    flat_edges += static_cast<int>(detect_edges(flat, l).size());
  }
  EXPECT_GE(steps_found, 98);
  EXPECT_LE(flat_edges, 5);
  // Without the Gaussian stage the same noise breaks flat patches into edges.
  EdgeDetectionParams no_blur;
  no_blur.blur_sigma = 0.0;
  int unblurred = 0;
  for (int k = 0; k < 20; ++k) {
    std::vector<double> flat(static_cast<std::size_t>(l.rows * l.cols));
    for (double& c : flat) c = noisy(0.6);
    unblurred += static_cast<int>(detect_edges(flat, l, no_blur).size());
  }
  EXPECT_GT(unblurred, 20);
}

}  // namespace
}  // namespace haptoscope::sensor
