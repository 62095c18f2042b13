#pragma once
// The edges of a database object from its mesh (docs/parts.md, deviation from thesis §9.2): sharp
// mesh edges (the normals of the two faces differ by more than sharp_angle) and open boundaries,
// chained into connected polylines, sampled every edge_spacing metres and merged by the cumulative-
// edge rule of §8.3 (mapping::CumulativeEdges: polylines closer than merge_distance become one edge).
// Each resulting independent cumulative edge defines one part.

#include <vector>

#include "core/mapping/cumulative_edges.hpp"
#include "core/parts/part_params.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::parts {

// The sharp-edge polylines (connected components of sharp mesh edges) as Tactile-Image-like edges in
// the object frame: samples along every sharp mesh edge, end points at the component's vertices of
// sharp degree 1 pointing away from their neighbour.
[[nodiscard]] std::vector<sensor::TactileEdge3d> sharp_edge_polylines(const sim::Mesh& mesh,
                                                                      const PartBuildParams& params);

// The polylines merged into cumulative edges (object frame), as edge following would merge them.
[[nodiscard]] mapping::CumulativeEdges object_edges(const sim::Mesh& mesh, const PartBuildParams& params);

}  // namespace haptoscope::parts
