#pragma once
// Small procedural meshes for tests, benchmarks and the demo scene: boxes and icospheres.

#include <Eigen/Core>

#include "core/sim/mesh.hpp"

namespace haptoscope::sim {

// Axis-aligned box centred at the origin with the given side lengths (m); 12 outward-wound triangles.
[[nodiscard]] Mesh make_box(const Eigen::Vector3d& size);

// Icosphere of the given radius (m): an icosahedron subdivided `subdivisions` times
// (20 * 4^subdivisions triangles), outward-wound.
[[nodiscard]] Mesh make_icosphere(double radius, int subdivisions);

// Appends `b` to `a` (indices shifted).
void append_mesh(Mesh& a, const Mesh& b);

}  // namespace haptoscope::sim
