#pragma once
// Hypothesis evaluation (METHOD.md §4 step 4, §5, §7): contact error Eq 4.1, contact weight Eq 4.2 /
// Eq 5.2, free-space error Eq 5.3, free-space weight Eq 5.4, their product Eq 5.1, and the movable-object
// weight Eq 5.5 with its penalties (Eq 5.6, penalty_icp). Each equation is implemented once, here and
// in evaluation.cpp; everything else calls these.
//
// Frames: clouds are in the world frame; the object's geometry (DistanceField / KdTree of its fine
// cloud) is in the object frame; a hypothesis pose T_world_object maps object to world, so points are
// taken into the object frame by T_world_object^-1 before the distance look-up.

#include <optional>
#include <span>
#include <vector>

#include "core/geometry/distance_field.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/geometry/point_grid.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::recognition {

struct RecognitionParams;

struct EvaluationParams {
  double d_outlier = 0.20;     // m, Eq 4.1
  double d_thresh = 0.02;      // m, Eq 5.3
  double lambda = 0.02;        // Eq 5.4
  bool use_free_space = true;  // false: wt_free = 1 (Eq 5.1 reduces to Eq 4.2)
};
[[nodiscard]] EvaluationParams evaluation_params(const RecognitionParams& params);

struct Evaluation {
  double weight = 1.0;              // Eq 5.1: wt_cont * wt_free
  double wt_cont = 1.0;             // Eq 4.2 / Eq 5.2
  double wt_free = 1.0;             // Eq 5.4
  double log_weight = 0.0;          // ln(weight) = -mean_contact_error - lambda * free_error_sum; ranks
                                    // hypotheses even where wt_free underflows to 0
  double mean_contact_error = 0.0;  // mean of Eq 4.1 over the contact points (0 when there are none)
  double free_error_sum = 0.0;      // sum of Eq 5.3 over the free-space points
  int contact_points = 0;           // C
  int free_points = 0;              // Q (0 when free space is off)
  int outliers = 0;                 // contact points with d >= d_outlier
};

// ---- the equations (scalar) ----
// Eq 4.1: (d / d_outlier)^2 if d < d_outlier, else 1.
[[nodiscard]] double contact_error(double d, double d_outlier);
// Eq 4.2 / Eq 5.2: prod_i exp(-e_i / C) = exp(-sum_e / C); the empty product (C = 0) is 1.
[[nodiscard]] double contact_weight(double sum_contact_error, int C);
// Eq 5.3: (d_thresh^2 - d^2) / d_thresh^2 if d <= d_thresh, else 0.
[[nodiscard]] double free_space_error(double d, double d_thresh);
// Eq 5.4: prod_i exp(-lambda e_free_i) = exp(-lambda sum_e_free); 1 for no free-space points.
[[nodiscard]] double free_space_weight(double sum_free_error, double lambda);
// Eq 5.1: wt = wt_cont * wt_free.
[[nodiscard]] double combined_weight(double wt_cont, double wt_free);

namespace detail {
// The Evaluation of the summed errors (Eq 4.2, 5.4, 5.1 and the log weight); `ev.outliers` is kept.
[[nodiscard]] Evaluation finish_evaluation(Evaluation ev, double sum_contact_error, int contact_points,
                                           double sum_free_error, int free_points,
                                           const EvaluationParams& params);
}  // namespace detail

// ---- a hypothesis against an object ----
// Eq 5.1 of a hypothesis with any object-frame distance look-up `distance(p_object) -> double` (inlined,
// no per-point indirect call): the one loop behind every evaluate() below, and the stock-PCL baseline
// of bench/recognition_step.cpp.
template <class Distance>
[[nodiscard]] Evaluation evaluate_with(const geometry::Pose& T_world_object,
                                       std::span<const geometry::Vec3> contact_world,
                                       std::span<const geometry::Vec3> free_world,
                                       const EvaluationParams& params, Distance&& distance);

// Distances from the object's DistanceField (fast, see its header for the error bound). Outside the
// field's box the field gives a lower bound; pass `exact_outside` (the object's KdTree) to use exact
// distances there instead (only Eq 4.1 with d_outlier > margin can notice the difference).
[[nodiscard]] Evaluation evaluate(const geometry::Pose& T_world_object,
                                  std::span<const geometry::Vec3> contact_world,
                                  std::span<const geometry::Vec3> free_world,
                                  const geometry::DistanceField& field, const EvaluationParams& params,
                                  const geometry::KdTree* exact_outside = nullptr);
// The same result, bit for bit, as evaluate(T, contact, free, field, params), visiting only the
// free-space points `free_grid` (built over `free_world`) finds within the bounding sphere of the
// field's box: every other point lies outside the box, where the field's distance is at least
// margin - max_error_inside() > d_thresh (DistanceField header), so its Eq 5.3 error is exactly 0, and
// the visited points are summed in the cloud's order. Falls back to visiting every point when that
// bound does not hold (d_thresh >= margin - max_error_inside()).
[[nodiscard]] Evaluation evaluate(const geometry::Pose& T_world_object,
                                  std::span<const geometry::Vec3> contact_world,
                                  std::span<const geometry::Vec3> free_world,
                                  const geometry::PointGrid& free_grid, const geometry::DistanceField& field,
                                  const EvaluationParams& params);
// The same evaluation (bit for bit) when its log_weight is >= `bound`; nullopt, often after only part
// of the points, when it is certainly < `bound`. The partial sums of the non-negative Eq 4.1 / 5.3
// errors only grow (rounding is monotone), so -partial_contact / C - lambda * partial_free is an upper
// bound of the final log_weight at every point of the loops. Batch RANSAC uses it to skip hypotheses
// that cannot reach the top np. `free_grid` may be null (every free-space point is visited).
[[nodiscard]] std::optional<Evaluation> evaluate_above(const geometry::Pose& T_world_object,
                                                       std::span<const geometry::Vec3> contact_world,
                                                       std::span<const geometry::Vec3> free_world,
                                                       const geometry::PointGrid* free_grid,
                                                       const geometry::DistanceField& field,
                                                       const EvaluationParams& params, double bound);
// Exact distances from the object's KdTree (the reference).
[[nodiscard]] Evaluation evaluate(const geometry::Pose& T_world_object,
                                  std::span<const geometry::Vec3> contact_world,
                                  std::span<const geometry::Vec3> free_world,
                                  const geometry::KdTree& object_tree, const EvaluationParams& params);

// ---- movable objects (§5.5) ----
// Eq 5.6: penalty_pts = low + (high - low) (pts_k - pts_min) / (pts_max - pts_min). When every map has
// the same size (pts_max == pts_min) no hypothesis has more support than another: all get `high`.
[[nodiscard]] double points_penalty(int pts_k, int pts_min, int pts_max, double low = 0.8, double high = 1.0);
// Eq 5.6 over a whole state: the penalty of every map size against the state's min and max.
[[nodiscard]] std::vector<double> points_penalties(std::span<const int> map_sizes, double low = 0.8,
                                                   double high = 1.0);
// penalty_icp (Eq 5.5): `penalty` when the estimated motion from T_before to T_after exceeds twice
// the maximum allowed motion — translation |t_after - t_before| > 2 max_translation or rotation
// angle(R_after R_before^T) > 2 max_rotation — else 1. Batch RANSAC hypotheses use 1.
[[nodiscard]] double icp_penalty(const geometry::Pose& T_world_object_before,
                                 const geometry::Pose& T_world_object_after, double max_translation,
                                 double max_rotation, double penalty = 0.9);
// Eq 5.5: wt = penalty_pts * penalty_icp * wt_cont (wt_cont of the hypothesis' map, Eq 5.2).
[[nodiscard]] double movable_weight(double penalty_pts, double penalty_icp, double wt_cont);

// ---- evaluate_with (template) ----
namespace detail {
// Sum of Eq 4.1 over the contact points (object frame look-ups); counts the outliers.
template <class Distance>
double sum_contact_errors(const geometry::Pose& T_object_world, std::span<const geometry::Vec3> contact_world,
                          const EvaluationParams& params, Distance& distance, int& outliers) {
  double sum_e = 0.0;
  for (const geometry::Vec3& p : contact_world) {
    const double d = distance(T_object_world * p);
    if (d >= params.d_outlier) ++outliers;
    sum_e += contact_error(d, params.d_outlier);
  }
  return sum_e;
}
}  // namespace detail

template <class Distance>
Evaluation evaluate_with(const geometry::Pose& T_world_object, std::span<const geometry::Vec3> contact_world,
                         std::span<const geometry::Vec3> free_world, const EvaluationParams& params,
                         Distance&& distance) {
  const geometry::Pose T_object_world = T_world_object.inverse(Eigen::Isometry);
  Evaluation ev;
  const double sum_e =
      detail::sum_contact_errors(T_object_world, contact_world, params, distance, ev.outliers);
  double sum_free = 0.0;
  if (params.use_free_space)
    for (const geometry::Vec3& q : free_world)
      sum_free += free_space_error(distance(T_object_world * q), params.d_thresh);
  return detail::finish_evaluation(ev, sum_e, static_cast<int>(contact_world.size()), sum_free,
                                   params.use_free_space ? static_cast<int>(free_world.size()) : 0, params);
}

}  // namespace haptoscope::recognition
