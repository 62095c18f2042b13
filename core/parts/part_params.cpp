#include "core/parts/part_params.hpp"

#include <cmath>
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

namespace {

// A boolean parts parameter: 0, 1, true or false.
Status set_bool(bool& field, const std::string& name, const std::string& value) {
  if (value == "1" || value == "true") {
    field = true;
  } else if (value == "0" || value == "false") {
    field = false;
  } else {
    return make_error("", "parameter '" + name + "'", "expected 0, 1, true or false, got '" + value + "'");
  }
  return ok_status();
}

// A number-valued parts parameter; `what` names its unit in the error ("rad", ...).
Result<double> parse_number(const std::string& name, const std::string& value, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size()) return v;
  } catch (const std::exception&) {
  }
  return make_error("", "parameter '" + name + "'", "expected a number (" + what + "), got '" + value + "'");
}

}  // namespace

Status set_parts_param(PartsParams& params, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) return make_error("", "", "'" + assignment + "': expected name=value");
  const std::string name = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  if (name == "part_feature_pruning") return set_bool(params.search.feature_pruning, name, value);
  if (name == "part_distinct_first") return set_bool(params.fitting.distinct_parts_first, name, value);
  if (name == "part_normal_tolerance") {
    const Result<double> parsed = parse_number(name, value, "rad");
    if (!parsed) return parsed.error();
    const double v = parsed.value();
    if (!(v > 0.0 && v <= M_PI))
      return make_error("", "parameter '" + name + "'", "expected a value in (0, pi] rad, got " + value);
    params.search.normal_tolerance = v;
    return ok_status();
  }
  if (name == "part_edge_max_rise") {
    const Result<double> parsed = parse_number(name, value, "compression rise; 1 keeps every edge");
    if (!parsed) return parsed.error();
    const double v = parsed.value();
    if (!(v >= 0.0) || !std::isfinite(v))
      return make_error("", "parameter '" + name + "'", "expected a finite value >= 0, got " + value);
    params.regions.edge_max_rise = v;
    params.regions.edge_max_rise_given = true;
    return ok_status();
  }
  return recognition::set_param(params.filter, assignment);
}

}  // namespace haptoscope::parts
