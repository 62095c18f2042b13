// Per-step aggregation (METHOD.md §11) against hand-computed cases; the Student t quantile against
// its closed forms (1 and 2 degrees of freedom) and tabulated values.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/eval/aggregate.hpp"

namespace haptoscope::eval {
namespace {

RunStep step(int k, bool correct, double pose, double position, double orientation, double time_ms) {
  return RunStep{k, correct, correct ? 0 : 2, pose, position, orientation, time_ms};
}

TEST(StudentT, MatchesClosedFormsAndTables) {
  // dof 1 (Cauchy): t = tan(pi (p - 1/2)).
  EXPECT_NEAR(student_t_975(1), std::tan(std::numbers::pi * 0.475), 1e-9);
  // dof 2: t = (2p - 1) / sqrt(2 p (1 - p)).
  EXPECT_NEAR(student_t_975(2), 0.95 / std::sqrt(2.0 * 0.975 * 0.025), 1e-9);
  EXPECT_NEAR(student_t_975(10), 2.228138851986, 1e-9);  // tables
  EXPECT_NEAR(student_t_975(30), 2.042272456301, 1e-9);
  EXPECT_NEAR(student_t_975(1000000), 1.959963984540, 1e-5);  // the normal quantile
}

TEST(Ci95, IsStudentTTimesStandardError) {
  // {1, 2, 3}: mean 2, s = 1, n = 3.
  EXPECT_NEAR(ci95_half_width({1.0, 2.0, 3.0}), student_t_975(2) / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(ci95_half_width({1.0, 2.0, 3.0}), 4.302652729911 / std::sqrt(3.0), 1e-9);
  EXPECT_EQ(ci95_half_width({0.5}), 0.0);  // undefined for one value: 0
  EXPECT_EQ(ci95_half_width({}), 0.0);
  EXPECT_NEAR(ci95_half_width({0.2, 0.2, 0.2, 0.2}), 0.0, 1e-15);
}

TEST(Aggregate, HandComputedSteps) {
  // Three runs of different lengths (3, 2 and 3 steps).
  RunRecord a{"a.hsession",
              "box",
              {step(0, true, 0.01, 0.02, 0.1, 10.0), step(1, false, 0.04, 0.04, 1.0, 20.0),
               step(2, true, 0.002, 0.003, 0.01, 30.0)}};
  RunRecord b{
      "b.hsession", "cube", {step(0, false, 0.04, 0.04, 1.0, 40.0), step(1, false, 0.04, 0.04, 1.0, 50.0)}};
  RunRecord c{"c.hsession",
              "slab",
              {step(0, true, 0.03, 0.01, 0.3, 70.0), step(1, false, 0.04, 0.04, 1.0, 80.0),
               step(2, false, 0.04, 0.04, 1.0, 90.0)}};
  const auto s = aggregate_runs({a, b, c});
  ASSERT_EQ(s.size(), 3u);

  // Step 0: 2 of 3 correct (a, c); errors over a and c only.
  EXPECT_EQ(s[0].step, 0);
  EXPECT_EQ(s[0].runs, 3);
  EXPECT_EQ(s[0].correct_runs, 2);
  EXPECT_DOUBLE_EQ(s[0].recognition_rate, 2.0 / 3.0);
  EXPECT_NEAR(s[0].pose_error_m, 0.02, 1e-15);
  // s = sqrt(((0.01 - 0.02)^2 + (0.03 - 0.02)^2) / 1) = 0.01 * sqrt(2); CI = t(1) s / sqrt(2) = 0.01 t(1).
  EXPECT_NEAR(s[0].pose_error_ci95_m, 0.01 * std::tan(std::numbers::pi * 0.475), 1e-12);
  EXPECT_NEAR(s[0].position_error_m, 0.015, 1e-15);
  EXPECT_NEAR(s[0].orientation_error_rad, 0.2, 1e-15);
  EXPECT_NEAR(s[0].time_ms, 40.0, 1e-12);  // (10 + 40 + 70) / 3: over all runs

  // Step 1: no run correct: the bounds (4 cm, 4 cm, 1 rad), CI 0.
  EXPECT_EQ(s[1].correct_runs, 0);
  EXPECT_EQ(s[1].recognition_rate, 0.0);
  EXPECT_EQ(s[1].pose_error_m, 0.04);
  EXPECT_EQ(s[1].pose_error_ci95_m, 0.0);
  EXPECT_EQ(s[1].position_error_m, 0.04);
  EXPECT_EQ(s[1].orientation_error_rad, 1.0);
  EXPECT_NEAR(s[1].time_ms, 50.0, 1e-12);

  // Step 2: b has no step 2, so 2 runs; 1 correct; CI undefined for one value -> 0.
  EXPECT_EQ(s[2].runs, 2);
  EXPECT_EQ(s[2].correct_runs, 1);
  EXPECT_DOUBLE_EQ(s[2].recognition_rate, 0.5);
  EXPECT_DOUBLE_EQ(s[2].pose_error_m, 0.002);
  EXPECT_EQ(s[2].pose_error_ci95_m, 0.0);
  EXPECT_DOUBLE_EQ(s[2].position_error_m, 0.003);
  EXPECT_DOUBLE_EQ(s[2].orientation_error_rad, 0.01);
  EXPECT_NEAR(s[2].time_ms, 60.0, 1e-12);
}

TEST(Aggregate, NoRunsNoSteps) {
  EXPECT_TRUE(aggregate_runs({}).empty());
  EXPECT_TRUE(aggregate_runs({RunRecord{"a", "box", {}}}).empty());
}

}  // namespace
}  // namespace haptoscope::eval
