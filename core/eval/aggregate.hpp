#pragma once
// Per-step aggregation of many runs (METHOD.md §11, Appendix A).
//
// Per step t, over the runs that have a step t (sessions of different lengths: a run counts at the
// steps it has and at no later step; StepAggregate::runs says how many runs a step averages):
// - recognition_rate = correct_runs / runs, a fraction in [0, 1] (correct: the top-1 hypothesis is
//   the true object);
// - pose error = mean over the correct runs of the run's pose error (each already bounded at 4 cm by
//   engine::step_metrics); 4 cm when no run is correct (§11);
// - pose_error_ci95_m = half-width of the 95 % confidence interval of that mean,
//   t_{0.975, n-1} * s / sqrt(n) with s the sample standard deviation (n - 1) of the n correct runs'
//   pose errors (Student t); 0 when n < 2 (undefined);
// - position / orientation error: the same means over the correct runs, bounds 4 cm / 1 rad when none;
// - time_ms = mean step time over the runs;
// - symmetric_pose_error_m / _ci95_m: as the pose error, of the symmetry-aware error (ADD-S).
// - recognition by parts (runs whose steps carry RunStep::part, part_rate.hpp): part_recognition_rate
//   = part_correct_runs / part_runs (a correct part in some region's top 5), part_id_rate = runs with
//   a part of the true object in some region's top 5 at any pose, part_pose_error_m = mean over the
//   part-correct runs of their best correct match's ADD-S (the tolerance bounds it), the bound 4 cm
//   when none.
// Sums run in the order of `runs`, so the same runs in the same order give bit-identical aggregates.

#include <optional>
#include <string>
#include <vector>

#include "core/eval/part_rate.hpp"

namespace haptoscope::eval {

// One step of one run: the ground-truth metrics of the top-1 hypothesis (engine::GroundTruthMetrics).
struct RunStep {
  int step = 0;
  bool correct = false;
  int true_rank = -1;  // 0-based rank of the true object's best hypothesis; -1: none
  double pose_error_m = 0.0, position_error_m = 0.0, orientation_error_rad = 0.0;  // bounded
  double time_ms = 0.0;
  double symmetric_pose_error_m = 0.0;                 // ADD-S (engine::symmetric_pose_error), bounded
  std::optional<PartStepMetrics> part = std::nullopt;  // recognition by parts only (part_rate.hpp)
};

// One session run with one method: steps[k].step == k.
struct RunRecord {
  std::string session;  // path as given
  std::string object;   // ground-truth object
  std::vector<RunStep> steps;
};

struct StepAggregate {
  int step = 0;
  int runs = 0;          // runs that have this step
  int correct_runs = 0;  // of them, top-1 is the true object
  double recognition_rate = 0.0;
  double pose_error_m = 0.0, pose_error_ci95_m = 0.0, position_error_m = 0.0, orientation_error_rad = 0.0;
  double time_ms = 0.0;
  // The same mean and half-width for the symmetric (ADD-S) pose error; 4 cm / 0 when none is correct.
  double symmetric_pose_error_m = 0.0, symmetric_pose_error_ci95_m = 0.0;
  // Recognition by parts (steps with RunStep::part); part_runs == 0 for the whole-object methods.
  int part_runs = 0, part_correct_runs = 0, part_id_runs = 0;
  double part_recognition_rate = 0.0, part_id_rate = 0.0, part_pose_error_m = kPartPoseErrorBound;
};

// The 0.975 quantile of Student's t distribution with `dof` >= 1 degrees of freedom (bisection on the
// CDF from the regularised incomplete beta function; |error| < 1e-10).
[[nodiscard]] double student_t_975(int dof);

// Half-width of the 95 % confidence interval of the mean of `values` (Student t); 0 for < 2 values.
[[nodiscard]] double ci95_half_width(const std::vector<double>& values);

// One aggregate per step 0 .. (longest run - 1).
[[nodiscard]] std::vector<StepAggregate> aggregate_runs(const std::vector<RunRecord>& runs);

}  // namespace haptoscope::eval
