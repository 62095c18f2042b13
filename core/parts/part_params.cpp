#include "core/parts/part_params.hpp"

#include <nlohmann/json.hpp>

namespace haptoscope::parts {

std::string part_params_json(const PartBuildParams& p) {
  nlohmann::ordered_json j;
  j["source"] = "mesh-sharp-edges";
  j["sharp_angle"] = p.sharp_angle;
  j["edge_spacing"] = p.edge_spacing;
  j["merge_distance"] = p.edges.merge_distance;
  j["point_leaf"] = p.edges.point_leaf;
  j["surface_distance"] = p.surface_distance;
  j["min_edge_points"] = p.min_edge_points;
  j["min_sparse_points"] = p.min_sparse_points;
  j["normal_radius"] = p.features.normal_radius;
  j["feature_radius"] = p.features.feature_radius;
  return j.dump();
}

}  // namespace haptoscope::parts
