// Eq 4.1, 4.2, 5.1-5.6 on hand-computed cases: objects whose distances are known analytically.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/recognition/evaluation.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

const Pose& hypothesis() {
  static const Pose T = geometry::pose_from_xyz_rpy(0.4, -0.2, 0.15, 0.3, -0.7, 1.9);
  return T;
}

Cloud to_world(const Cloud& object_frame) {
  Cloud out;
  for (const Vec3& p : object_frame) out.push_back(hypothesis() * p);
  return out;
}

// The plane z = 0, |x|, |y| <= 0.1, sampled every 2 mm (on the distance field's grid nodes).
const geometry::KdTree& plane_tree() {
  static const geometry::KdTree tree = [] {
    Cloud c;
    for (int i = -50; i <= 50; ++i) {
      for (int j = -50; j <= 50; ++j) c.emplace_back(0.002 * i, 0.002 * j, 0.0);
    }
    return geometry::KdTree(std::move(c));
  }();
  return tree;
}

const geometry::DistanceField& plane_field() {
  static const geometry::DistanceField field(plane_tree(), geometry::DistanceFieldParams{});
  return field;
}

TEST(Evaluation, Eq41ContactError) {
  EXPECT_DOUBLE_EQ(contact_error(0.0, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(contact_error(0.1, 0.2), 0.25);
  EXPECT_DOUBLE_EQ(contact_error(0.05, 0.2), 0.0625);
  EXPECT_DOUBLE_EQ(contact_error(0.2, 0.2), 1.0);  // d = d_outlier exactly: an outlier
  EXPECT_DOUBLE_EQ(contact_error(std::nextafter(0.2, 0.0), 0.2), std::pow(std::nextafter(0.2, 0.0) / 0.2, 2));
  EXPECT_DOUBLE_EQ(contact_error(0.3, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(contact_error(INFINITY, 0.2), 1.0);
}

TEST(Evaluation, Eq42ContactWeightIsTheProductForm) {
  const std::vector<double> e = {0.0, 0.25, 1.0, 1.0};
  double prod = 1.0;
  for (const double x : e) prod *= std::exp(-x / static_cast<double>(e.size()));  // Eq 4.2 as printed
  EXPECT_NEAR(contact_weight(2.25, 4), prod, 1e-15);
  EXPECT_NEAR(contact_weight(2.25, 4), std::exp(-0.5625), 1e-15);
  EXPECT_DOUBLE_EQ(contact_weight(0.0, 0), 1.0);               // empty product
  EXPECT_DOUBLE_EQ(contact_weight(10.0, 10), std::exp(-1.0));  // all outliers: the floor e^-1
}

TEST(Evaluation, Eq53FreeSpaceError) {
  EXPECT_DOUBLE_EQ(free_space_error(0.0, 0.02), 1.0);
  EXPECT_DOUBLE_EQ(free_space_error(0.01, 0.02), 0.75);
  EXPECT_DOUBLE_EQ(free_space_error(0.005, 0.02), 0.9375);
  EXPECT_DOUBLE_EQ(free_space_error(0.02, 0.02), 0.0);  // boundary: included, and its value is 0
  EXPECT_DOUBLE_EQ(free_space_error(0.03, 0.02), 0.0);
}

TEST(Evaluation, Eq54And51) {
  EXPECT_DOUBLE_EQ(free_space_weight(0.0, 0.02), 1.0);
  EXPECT_NEAR(free_space_weight(1.75, 0.02), std::exp(-0.02 * 0.75) * std::exp(-0.02 * 1.0), 1e-15);
  EXPECT_DOUBLE_EQ(combined_weight(0.5, 0.25), 0.125);
}

// Single-point object at the object origin: d = |p_object| exactly.
TEST(Evaluation, SinglePointObjectKnownDistances) {
  const geometry::KdTree point(Cloud{Vec3::Zero()});
  const Vec3 u = Vec3(1, 2, -2).normalized();
  const Cloud contact = to_world({0.0 * u, 0.1 * u, 0.25 * u, 0.3 * u});            // e = 0, .25, 1, 1
  const Cloud free = to_world({0.0 * u, 0.01 * u, 0.02 * u, 0.05 * u, 0.005 * u});  // 1, .75, 0, 0, .9375
  EvaluationParams params;  // d_outlier 0.2, d_thresh 0.02, lambda 0.02
  const Evaluation ev = evaluate(hypothesis(), contact, free, point, params);
  EXPECT_EQ(ev.contact_points, 4);
  EXPECT_EQ(ev.free_points, 5);
  EXPECT_EQ(ev.outliers, 2);
  EXPECT_NEAR(ev.mean_contact_error, 2.25 / 4.0, 1e-12);
  EXPECT_NEAR(ev.wt_cont, std::exp(-0.5625), 1e-12);
  EXPECT_NEAR(ev.free_error_sum, 2.6875, 1e-12);
  EXPECT_NEAR(ev.wt_free, std::exp(-0.02 * 2.6875), 1e-12);
  EXPECT_NEAR(ev.weight, ev.wt_cont * ev.wt_free, 1e-15);
  EXPECT_NEAR(ev.log_weight, std::log(ev.weight), 1e-12);

  // The wrong frame (points not taken through T^-1) would see entirely different distances.
  const Evaluation at_identity = evaluate(Pose::Identity(), contact, free, point, params);
  EXPECT_GT(std::abs(at_identity.wt_cont - ev.wt_cont), 0.05);
}

TEST(Evaluation, EmptyInputsAndFreeSpaceOff) {
  const geometry::KdTree point(Cloud{Vec3::Zero()});
  const Cloud contact = to_world({Vec3(0.1, 0, 0)});
  const Cloud free = to_world({Vec3(0.01, 0, 0)});
  EvaluationParams params;
  Evaluation ev = evaluate(hypothesis(), {}, {}, point, params);  // empty input
  EXPECT_EQ(ev.contact_points, 0);
  EXPECT_DOUBLE_EQ(ev.wt_cont, 1.0);
  EXPECT_DOUBLE_EQ(ev.wt_free, 1.0);
  EXPECT_DOUBLE_EQ(ev.weight, 1.0);

  ev = evaluate(hypothesis(), contact, {}, point, params);  // empty free space
  EXPECT_DOUBLE_EQ(ev.wt_free, 1.0);
  EXPECT_NEAR(ev.weight, std::exp(-0.25), 1e-12);

  params.use_free_space = false;
  ev = evaluate(hypothesis(), contact, free, point, params);
  EXPECT_DOUBLE_EQ(ev.wt_free, 1.0);
  EXPECT_EQ(ev.free_points, 0);
  EXPECT_NEAR(ev.weight, std::exp(-0.25), 1e-12);
}

// Plane object: d = height above the plane. Field and exact tree agree to the field's error bound.
TEST(Evaluation, PlaneObjectFieldMatchesExact) {
  Cloud contact_obj, free_obj;
  const double heights[] = {0.0, 0.004, 0.01, 0.016, 0.026};
  for (int k = 0; k < 5; ++k) {
    contact_obj.emplace_back(0.002 * (7 * k - 10), 0.002 * (3 * k - 4), heights[k]);
    free_obj.emplace_back(0.002 * (5 - 4 * k), 0.002 * (2 * k), -heights[k]);
  }
  const Cloud contact = to_world(contact_obj), free = to_world(free_obj);
  EvaluationParams params;
  params.d_outlier = 0.02;
  params.lambda = 0.5;
  // By hand: e_c = 0, 0.04, 0.25, 0.64, 1 (0.026 beyond d_outlier); e_free = 1, 0.96, 0.75, 0.36, 0.
  const Evaluation exact = evaluate(hypothesis(), contact, free, plane_tree(), params);
  EXPECT_NEAR(exact.mean_contact_error, 1.93 / 5.0, 1e-9);
  EXPECT_EQ(exact.outliers, 1);
  EXPECT_NEAR(exact.free_error_sum, 3.07, 1e-9);
  EXPECT_NEAR(exact.weight, std::exp(-1.93 / 5.0) * std::exp(-0.5 * 3.07), 1e-9);

  const Evaluation field = evaluate(hypothesis(), contact, free, plane_field(), params);
  EXPECT_NEAR(field.mean_contact_error, exact.mean_contact_error, 1e-3);
  EXPECT_NEAR(field.free_error_sum, exact.free_error_sum, 5e-3);
  EXPECT_NEAR(field.weight, exact.weight, 5e-3);
}

TEST(Evaluation, ExactFallbackOutsideTheFieldBox) {
  // 10 cm above the plane is outside the field's box (margin 3 cm): the field alone gives a lower bound.
  const Cloud contact = to_world({Vec3(0.0, 0.0, 0.1)});
  EvaluationParams params;  // d_outlier 0.2: e = 0.25 exactly
  const Evaluation lower = evaluate(hypothesis(), contact, {}, plane_field(), params);
  const Evaluation exact = evaluate(hypothesis(), contact, {}, plane_field(), params, &plane_tree());
  EXPECT_NEAR(exact.mean_contact_error, 0.25, 1e-9);
  EXPECT_LT(lower.mean_contact_error, 0.25);
}

TEST(Evaluation, ParamsFromRecognitionParams) {
  RecognitionParams p;
  p.d_outlier = 0.05;
  p.use_free_space = false;
  const EvaluationParams e = evaluation_params(p);
  EXPECT_DOUBLE_EQ(e.d_outlier, 0.05);
  EXPECT_DOUBLE_EQ(e.d_thresh, p.d_thresh);
  EXPECT_DOUBLE_EQ(e.lambda, p.lambda);
  EXPECT_FALSE(e.use_free_space);
}

TEST(Evaluation, Eq56PointsPenalty) {
  EXPECT_DOUBLE_EQ(points_penalty(0, 0, 10), 0.8);
  EXPECT_DOUBLE_EQ(points_penalty(10, 0, 10), 1.0);
  EXPECT_DOUBLE_EQ(points_penalty(5, 0, 10), 0.9);
  EXPECT_DOUBLE_EQ(points_penalty(150, 100, 200), 0.9);
  EXPECT_DOUBLE_EQ(points_penalty(7, 7, 7), 1.0);  // all equal: nobody penalised
  const std::vector<int> sizes = {300, 100, 200, 100};
  const std::vector<double> pen = points_penalties(sizes);
  ASSERT_EQ(pen.size(), 4u);
  EXPECT_DOUBLE_EQ(pen[0], 1.0);
  EXPECT_DOUBLE_EQ(pen[1], 0.8);
  EXPECT_DOUBLE_EQ(pen[2], 0.9);
  EXPECT_DOUBLE_EQ(pen[3], 0.8);
  EXPECT_TRUE(points_penalties({}).empty());
  const std::vector<int> equal = {50, 50};
  EXPECT_EQ(points_penalties(equal), (std::vector<double>{1.0, 1.0}));
}

TEST(Evaluation, Eq55PenaltyIcpAndMovableWeight) {
  const Pose before = hypothesis();
  const double max_t = 0.03, max_r = 0.26;
  Pose after = before;
  after.translation() += Vec3(0.0, 0.05, 0.0);  // 5 cm < 2 x 3 cm
  EXPECT_DOUBLE_EQ(icp_penalty(before, after, max_t, max_r), 1.0);
  after.translation() += Vec3(0.0, 0.02, 0.0);  // 7 cm > 6 cm
  EXPECT_DOUBLE_EQ(icp_penalty(before, after, max_t, max_r), 0.9);
  after = before;
  after.linear() = Eigen::AngleAxisd(0.6, Vec3::UnitX()).toRotationMatrix() * before.linear();  // > 0.52
  EXPECT_DOUBLE_EQ(icp_penalty(before, after, max_t, max_r, 0.7), 0.7);
  after.linear() = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix() * before.linear();  // < 0.52
  EXPECT_DOUBLE_EQ(icp_penalty(before, after, max_t, max_r), 1.0);
  EXPECT_DOUBLE_EQ(movable_weight(0.9, 0.9, 0.5), 0.405);
  EXPECT_DOUBLE_EQ(movable_weight(1.0, 1.0, 0.5), 0.5);
}

}  // namespace
}  // namespace haptoscope::recognition
