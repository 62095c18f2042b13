#include "core/geometry/pose.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::geometry {

Pose pose_from_xyz_rpy(double x, double y, double z, double rx, double ry, double rz) {
  Pose T = Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(rz, Vec3::UnitZ()) * Eigen::AngleAxisd(ry, Vec3::UnitY()) *
                Eigen::AngleAxisd(rx, Vec3::UnitX()))
                   .toRotationMatrix();
  T.translation() = Vec3(x, y, z);
  return T;
}

std::array<double, 16> to_row_major(const Pose& T) {
  std::array<double, 16> m{};
  const Eigen::Matrix4d& M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[static_cast<std::size_t>(r * 4 + c)] = M(r, c);
  return m;
}

Pose from_row_major(const std::array<double, 16>& m) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
  Pose T = Pose::Identity();
  T.matrix() = M;
  return T;
}

bool is_valid_rigid(const Eigen::Matrix4d& m, double tol) {
  if (!m.allFinite()) return false;
  if (std::abs(m(3, 0)) > tol || std::abs(m(3, 1)) > tol || std::abs(m(3, 2)) > tol ||
      std::abs(m(3, 3) - 1.0) > tol)
    return false;
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), tol * 10)) return false;
  return R.determinant() > 0.0;
}

double rotation_angle(const Eigen::Matrix3d& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

Eigen::Matrix3d frame_with_z_axis(const Vec3& z_dir) {
  const Vec3 z = z_dir.normalized();
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 y = z.cross(helper).normalized();
  const Vec3 x = y.cross(z);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

}  // namespace haptoscope::geometry
