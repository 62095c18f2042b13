#pragma once
// Helpers for the parts tests: a closed cylinder mesh (two rims = two independent edges) and a
// synthetic part database built from plain part records.

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "core/database/database.hpp"
#include "core/parts/part_database.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::parts::testing {

// A closed cylinder along z, centred at the origin, `segments` side facets (outward normals).
inline sim::Mesh make_cylinder(double radius, double height, int segments) {
  sim::Mesh m;
  const double h = height / 2.0;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -h);
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), h);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, -h);
  const int top = bottom + 1;
  m.vertices.emplace_back(0.0, 0.0, h);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    m.triangles.emplace_back(b0, b1, t1);
    m.triangles.emplace_back(b0, t1, t0);
    m.triangles.emplace_back(top, t0, t1);
    m.triangles.emplace_back(bottom, b1, b0);
  }
  return m;
}

// A database of named objects with no geometry (for part records whose clouds are given directly).
inline database::Database named_objects(const std::vector<std::string>& names) {
  database::Database db;
  for (const auto& n : names) {
    database::DatabaseObject o;
    o.info.name = n;
    db.info.objects.push_back(o.info);
    db.objects.push_back(std::move(o));
  }
  return db;
}

// A grid of points on the plane z = 0 of the given size (part frame), every `step` metres.
inline geometry::Cloud plane_patch(double sx, double sy, double step) {
  geometry::Cloud c;
  for (double x = -sx / 2; x <= sx / 2 + 1e-12; x += step)
    for (double y = -sy / 2; y <= sy / 2 + 1e-12; y += step) c.emplace_back(x, y, 0.0);
  return c;
}

}  // namespace haptoscope::parts::testing

namespace haptoscope::parts::testing {
// The 3 x 10 cm cylinder (48 facets) as an OBJ file.
inline void write_obj_cylinder(const std::string& path) {
  const sim::Mesh m = make_cylinder(0.03, 0.10, 48);
  std::ofstream f(path);
  f.precision(17);
  for (const auto& v : m.vertices) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}
}  // namespace haptoscope::parts::testing
