#include "widgets/figure_recipe.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/database/sha256.hpp"

namespace haptoscope::widgets {

namespace {

void hash_pose(database::Sha256& h, const geometry::Pose& T) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) h.update_f64(T.matrix()(r, c));
}

}  // namespace

std::string session_content_hash(const session::Session& s) {
  database::Sha256 h;
  h.update("haptoscope.session.content.v1\n");
  h.update(s.metadata.preset + "\n" + s.metadata.strategy + "\n" + s.metadata.object + "\n");
  h.update_u64(s.metadata.seed);
  for (const auto& layout : s.sensors) {
    h.update_u64(static_cast<std::uint64_t>(layout.id));
    h.update_u64(static_cast<std::uint64_t>(layout.rows));
    h.update_u64(static_cast<std::uint64_t>(layout.cols));
    for (const auto& xy : layout.sensel_xy) {
      h.update_f64(xy.x());
      h.update_f64(xy.y());
    }
    for (double g : layout.gain) h.update_f64(g);
  }
  for (const auto& step : s.steps) {
    h.update_u64(static_cast<std::uint64_t>(step.index));
    h.update_u64(step.valid ? 1u : 0u);
    hash_pose(h, step.T_world_eef);
    for (const auto& image : step.images) {
      h.update_u64(static_cast<std::uint64_t>(image.sensor_id));
      hash_pose(h, image.T_world_sensor);
      for (float v : image.signals) h.update_f64(v);
    }
    for (const auto& p : step.free_space.points)
      for (int k = 0; k < 3; ++k) h.update_f64(p[k]);
  }
  h.update(s.ground_truth.object + "\n");
  for (const auto& T : s.ground_truth.T_world_object) hash_pose(h, T);
  return h.hex();
}

nlohmann::json to_json(const FigureRecipe& r) {
  nlohmann::ordered_json j;
  j["format"] = kRecipeFormat;
  j["session"] = r.session_path;
  j["session_hash"] = r.session_hash;
  j["database"] = r.database_path;
  j["database_hash"] = r.database_hash;
  j["method"] = recognition::to_string(r.method);
  j["params"] = nlohmann::json::parse(recognition::params_to_json(r.params));
  j["params_hash"] = recognition::params_hash(r.params);
  j["step"] = r.step;
  j["panel"] = r.panel;
  j["size"] = {r.width, r.height};
  j["scale"] = r.scale;
  j["selected_hypothesis"] = r.selected_id;
  j["output"] = r.output;
  j["panel_settings"] = r.panel_settings;
  return nlohmann::json(j);
}

Result<FigureRecipe> recipe_from_json(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& what) {
    return make_error(source, field, what);
  };
  if (!j.is_object()) return fail("", "expected a JSON object (a figure recipe)");
  if (j.value("format", std::string()) != kRecipeFormat)
    return fail("format", std::string("expected \"") + kRecipeFormat + "\"");
  FigureRecipe r;
  auto text = [&](const char* key, std::string& out, bool required) -> bool {
    if (!j.contains(key)) return !required;
    if (!j[key].is_string()) return false;
    out = j[key].get<std::string>();
    return true;
  };
  if (!text("session", r.session_path, true) || r.session_path.empty())
    return fail("session", "expected a path");
  if (!text("session_hash", r.session_hash, false)) return fail("session_hash", "expected a string");
  if (!text("database", r.database_path, true) || r.database_path.empty())
    return fail("database", "expected a path");
  if (!text("database_hash", r.database_hash, false)) return fail("database_hash", "expected a string");
  std::string method;
  if (!text("method", method, true) || !recognition::parse_method(method, r.method))
    return fail("method", "expected batch-ransac, batch-ransac-icp, bricpsf, bricpsf-movable or parts");
  if (j.contains("params")) {
    auto params = recognition::params_from_json(j["params"].dump(), source + ": params");
    if (!params) return params.error();
    r.params = *params;
  }
  if (!j.contains("step") || !j["step"].is_number_integer() || j["step"].get<int>() < 0)
    return fail("step", "expected a step number >= 0");
  r.step = j["step"].get<int>();
  if (!text("panel", r.panel, false)) return fail("panel", "expected a panel name or \"window\"");
  if (j.contains("size")) {
    const auto& s = j["size"];
    if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() || !s[1].is_number_integer() ||
        s[0].get<int>() < 16 || s[1].get<int>() < 16 || s[0].get<int>() > 8192 || s[1].get<int>() > 8192)
      return fail("size", "expected [width, height] with 16..8192 pixels each");
    r.width = s[0].get<int>();
    r.height = s[1].get<int>();
  }
  if (j.contains("scale")) {
    if (!j["scale"].is_number_integer() || j["scale"].get<int>() < 1 || j["scale"].get<int>() > 4)
      return fail("scale", "expected 1, 2, 3 or 4");
    r.scale = j["scale"].get<int>();
  }
  if (j.contains("selected_hypothesis")) {
    if (!j["selected_hypothesis"].is_number_integer())
      return fail("selected_hypothesis", "expected an id or -1");
    r.selected_id = j["selected_hypothesis"].get<std::int64_t>();
  }
  if (!text("output", r.output, false) || !is_figure_output(r.output))
    return fail("output", "expected png, pdf, eps or csv");
  if (r.output != "png" && r.panel != "plots")
    return fail("output", "pdf, eps and csv figures are of the plots panel (panel \"plots\")");
  if (j.contains("panel_settings")) {
    if (!j["panel_settings"].is_object()) return fail("panel_settings", "expected an object");
    r.panel_settings = j["panel_settings"];
  }
  return r;
}

Result<FigureRecipe> load_recipe(const std::string& path) {
  std::ifstream in(path);
  if (!in) return make_error(path, "", "cannot open the figure recipe");
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded()) return make_error(path, "", "not valid JSON");
  return recipe_from_json(j, path);
}

Status save_recipe(const FigureRecipe& recipe, const std::string& path) {
  std::ofstream out(path);
  if (!out) return make_error(path, "", "cannot write the figure recipe");
  out << to_json(recipe).dump(2) << "\n";
  if (!out) return make_error(path, "", "write failed");
  return ok_status();
}

bool is_figure_output(const std::string& output) {
  return output == "png" || output == "pdf" || output == "eps" || output == "csv";
}

std::string recipe_path_for(const std::string& figure_path) {
  return std::filesystem::path(figure_path).replace_extension(".json").string();
}

}  // namespace haptoscope::widgets
