#pragma once
// Helpers for the parts tests: a closed cylinder mesh (two rims = two independent edges), a synthetic
// part database built from plain part records, and one straight edge with a cloud around it.

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "core/database/database.hpp"
#include "core/parts/part_database.hpp"
#include "core/parts/regions.hpp"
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

// One straight cumulative edge along x (21 points 2 mm apart, an end point at each end) and a 60-point
// cloud along it, point i at x = 1 mm * i: every third point 2 mm from the edge, the others 5 cm away,
// so that one region segments the near ones. With the region parameters that make it a region.
struct StraightEdgeScene {
  mapping::CumulativeEdges edges;
  geometry::Cloud cloud;
  RegionParams params;
};

inline StraightEdgeScene straight_edge_scene() {
  StraightEdgeScene s;
  sensor::TactileEdge3d e;
  for (int i = 0; i <= 20; ++i) {
    e.points.emplace_back(0.002 * i, 0.0, 0.0);
    e.sensels.push_back(i);
  }
  e.end_points.push_back({0, e.points.front(), Eigen::Vector3d(-1, 0, 0), false});
  e.end_points.push_back({20, e.points.back(), Eigen::Vector3d(1, 0, 0), false});
  s.edges.add({e}, 0);
  for (int i = 0; i < 60; ++i) s.cloud.emplace_back(0.001 * i, i % 3 == 0 ? 0.002 : 0.05, 0.0);
  s.params.min_edge_points = 1;
  s.params.min_region_points = 1;
  return s;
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
