#pragma once
// Triangle meshes for the simulator: loading through assimp with units and rescaling.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::sim {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;   // metres, object frame
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices, counter-clockwise = outward
};

enum class Units { m, cm, mm };
[[nodiscard]] bool parse_units(const std::string& text, Units& out);
[[nodiscard]] double metres_per_unit(Units units);

struct MeshLoadOptions {
  Units units = Units::m;
  double fit_max_length = 0.0;  // > 0: rescale so that the largest bounding-box side is this (m)
  bool center = true;           // move the bounding-box centre to the origin
};

struct MeshReport {
  std::vector<std::string> warnings;  // multiple parts, open edges, > 2M triangles
  std::size_t parts = 0;
  std::size_t open_edges = 0;
  double surface_area = 0.0;                         // m^2
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  // bounding-box side lengths (m)
};

struct LoadedMesh {
  Mesh mesh;
  MeshReport report;
};

// Loads OBJ, STL, PLY, OFF, glTF (anything assimp reads). Rejects unreadable, empty, NaN vertices,
// zero area, absurd size (largest side < 5 mm or > 5 m after units: a units mistake) with a message
// naming the file.
[[nodiscard]] Result<LoadedMesh> load_mesh(const std::string& path, const MeshLoadOptions& options);

[[nodiscard]] double surface_area(const Mesh& mesh);
[[nodiscard]] double triangle_area(const Mesh& mesh, std::size_t triangle);
[[nodiscard]] Eigen::Vector3d bounding_box_extent(const Mesh& mesh);

struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};
// Axis-aligned bounding box of the vertices (zero box for an empty mesh).
[[nodiscard]] Aabb bounding_box(const Mesh& mesh);

// Topology by vertex index (weld coincident vertices first, as load_mesh does):
// connected components of triangles sharing a vertex, and edges used by exactly one triangle.
[[nodiscard]] std::size_t count_parts(const Mesh& mesh);
[[nodiscard]] std::size_t count_open_edges(const Mesh& mesh);

// Merges vertices with bit-identical positions, drops triangles that use a vertex twice and vertices no
// triangle uses.
void weld_vertices(Mesh& mesh);

// The mesh with every vertex mapped by T (e.g. T_world_object).
[[nodiscard]] Mesh transformed(const Mesh& mesh, const Eigen::Isometry3d& T);

}  // namespace haptoscope::sim
