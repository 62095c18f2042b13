#include "core/recognition/evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {
namespace detail {

Evaluation finish_evaluation(Evaluation ev, double sum_e, int contact_points, double sum_free,
                             int free_points, const EvaluationParams& params) {
  ev.contact_points = contact_points;
  ev.wt_cont = contact_weight(sum_e, ev.contact_points);
  ev.mean_contact_error = ev.contact_points > 0 ? sum_e / ev.contact_points : 0.0;
  ev.free_points = free_points;
  ev.free_error_sum = sum_free;
  ev.wt_free = free_space_weight(sum_free, params.lambda);
  ev.weight = combined_weight(ev.wt_cont, ev.wt_free);
  ev.log_weight = -ev.mean_contact_error - params.lambda * sum_free;  // ln of Eq 5.1
  return ev;
}

}  // namespace detail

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

namespace {

// Whether the free-space points outside the field's box may be skipped (evaluate(..., free_grid, ...)).
bool can_cull(const geometry::PointGrid* free_grid, std::span<const geometry::Vec3> free_world,
              const geometry::DistanceField& field, const EvaluationParams& params) {
  return free_grid != nullptr && params.use_free_space && !field.empty() &&
         free_grid->size() == free_world.size() &&
         params.d_thresh < field.params().margin - field.max_error_inside();
}

// The free-space points within the bounding sphere of the field's box at T_world_object (world
// frame), ascending: every other point is outside the box.
void near_free_points(const geometry::Pose& T_world_object, const geometry::PointGrid& free_grid,
                      const geometry::DistanceField& field, std::vector<int>& out) {
  const Eigen::Vector3d lo = field.origin(), hi = field.box_max();
  const geometry::Vec3 centre = T_world_object * (0.5 * (lo + hi));
  const double radius = 0.5 * (hi - lo).norm() * (1.0 + 1e-9) + 1e-9;
  free_grid.candidates(centre, radius, out);
}

constexpr std::size_t kBoundCheckEvery = 8;  // points between two checks of the bound

}  // namespace

Evaluation evaluate(const geometry::Pose& T_world_object, std::span<const geometry::Vec3> contact_world,
                    std::span<const geometry::Vec3> free_world, const geometry::PointGrid& free_grid,
                    const geometry::DistanceField& field, const EvaluationParams& params) {
  if (!can_cull(&free_grid, free_world, field, params))
    return evaluate(T_world_object, contact_world, free_world, field, params);
  const auto distance = [&](const geometry::Vec3& p) { return field.distance(p); };
  const geometry::Pose T_object_world = T_world_object.inverse(Eigen::Isometry);
  Evaluation ev;
  const double sum_e =
      detail::sum_contact_errors(T_object_world, contact_world, params, distance, ev.outliers);
  thread_local std::vector<int> near;
  near_free_points(T_world_object, free_grid, field, near);
  double sum_free = 0.0;
  for (const int i : near)
    sum_free += free_space_error(distance(T_object_world * free_world[static_cast<std::size_t>(i)]),
                                 params.d_thresh);  // Eq 5.3 (exactly 0 for every point not visited)
  return detail::finish_evaluation(ev, sum_e, static_cast<int>(contact_world.size()), sum_free,
                                   static_cast<int>(free_world.size()), params);
}

std::optional<Evaluation> evaluate_above(const geometry::Pose& T_world_object,
                                         std::span<const geometry::Vec3> contact_world,
                                         std::span<const geometry::Vec3> free_world,
                                         const geometry::PointGrid* free_grid,
                                         const geometry::DistanceField& field, const EvaluationParams& params,
                                         double bound) {
  const geometry::Pose T_object_world = T_world_object.inverse(Eigen::Isometry);
  const auto C = static_cast<int>(contact_world.size());
  Evaluation ev;
  // Eq 4.1 summed in the order of detail::sum_contact_errors, with the bound checked on the way.
  double sum_e = 0.0;
  for (std::size_t i = 0; i < contact_world.size(); ++i) {
    const double d = field.distance(T_object_world * contact_world[i]);
    if (d >= params.d_outlier) ++ev.outliers;
    sum_e += contact_error(d, params.d_outlier);
    if (i % kBoundCheckEvery == kBoundCheckEvery - 1 && -(sum_e / C) < bound) return std::nullopt;
  }
  const double contact_part = C > 0 ? sum_e / C : 0.0;
  if (-contact_part < bound) return std::nullopt;
  double sum_free = 0.0;
  const auto add_free = [&](const geometry::Vec3& q, std::size_t visited) {
    sum_free += free_space_error(field.distance(T_object_world * q), params.d_thresh);  // Eq 5.3
    return visited % kBoundCheckEvery == kBoundCheckEvery - 1 &&
           -contact_part - params.lambda * sum_free < bound;
  };
  if (params.use_free_space) {
    std::size_t visited = 0;
    if (can_cull(free_grid, free_world, field, params)) {
      thread_local std::vector<int> near;
      near_free_points(T_world_object, *free_grid, field, near);
      for (const int i : near)
        if (add_free(free_world[static_cast<std::size_t>(i)], visited++)) return std::nullopt;
    } else {
      for (const geometry::Vec3& q : free_world)
        if (add_free(q, visited++)) return std::nullopt;
    }
  }
  Evaluation out = detail::finish_evaluation(
      ev, sum_e, C, sum_free, params.use_free_space ? static_cast<int>(free_world.size()) : 0, params);
  if (out.log_weight < bound) return std::nullopt;
  return out;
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
