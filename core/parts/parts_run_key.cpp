#include "core/parts/parts_run_key.hpp"

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/common/stable_hash.hpp"
#include "core/database/part_store.hpp"

namespace haptoscope::parts {
namespace {

// A new member must be added to parts_params_json (else two runs differing in it share a key): these
// sizes are what the JSON below covers.
// RegionParams::edge_max_rise_given (a bool, padded to 8 bytes) is left out on purpose: the key hashes
// the threshold used, wherever it came from (parts/recording_params.hpp).
static_assert(sizeof(RegionParams) == 4 * sizeof(double) + 2 * sizeof(int),
              "RegionParams changed: update parts_params_json");
static_assert(sizeof(ExitParams) == 3 * sizeof(double), "ExitParams changed: update parts_params_json");
static_assert(sizeof(FittingParams) == 6 * sizeof(int) + 2 * sizeof(double),
              "FittingParams changed: update parts_params_json");
static_assert(sizeof(PartSearchParams) == 2 * sizeof(double),
              "PartSearchParams changed: update parts_params_json");

}  // namespace

std::string parts_params_json(const PartsParams& p) {
  nlohmann::ordered_json j;
  j["regions"] = {{"region_distance", p.regions.region_distance},
                  {"modified_share", p.regions.modified_share},
                  {"min_region_points", p.regions.min_region_points},
                  {"min_edge_points", p.regions.min_edge_points},
                  {"edge_max_rise", p.regions.edge_max_rise}};
  j["exit"] = {{"overlap_min", p.exit.overlap_min},
               {"overlap_distance", p.exit.overlap_distance},
               {"part_quality_min", p.exit.part_quality_min}};
  j["fitting"] = {{"num_samples", p.fitting.num_samples},
                  {"matches_per_region", p.fitting.matches_per_region},
                  {"attempts_per_region", p.fitting.attempts_per_region},
                  {"add_region_tries", p.fitting.add_region_tries},
                  {"thresh_translation", p.fitting.thresh_translation},
                  {"thresh_rotation", p.fitting.thresh_rotation},
                  {"max_hypotheses", p.fitting.max_hypotheses},
                  {"distinct_parts_first", p.fitting.distinct_parts_first}};
  j["search"] = {{"feature_pruning", p.search.feature_pruning},
                 {"normal_tolerance", p.search.normal_tolerance}};
  j["filter"] = nlohmann::ordered_json::parse(recognition::params_to_json(p.filter));
  return j.dump();
}

Result<std::string> part_set_identity(const std::string& database_path) {
  auto summary = database::read_parts_summary(database_path);
  if (!summary) return summary.error();
  if (summary->rows.empty())
    return make_error(database_path, "parts",
                      "the database has no parts; build them with haptoscope db build ... --out " +
                          database_path + " --parts");
  std::string text = summary->params_json + "|format " + std::to_string(summary->parts_format);
  for (const auto& row : summary->rows)
    text += "|" + row.object_name + "#" + std::to_string(row.part_index) + " " + row.kind + " " +
            std::to_string(row.edge_points) + " " + std::to_string(row.dense_points) + " " +
            std::to_string(row.sparse_points);
  return hex64(fnv1a64(text));
}

std::string parts_params_hash(const PartsParams& params, const std::string& part_set_identity) {
  return hex64(fnv1a64(parts_params_json(params) + "|parts " + part_set_identity));
}

}  // namespace haptoscope::parts
