#pragma once
// Driving a Recognizer over a few steps in tests (test_bricpsf*.cpp, test_recognizer_methods.cpp).

#include <gtest/gtest.h>

#include <vector>

#include "core/recognition/recognizer.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition::test_support {

// Static methods: the same cumulative cloud (and free cloud) at every step.
inline std::vector<StepOutput> run_static(Recognizer& r, const Cloud& contact, int steps,
                                          const Cloud& free = {}) {
  std::vector<StepOutput> out;
  for (int t = 0; t < steps; ++t) {
    StepInput in;
    in.step = t;
    in.contact_cloud = &contact;
    in.free_cloud = &free;
    out.push_back(r.step(in, nullptr));
  }
  return out;
}

// Ranked outputs identical: ids, objects, origins, poses, weights and histories.
inline void expect_same_ranked(const StepOutput& a, const StepOutput& b) {
  ASSERT_EQ(a.ranked.size(), b.ranked.size()) << "step " << a.step;
  for (std::size_t i = 0; i < a.ranked.size(); ++i) {
    const TrackedHypothesis& x = a.ranked[i];
    const TrackedHypothesis& y = b.ranked[i];
    EXPECT_EQ(x.hypothesis.id, y.hypothesis.id);
    EXPECT_EQ(x.hypothesis.object, y.hypothesis.object);
    EXPECT_EQ(x.hypothesis.origin, y.hypothesis.origin);
    EXPECT_EQ(x.hypothesis.origin_step, y.hypothesis.origin_step);
    EXPECT_EQ(x.hypothesis.evaluation.log_weight, y.hypothesis.evaluation.log_weight);
    EXPECT_TRUE(x.hypothesis.T_world_object.matrix() == y.hypothesis.T_world_object.matrix());
    ASSERT_EQ(x.history.size(), y.history.size());
    for (std::size_t k = 0; k < x.history.size(); ++k) {
      EXPECT_EQ(x.history[k].step, y.history[k].step);
      EXPECT_EQ(x.history[k].rank, y.history[k].rank);
      EXPECT_EQ(x.history[k].weight, y.history[k].weight);
      EXPECT_TRUE(x.history[k].icp_correction.matrix() == y.history[k].icp_correction.matrix());
    }
    EXPECT_EQ(x.map, y.map);
  }
}

// Every hypothesis refined at step `out.step` moved by at most the ICP limit: with the correction C
// (T_after = C T_before), |t_after - t_before| <= max_translation and angle(C) <= max_rotation.
// Returns the largest translation seen (to check that the limit was reached at all).
inline double expect_within_icp_limit(const StepOutput& out, double max_translation, double max_rotation) {
  double largest = 0.0;
  for (const TrackedHypothesis& h : out.ranked) {
    if (h.history.empty() || h.history.back().step != out.step) continue;
    const Pose& after = h.hypothesis.T_world_object;
    const Pose& C = h.history.back().icp_correction;
    const Pose before = C.inverse(Eigen::Isometry) * after;
    const double dt = (after.translation() - before.translation()).norm();
    largest = std::max(largest, dt);
    EXPECT_LE(dt, max_translation + 1e-9) << "id " << h.hypothesis.id;
    EXPECT_LE(geometry::rotation_angle(C.linear()), max_rotation + 1e-9) << "id " << h.hypothesis.id;
  }
  return largest;
}

}  // namespace haptoscope::recognition::test_support
