#pragma once
// The parts of one database object (thesis §9.2, METHOD.md §3): each independent cumulative edge of
// the object (mesh_edges.hpp) defines a part = its edge points + the object's surface points within
// surface_distance of them; dense cloud from the fine cloud, sparse cloud from the coarse cloud, one
// FPFH per sparse point computed over the dense part cloud (the part's own surface, as a region's
// features are computed over the region's points), and T_object_part: the dense cloud's centroid
// and principal axes. Every cloud is stored in the part frame.

#include <vector>

#include "core/database/object_model.hpp"
#include "core/database/part_store.hpp"
#include "core/parts/part_params.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::parts {

// Centroid and principal axes (largest variance first, right-handed) of `points` as T_object_part.
[[nodiscard]] geometry::Pose principal_frame(const geometry::Cloud& points);

// The parts of `object_name` from its edges (object frame) and its model; part_index 0, 1, ... in
// ascending cumulative-edge id. Edges with fewer than min_edge_points points, and parts with fewer
// than min_sparse_points sparse points, are left out.
[[nodiscard]] std::vector<database::PartRecord> build_parts(const std::string& object_name,
                                                            const mapping::CumulativeEdges& edges,
                                                            const database::ObjectModel& model,
                                                            const PartBuildParams& params);

// build_parts over object_edges(mesh).
[[nodiscard]] std::vector<database::PartRecord> build_parts(const std::string& object_name,
                                                            const sim::Mesh& mesh,
                                                            const database::ObjectModel& model,
                                                            const PartBuildParams& params);

}  // namespace haptoscope::parts
