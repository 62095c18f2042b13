#include "core/recognition/evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {
namespace {

// Shared loop of both evaluate() variants; `distance(p_object)` is the object-frame look-up.
template <class Distance>
Evaluation evaluate_with(const geometry::Pose& T_world_object, std::span<const geometry::Vec3> contact_world,
                         std::span<const geometry::Vec3> free_world, const EvaluationParams& params,
                         Distance&& distance) {
  const geometry::Pose T_object_world = T_world_object.inverse(Eigen::Isometry);
  Evaluation ev;
  double sum_e = 0.0;
  for (const geometry::Vec3& p : contact_world) {
    const double d = distance(T_object_world * p);
    if (d >= params.d_outlier) ++ev.outliers;
    sum_e += contact_error(d, params.d_outlier);
  }
  ev.contact_points = static_cast<int>(contact_world.size());
  ev.wt_cont = contact_weight(sum_e, ev.contact_points);
  ev.mean_contact_error = ev.contact_points > 0 ? sum_e / ev.contact_points : 0.0;

  double sum_free = 0.0;
  if (params.use_free_space) {
    for (const geometry::Vec3& q : free_world)
      sum_free += free_space_error(distance(T_object_world * q), params.d_thresh);
    ev.free_points = static_cast<int>(free_world.size());
  }
  ev.free_error_sum = sum_free;
  ev.wt_free = free_space_weight(sum_free, params.lambda);
  ev.weight = combined_weight(ev.wt_cont, ev.wt_free);
  ev.log_weight = -ev.mean_contact_error - params.lambda * sum_free;  // ln of Eq 5.1
  return ev;
}

}  // namespace

EvaluationParams evaluation_params(const RecognitionParams& params) {
  return {params.d_outlier, params.d_thresh, params.lambda, params.use_free_space};
}

double contact_error(double d, double d_outlier) {
  if (d < d_outlier) {
    const double r = d / d_outlier;
    return r * r;  // Eq 4.1
  }
  return 1.0;
}

double contact_weight(double sum_contact_error, int C) {
  if (C <= 0) return 1.0;
  return std::exp(-sum_contact_error / C);  // Eq 4.2 / Eq 5.2
}

double free_space_error(double d, double d_thresh) {
  if (d <= d_thresh) return (d_thresh * d_thresh - d * d) / (d_thresh * d_thresh);  // Eq 5.3
  return 0.0;
}

double free_space_weight(double sum_free_error, double lambda) {
  return std::exp(-lambda * sum_free_error);  // Eq 5.4
}

double combined_weight(double wt_cont, double wt_free) {
  return wt_cont * wt_free;  // Eq 5.1
}

Evaluation evaluate(const geometry::Pose& T_world_object, std::span<const geometry::Vec3> contact_world,
                    std::span<const geometry::Vec3> free_world, const geometry::DistanceField& field,
                    const EvaluationParams& params, const geometry::KdTree* exact_outside) {
  if (exact_outside != nullptr && !exact_outside->empty()) {
    return evaluate_with(T_world_object, contact_world, free_world, params, [&](const geometry::Vec3& p) {
      return field.contains(p) ? field.distance(p) : exact_outside->nearest(p).distance;
    });
  }
  return evaluate_with(T_world_object, contact_world, free_world, params,
                       [&](const geometry::Vec3& p) { return field.distance(p); });
}

Evaluation evaluate(const geometry::Pose& T_world_object, std::span<const geometry::Vec3> contact_world,
                    std::span<const geometry::Vec3> free_world, const geometry::KdTree& object_tree,
                    const EvaluationParams& params) {
  return evaluate_with(T_world_object, contact_world, free_world, params,
                       [&](const geometry::Vec3& p) { return object_tree.nearest(p).distance; });
}

double points_penalty(int pts_k, int pts_min, int pts_max, double low, double high) {
  if (pts_max <= pts_min) return high;  // all maps equal: nobody is penalised
  const double f = static_cast<double>(pts_k - pts_min) / static_cast<double>(pts_max - pts_min);
  return low + (high - low) * std::clamp(f, 0.0, 1.0);  // Eq 5.6
}

std::vector<double> points_penalties(std::span<const int> map_sizes, double low, double high) {
  std::vector<double> out;
  if (map_sizes.empty()) return out;
  const auto [mn, mx] = std::minmax_element(map_sizes.begin(), map_sizes.end());
  out.reserve(map_sizes.size());
  for (const int n : map_sizes) out.push_back(points_penalty(n, *mn, *mx, low, high));
  return out;
}

double icp_penalty(const geometry::Pose& T_world_object_before, const geometry::Pose& T_world_object_after,
                   double max_translation, double max_rotation, double penalty) {
  const double moved = (T_world_object_after.translation() - T_world_object_before.translation()).norm();
  const double turned =
      geometry::rotation_angle(T_world_object_after.linear() * T_world_object_before.linear().transpose());
  return (moved > 2.0 * max_translation || turned > 2.0 * max_rotation) ? penalty : 1.0;
}

double movable_weight(double penalty_pts, double penalty_icp, double wt_cont) {
  return penalty_pts * penalty_icp * wt_cont;  // Eq 5.5
}

}  // namespace haptoscope::recognition
