#include "core/recognition/icp.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/recognition/arun.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {
namespace {

struct Pairs {
  std::vector<geometry::Vec3> source;  // source points in the object frame (current pose)
  std::vector<geometry::Vec3> target;  // their nearest object points
  double sum_sq = 0.0;
};

void match(std::span<const geometry::Vec3> source_world, const geometry::KdTree& tree,
           const geometry::Pose& T_object_world, double max_distance, std::vector<int>& hints, Pairs& pairs) {
  pairs.source.clear();
  pairs.target.clear();
  pairs.sum_sq = 0.0;
  const geometry::Cloud& pts = tree.points();
  for (std::size_t i = 0; i < source_world.size(); ++i) {
    const geometry::Vec3 q = T_object_world * source_world[i];
    // Bounded by max_distance: a pair beyond it is dropped, so its search is not run to the end (a
    // wrong hypothesis's far points made unbounded queries visit most of the tree). The hint is kept
    // for a point with nothing within the bound.
    const geometry::Neighbour nb = tree.nearest_within(q, max_distance, hints[i]);
    if (nb.index < 0) continue;
    hints[i] = nb.index;
    pairs.source.push_back(q);
    pairs.target.push_back(pts[static_cast<std::size_t>(nb.index)]);
    pairs.sum_sq += nb.distance * nb.distance;
  }
}

// --icp-stats diagnostics of one iteration (not on the methods' path: trace is null there).
void trace_iteration(std::vector<IcpIterationTrace>& trace, const geometry::Pose& before,
                     const geometry::Pose& after, double motion, std::span<const geometry::Vec3> source_world,
                     const geometry::KdTree& tree, const geometry::Pose& T_object_world, const Pairs& pairs,
                     const std::vector<int>& previous_hints, const std::vector<int>& hints, bool limited) {
  const geometry::Pose step = before.inverse(Eigen::Isometry) * after;
  IcpIterationTrace t;
  t.step_translation = step.translation().norm();
  t.step_rotation = geometry::rotation_angle(step.linear());
  t.queries = static_cast<int>(source_world.size());
  t.pairs = static_cast<int>(pairs.source.size());
  t.limited = limited;
  t.same_nearest = previous_hints == hints;
  t.max_point_motion = motion;
  constexpr double kBins[4] = {0.002, 0.005, 0.01, 0.02};
  for (std::size_t i = 0; i < source_world.size(); ++i) {
    if (hints[i] < 0) continue;
    const double d =
        (T_object_world * source_world[i] - tree.points()[static_cast<std::size_t>(hints[i])]).norm();
    for (int b = 0; b < 4; ++b) t.within[b] += d <= kBins[b] ? 1 : 0;
  }
  trace.push_back(t);
}

}  // namespace

bool clamp_pose_change(geometry::Pose& D, const IcpParams& params) {
  bool limited = false;
  const Eigen::AngleAxisd aa(D.linear());
  if (aa.angle() > params.max_rotation) {
    D.linear() = Eigen::AngleAxisd(params.max_rotation, aa.axis()).toRotationMatrix();
    limited = true;
  }
  const double t = D.translation().norm();
  if (t > params.max_translation) {
    D.translation() *= params.max_translation / t;
    limited = true;
  }
  return limited;
}

IcpParams icp_params(const RecognitionParams& params) {
  IcpParams icp{params.icp_max_iterations, params.icp_max_correspondence, params.icp_max_translation,
                params.icp_max_rotation, params.icp_convergence};
  icp.final_statistics = false;  // the methods use the pose and the correction only
  return icp;
}

SourceSphere source_sphere(std::span<const geometry::Vec3> source_world) {
  SourceSphere s;
  if (source_world.empty()) return s;
  for (const geometry::Vec3& p : source_world) s.centre += p;
  s.centre /= static_cast<double>(source_world.size());
  double radius_sq = 0.0;
  for (const geometry::Vec3& p : source_world) radius_sq = std::max(radius_sq, (p - s.centre).squaredNorm());
  s.radius = std::sqrt(radius_sq);
  return s;
}

double max_point_motion(const geometry::Pose& W, const geometry::Vec3& centre, double radius) {
  const double theta = geometry::rotation_angle(W.linear());
  return (W * centre - centre).norm() + 2.0 * std::sin(0.5 * theta) * radius;
}

IcpResult align_icp(std::span<const geometry::Vec3> source_world, const geometry::KdTree& object_tree,
                    const geometry::Pose& T_world_object_initial, const IcpParams& params,
                    std::vector<IcpIterationTrace>* trace) {
  IcpResult result;
  result.T_world_object = T_world_object_initial;
  if (source_world.empty() || object_tree.empty()) return result;

  const geometry::Pose T_initial_inv = T_world_object_initial.inverse(Eigen::Isometry);
  std::vector<int> hints(source_world.size(), -1);
  Pairs pairs;
  pairs.source.reserve(source_world.size());
  pairs.target.reserve(source_world.size());
  geometry::Pose T = T_world_object_initial;
  // The source cloud's centroid and radius (world frame) for the stopping rule.
  const auto [centre, radius] = source_sphere(source_world);

  std::vector<int> previous_hints;
  for (int it = 0; it < params.max_iterations; ++it) {
    const geometry::Pose T_object_world = T.inverse(Eigen::Isometry);
    if (trace != nullptr) previous_hints = hints;
    match(source_world, object_tree, T_object_world, params.max_correspondence_distance, hints, pairs);
    const RigidFit fit = fit_rigid_transform(pairs.source, pairs.target);
    if (!fit.ok()) break;
    // fit maps object-frame source points onto the object: T_object_world' = fit * T_object_world,
    // so T_world_object' = T * fit^-1.
    geometry::Pose next = T * fit.T_target_source.inverse(Eigen::Isometry);
    geometry::Pose D = T_initial_inv * next;
    result.limited = clamp_pose_change(D, params);
    next = T_world_object_initial * D;
    next.linear() = Eigen::Quaterniond(next.linear()).normalized().toRotationMatrix();  // no drift

    // A source point's object-frame motion in this iteration, T^-1 p -> next^-1 p, has the length of
    // W p - p with W = T next^-1 (rigid maps keep lengths).
    const double motion = max_point_motion(T * next.inverse(Eigen::Isometry), centre, radius);
    if (trace != nullptr)
      trace_iteration(*trace, T, next, motion, source_world, object_tree, T_object_world, pairs,
                      previous_hints, hints, result.limited);
    T = next;
    result.iterations = it + 1;
    if (motion <= params.convergence) {
      result.converged = true;
      break;
    }
  }

  if (params.final_statistics) {
    match(source_world, object_tree, T.inverse(Eigen::Isometry), params.max_correspondence_distance, hints,
          pairs);
    result.correspondences = static_cast<int>(pairs.source.size());
    result.rmse =
        pairs.source.empty() ? 0.0 : std::sqrt(pairs.sum_sq / static_cast<double>(pairs.source.size()));
  }
  result.T_world_object = T;
  result.correction = T * T_initial_inv;
  return result;
}

}  // namespace haptoscope::recognition
