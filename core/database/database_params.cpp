#include "core/database/database_params.hpp"

#include <nlohmann/json.hpp>

#include "core/database/sha256.hpp"

namespace haptoscope::database {

namespace {
using Json = nlohmann::ordered_json;
}

// FeatureParams::threads is left out: it changes speed, never the stored data.
std::string params_json(const DatabaseParams& p) {
  Json scan = {{"rays_per_side", p.scan.rays_per_side},
               {"s_objmax", p.scan.s_objmax},
               {"fov_margin", p.scan.fov_margin},
               {"jitter", p.scan.jitter},
               {"random_every", p.scan.random_every},
               {"escape_candidates", p.scan.escape_candidates},
               {"aimed_patch_radius", p.scan.aimed_patch_radius},
               {"aimed_fine_patch_radius", p.scan.aimed_fine_patch_radius},
               {"aim_tries", p.scan.aim_tries},
               {"max_iterations", p.scan.max_iterations},
               {"min_iterations", p.scan.min_iterations},
               {"patience", p.scan.patience},
               {"min_gain", p.scan.min_gain},
               {"wuc_leaf", p.scan.wuc_leaf}};
  Json j = {{"scan", scan},
            {"fine_leaf", p.fine_leaf},
            {"coarse_leaf", p.coarse_leaf},
            {"normal_radius", p.features.normal_radius},
            {"feature_radius", p.features.feature_radius},
            {"df_resolution", p.distance_field.resolution},
            {"df_margin", p.distance_field.margin},
            {"df_max_distance", p.distance_field.max_distance},
            {"coverage_distance", p.coverage_distance},
            {"coverage_samples", p.coverage_samples},
            {"coverage_target", p.coverage_target},
            {"reach_viewpoints", p.reach_viewpoints},
            {"reach_coarse_viewpoints", p.reach_coarse_viewpoints},
            {"reach_local_viewpoints", p.reach_local_viewpoints},
            {"reach_tolerance", p.reach_tolerance},
            {"reach_grow_radius", p.reach_grow_radius},
            {"seed", p.seed},
            {"max_triangles", p.max_triangles}};
  return j.dump();
}

bool parse_params_json(const std::string& text, DatabaseParams& out) {
  const Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return false;
  try {
    DatabaseParams p;
    const Json& s = j.at("scan");
    p.scan.rays_per_side = s.at("rays_per_side").get<int>();
    p.scan.s_objmax = s.at("s_objmax").get<double>();
    p.scan.fov_margin = s.at("fov_margin").get<double>();
    p.scan.jitter = s.at("jitter").get<bool>();
    p.scan.random_every = s.at("random_every").get<int>();
    p.scan.escape_candidates = s.at("escape_candidates").get<int>();
    p.scan.aimed_patch_radius = s.at("aimed_patch_radius").get<double>();
    // Files written before the field existed aimed every candidate at aimed_patch_radius.
    p.scan.aimed_fine_patch_radius = s.contains("aimed_fine_patch_radius")
                                         ? s.at("aimed_fine_patch_radius").get<double>()
                                         : p.scan.aimed_patch_radius;
    p.scan.aim_tries = s.at("aim_tries").get<int>();
    p.scan.max_iterations = s.at("max_iterations").get<int>();
    p.scan.min_iterations = s.at("min_iterations").get<int>();
    p.scan.patience = s.at("patience").get<int>();
    p.scan.min_gain = s.at("min_gain").get<double>();
    p.scan.wuc_leaf = s.at("wuc_leaf").get<double>();
    p.fine_leaf = j.at("fine_leaf").get<double>();
    p.coarse_leaf = j.at("coarse_leaf").get<double>();
    p.features.normal_radius = j.at("normal_radius").get<double>();
    p.features.feature_radius = j.at("feature_radius").get<double>();
    p.distance_field.resolution = j.at("df_resolution").get<double>();
    p.distance_field.margin = j.at("df_margin").get<double>();
    p.distance_field.max_distance = j.at("df_max_distance").get<double>();
    p.coverage_distance = j.at("coverage_distance").get<double>();
    p.coverage_samples = j.at("coverage_samples").get<int>();
    p.coverage_target = j.at("coverage_target").get<double>();
    p.reach_viewpoints = j.at("reach_viewpoints").get<int>();
    p.reach_coarse_viewpoints = j.at("reach_coarse_viewpoints").get<int>();
    p.reach_local_viewpoints = j.at("reach_local_viewpoints").get<int>();
    p.reach_tolerance = j.at("reach_tolerance").get<double>();
    // Files written before the field existed grew the reachable region by 2 reach_tolerance.
    p.reach_grow_radius =
        j.contains("reach_grow_radius") ? j.at("reach_grow_radius").get<double>() : 2.0 * p.reach_tolerance;
    p.seed = j.at("seed").get<std::uint64_t>();
    p.max_triangles = j.at("max_triangles").get<std::size_t>();
    out = p;
    return true;
  } catch (const Json::exception&) {
    return false;
  }
}

std::string params_hash(const DatabaseParams& params) { return sha256_hex(params_json(params)); }

}  // namespace haptoscope::database
