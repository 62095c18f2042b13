#pragma once
// Test meshes and poses for the pad / grasp simulation tests.

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/geometry/pose.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::sim::test {

// A square of side 2 * half_size centred at `center` whose front face (outward normal) is `normal`:
// two triangles wound counter-clockwise around the normal.
inline Mesh make_plane(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double half_size) {
  const Eigen::Matrix3d R = geometry::frame_with_z_axis(normal);
  const Eigen::Vector3d x = R.col(0) * half_size;
  const Eigen::Vector3d y = R.col(1) * half_size;
  Mesh m;
  m.vertices = {center - x - y, center + x - y, center + x + y, center - x + y};
  m.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  return m;
}

// A closed cylinder of the given radius around the axis through `center` along `axis`, of the given
// length, with `segments` sides; outward wound.
inline Mesh make_cylinder(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius,
                          double length, int segments) {
  const Eigen::Matrix3d R = geometry::frame_with_z_axis(axis);
  Mesh m;
  for (int k = 0; k < 2; ++k) {
    const double z = (k == 0 ? -0.5 : 0.5) * length;
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / segments;
      m.vertices.push_back(center + R * Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), z));
    }
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.push_back(center - R.col(2) * 0.5 * length);
  const int top = bottom + 1;
  m.vertices.push_back(center + R.col(2) * 0.5 * length);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(i, j, segments + j);
    m.triangles.emplace_back(i, segments + j, segments + i);
    m.triangles.emplace_back(bottom, j, i);
    m.triangles.emplace_back(top, segments + i, segments + j);
  }
  return m;
}

inline Mesh transform(const Mesh& mesh, const geometry::Pose& T) {
  Mesh out = mesh;
  for (Eigen::Vector3d& v : out.vertices) v = T * v;
  return out;
}

// A pad pose whose normal (pad z) looks down (-z world) with its foam base at height h.
inline geometry::Pose pad_facing_down(double h) {
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.0, 0.0, h);
  return T;
}

}  // namespace haptoscope::sim::test
