#include <algorithm>

#include "core/sim/mesh.hpp"

namespace haptoscope::sim {

bool parse_units(const std::string& text, Units& out) {
  if (text == "m") {
    out = Units::m;
  } else if (text == "cm") {
    out = Units::cm;
  } else if (text == "mm") {
    out = Units::mm;
  } else {
    return false;
  }
  return true;
}

double metres_per_unit(Units units) {
  switch (units) {
    case Units::m:
      return 1.0;
    case Units::cm:
      return 0.01;
    case Units::mm:
      return 0.001;
  }
  return 1.0;
}

double triangle_area(const Mesh& mesh, std::size_t triangle) {
  const Eigen::Vector3i& f = mesh.triangles[triangle];
  const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f[0])];
  const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(f[1])];
  const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(f[2])];
  return 0.5 * (b - a).cross(c - a).norm();
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) area += triangle_area(mesh, i);
  return area;
}

Aabb bounding_box(const Mesh& mesh) {
  Aabb box;
  if (mesh.vertices.empty()) return box;
  box.lo = box.hi = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    box.lo = box.lo.cwiseMin(v);
    box.hi = box.hi.cwiseMax(v);
  }
  return box;
}

Eigen::Vector3d bounding_box_extent(const Mesh& mesh) {
  const Aabb box = bounding_box(mesh);
  return box.hi - box.lo;
}

Mesh transformed(const Mesh& mesh, const Eigen::Isometry3d& T) {
  Mesh out;
  out.triangles = mesh.triangles;
  out.vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) out.vertices.push_back(T * v);
  return out;
}

}  // namespace haptoscope::sim
