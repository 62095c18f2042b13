#include "core/recognition/motion_icp.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::recognition {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Rotation vector (axis * angle) of R.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

IcpResult align_motion_icp(std::span<const geometry::Vec3> source_world, const geometry::KdTree& object_tree,
                           std::span<const Eigen::Vector3d> object_normals,
                           const geometry::Pose& T_world_object_initial, const MotionIcpParams& params) {
  IcpResult result;
  result.T_world_object = T_world_object_initial;
  if (source_world.empty() || object_tree.empty() || object_normals.size() != object_tree.size())
    return result;

  const geometry::Pose T0_inv = T_world_object_initial.inverse(Eigen::Isometry);
  geometry::Cloud s0;  // source points in the object frame at the initial pose
  s0.reserve(source_world.size());
  for (const geometry::Vec3& p : source_world) s0.push_back(T0_inv * p);
  const auto [centre, radius] = source_sphere(source_world);

  // Prior precision relative to one residual's: the MAP cost is
  //   sum_i w_i (n_i . (E s_i - q_i))^2 / sigma_point^2 + |omega_E|^2 / sigma_r^2 + |t_E|^2 / sigma_t^2,
  // E = (R_E, t_E) the object-frame correction (E = D^-1 with D = T_initial^-1 T; |t_E| = |t_D| and the
  // angles agree, so the prior is the world motion's: rotation about the object's origin, then translation).
  const double sp2 = params.sigma_point * params.sigma_point;
  const double prior_r = params.sigma_r > 0.0 ? sp2 / (params.sigma_r * params.sigma_r) : 0.0;
  const double prior_t = params.sigma_t > 0.0 ? sp2 / (params.sigma_t * params.sigma_t) : 0.0;
  const double huber = 2.0 * params.sigma_point;

  const geometry::Cloud& model = object_tree.points();
  std::vector<int> hints(s0.size(), -1);
  geometry::Pose E = geometry::Pose::Identity();
  geometry::Pose T = T_world_object_initial;
  IcpParams limit;
  limit.max_translation = params.max_translation;
  limit.max_rotation = params.max_rotation;
  for (int it = 0; it < params.max_iterations; ++it) {
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    int pairs = 0;
    for (std::size_t i = 0; i < s0.size(); ++i) {
      const geometry::Vec3 s = E * s0[i];
      // Bounded search (see icp.cpp's match): a pair beyond the distance is dropped anyway.
      const geometry::Neighbour nb =
          object_tree.nearest_within(s, params.max_correspondence_distance, hints[i]);
      if (nb.index < 0) continue;
      hints[i] = nb.index;
      const auto k = static_cast<std::size_t>(nb.index);
      const Eigen::Vector3d& n = object_normals[k];
      const double r = n.dot(s - model[k]);  // point-to-plane residual
      const double w = std::abs(r) <= huber ? 1.0 : huber / std::abs(r);
      Vec6 J;
      J.head<3>() = s.cross(n);  // d r / d omega for s -> s + omega x s
      J.tail<3>() = n;           // d r / d tau
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * r * J;
      ++pairs;
    }
    if (pairs < 3) break;
    // The prior on the total correction after the update (omega_E + omega, t_E + tau; second-order
    // cross terms dropped).
    const Eigen::Vector3d omega_E = rotation_vector(E.linear());
    for (int a = 0; a < 3; ++a) {
      H(a, a) += prior_r;
      H(3 + a, 3 + a) += prior_t;
      g(a) += prior_r * omega_E(a);
      g(3 + a) += prior_t * E.translation()(a);
    }
    const Eigen::LDLT<Mat6> ldlt(H);
    if (ldlt.info() != Eigen::Success) break;
    const Vec6 x = ldlt.solve(-g);
    if (!x.allFinite()) break;
    geometry::Pose delta = geometry::Pose::Identity();
    const double angle = x.head<3>().norm();
    if (angle > 0.0) delta.linear() = Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix();
    delta.translation() = x.tail<3>();
    geometry::Pose E_next = delta * E;
    // The limit on D = T_initial^-1 T_next = E_next^-1 (icp.hpp).
    geometry::Pose D = E_next.inverse(Eigen::Isometry);
    result.limited = clamp_pose_change(D, limit);
    D.linear() = Eigen::Quaterniond(D.linear()).normalized().toRotationMatrix();
    E_next = D.inverse(Eigen::Isometry);
    const geometry::Pose next = T_world_object_initial * D;
    const double motion = max_point_motion(T * next.inverse(Eigen::Isometry), centre, radius);
    E = E_next;
    T = next;
    result.iterations = it + 1;
    if (motion <= params.convergence) {
      result.converged = true;
      break;
    }
  }
  result.T_world_object = T;
  result.correction = T * T0_inv;
  return result;
}

}  // namespace haptoscope::recognition
