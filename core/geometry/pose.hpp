#pragma once
// Rigid transforms are named T_a_b: they map coordinates in frame b to frame a (METHOD.md).

#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace haptoscope::geometry {

using Pose = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Cloud = std::vector<Eigen::Vector3d>;

// Pose from a translation (m) and XYZ-fixed-axis rotation angles (rad): R = Rz(rz) Ry(ry) Rx(rx).
[[nodiscard]] Pose pose_from_xyz_rpy(double x, double y, double z, double rx, double ry, double rz);

// Row-major 16 values, as stored in session files and printed by --json.
[[nodiscard]] std::array<double, 16> to_row_major(const Pose& T);
[[nodiscard]] Pose from_row_major(const std::array<double, 16>& m);

// True when all entries are finite, the rotation is orthonormal within tol and the last row is 0 0 0 1.
[[nodiscard]] bool is_valid_rigid(const Eigen::Matrix4d& m, double tol = 1e-6);

// Rotation angle of R in [0, pi] (Appendix A: theta = arccos((trace(R) - 1) / 2)).
[[nodiscard]] double rotation_angle(const Eigen::Matrix3d& R);

// A rotation whose z axis is the given unit direction (x axis chosen deterministically).
[[nodiscard]] Eigen::Matrix3d frame_with_z_axis(const Vec3& z_dir);

}  // namespace haptoscope::geometry
