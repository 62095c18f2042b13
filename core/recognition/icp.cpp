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
    const geometry::Neighbour nb = hints[i] >= 0 ? tree.nearest(q, hints[i]) : tree.nearest(q);
    hints[i] = nb.index;
    if (nb.index < 0 || nb.distance > max_distance) continue;
    pairs.source.push_back(q);
    pairs.target.push_back(pts[static_cast<std::size_t>(nb.index)]);
    pairs.sum_sq += nb.distance * nb.distance;
  }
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
  return {params.icp_max_iterations, params.icp_max_correspondence, params.icp_max_translation,
          params.icp_max_rotation, params.icp_convergence};
}

IcpResult align_icp(std::span<const geometry::Vec3> source_world, const geometry::KdTree& object_tree,
                    const geometry::Pose& T_world_object_initial, const IcpParams& params) {
  IcpResult result;
  result.T_world_object = T_world_object_initial;
  if (source_world.empty() || object_tree.empty()) return result;

  const geometry::Pose T_initial_inv = T_world_object_initial.inverse(Eigen::Isometry);
  std::vector<int> hints(source_world.size(), -1);
  Pairs pairs;
  pairs.source.reserve(source_world.size());
  pairs.target.reserve(source_world.size());
  geometry::Pose T = T_world_object_initial;

  for (int it = 0; it < params.max_iterations; ++it) {
    const geometry::Pose T_object_world = T.inverse(Eigen::Isometry);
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

    const geometry::Pose step = T.inverse(Eigen::Isometry) * next;
    T = next;
    result.iterations = it + 1;
    if (step.translation().norm() < params.convergence &&
        geometry::rotation_angle(step.linear()) < params.convergence) {
      result.converged = true;
      break;
    }
  }

  match(source_world, object_tree, T.inverse(Eigen::Isometry), params.max_correspondence_distance, hints,
        pairs);
  result.correspondences = static_cast<int>(pairs.source.size());
  result.rmse =
      pairs.source.empty() ? 0.0 : std::sqrt(pairs.sum_sq / static_cast<double>(pairs.source.size()));
  result.T_world_object = T;
  result.correction = T * T_initial_inv;
  return result;
}

}  // namespace haptoscope::recognition
