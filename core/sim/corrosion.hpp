#pragma once
// The "corroded" scenario (METHOD.md §10): the object's surface is partly removed, worn around its
// edges, while the database keeps the intact model.

#include <cstdint>

#include "core/sim/mesh.hpp"

namespace haptoscope::sim {

struct CorrosionParams {
  double patch_radius = 0.008;          // m: radius of one worn patch
  double radius_jitter = 0.3;           // each patch radius is uniform in [(1 - jitter), 1] * patch_radius
  double edge_share = 0.3;              // share of the sharp-edge length covered by patches
  double sharp_angle_deg = 30.0;        // an edge is sharp when its dihedral angle exceeds this
  double centre_offset = 0.25;          // patch centres move off the edge by up to this * patch_radius
  double smooth_area_share = 0.1;       // no sharp edges (sphere): patches anywhere covering ~this share
  std::size_t max_triangles = 4000000;  // refinement stops subdividing beyond this many triangles
};

// Removes triangles in random round patches centred near sharp edges (anywhere when there are none).
// Large triangles are subdivided first (edges <= patch_radius / 2) so that patches are round. The
// same mesh, params and seed give the same result.
[[nodiscard]] Mesh corrode(const Mesh& mesh, const CorrosionParams& params, std::uint64_t seed);

// Sharp edges of a (welded) mesh as vertex-index pairs: dihedral angle above `angle_deg`, or open.
[[nodiscard]] std::vector<Eigen::Vector2i> sharp_edges(const Mesh& mesh, double angle_deg);

}  // namespace haptoscope::sim
