#include "core/recognition/arun.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace haptoscope::recognition {

RigidFit fit_rigid_transform(std::span<const geometry::Vec3> source, std::span<const geometry::Vec3> target,
                             double degenerate_tol) {
  RigidFit fit;
  if (source.size() != target.size()) {
    fit.status = RigidFitStatus::size_mismatch;
    return fit;
  }
  if (source.size() < 3) {
    fit.status = RigidFitStatus::too_few_points;
    return fit;
  }
  const double n = static_cast<double>(source.size());
  geometry::Vec3 cs = geometry::Vec3::Zero();
  geometry::Vec3 ct = geometry::Vec3::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    cs += source[i];
    ct += target[i];
  }
  cs /= n;
  ct /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // sum (s_i - cs)(t_i - ct)^T
  for (std::size_t i = 0; i < source.size(); ++i)
    H.noalias() += (source[i] - cs) * (target[i] - ct).transpose();

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(0) > 0.0) || s(1) <= degenerate_tol * s(0)) {
    fit.status = RigidFitStatus::degenerate;
    return fit;
  }
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  // Reflection fix: R = V diag(1, 1, det(V U^T)) U^T is the closest proper rotation.
  Eigen::Vector3d d(1.0, 1.0, (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  const Eigen::Matrix3d R = V * d.asDiagonal() * U.transpose();

  fit.T_target_source.linear() = R;
  fit.T_target_source.translation() = ct - R * cs;
  double sq = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i)
    sq += (fit.T_target_source * source[i] - target[i]).squaredNorm();
  fit.rmse = std::sqrt(sq / n);
  return fit;
}

const char* to_string(RigidFitStatus status) {
  switch (status) {
    case RigidFitStatus::ok:
      return "ok";
    case RigidFitStatus::size_mismatch:
      return "source and target sizes differ";
    case RigidFitStatus::too_few_points:
      return "fewer than 3 correspondences";
    case RigidFitStatus::degenerate:
      return "degenerate (collinear or coincident points)";
  }
  return "unknown";
}

}  // namespace haptoscope::recognition
