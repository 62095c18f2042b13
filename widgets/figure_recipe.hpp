#pragma once
// A figure's recipe (issue 5 §3): everything needed to re-render a figure headlessly — session (path
// and content hash), database (path and content hash), method, parameters, step, panel, the panel's
// view settings (camera, layers), size and scale. Written as JSON beside every exported figure;
// `haptoscope figure RECIPE.json` reproduces the image.

#include <nlohmann/json.hpp>
#include <string>

#include "core/common/result.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::widgets {

inline constexpr const char* kRecipeFormat = "haptoscope.figure.v1";

struct FigureRecipe {
  std::string session_path, session_hash;    // session_content_hash()
  std::string database_path, database_hash;  // database content hash
  recognition::Method method = recognition::Method::bricpsf;
  recognition::RecognitionParams params;
  int step = 0;
  std::string panel = "window";     // a panel name, or "window" for the whole viewer
  int width = 1600, height = 1000;  // at scale 1 (the image is width*scale x height*scale)
  int scale = 1;
  std::int64_t selected_id = -1;
  // What the figure is: "png" (an image of the panel or window), or for the plots panel "pdf" / "eps"
  // (vector charts, plus the CSV of their data beside) or "csv" (the data alone).
  std::string output = "png";
  nlohmann::json panel_settings = nlohmann::json::object();  // panel name -> its settings
};

// SHA-256 over the session's measurements (sensors, steps with images and poses, ground truth), not
// the file bytes: storing results in the session does not change it.
[[nodiscard]] std::string session_content_hash(const session::Session& session);

[[nodiscard]] nlohmann::json to_json(const FigureRecipe& recipe);
// Errors name the source and the field.
[[nodiscard]] Result<FigureRecipe> recipe_from_json(const nlohmann::json& j, const std::string& source);
[[nodiscard]] Result<FigureRecipe> load_recipe(const std::string& path);
[[nodiscard]] Status save_recipe(const FigureRecipe& recipe, const std::string& path);
// "png", "pdf", "eps", "csv" (the figure file types); recipe outputs and --out extensions.
[[nodiscard]] bool is_figure_output(const std::string& output);
// FILE.png -> FILE.json (the recipe beside a figure).
[[nodiscard]] std::string recipe_path_for(const std::string& figure_path);

}  // namespace haptoscope::widgets
