// haptoscope-render: the headless renderer behind `haptoscope render` and `haptoscope figure`
// (issue 5 §3). No display needed: OSMesa renders into memory.
//   render SESSION --db DB --step K [--panel NAME] [--size WxH] [--scale S] [--method M]
//          [--params FILE.json] [--set name=value]... [--select ID] --out FILE.png
//   figure RECIPE.json [--out FILE.png]

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli_args.hpp"
#include "app/render/figure_output.hpp"
#include "app/render/headless_context.hpp"
#include "app/render/headless_renderer.hpp"
#include "core/parts/part_params.hpp"
#include "widgets/panel.hpp"

namespace {

using haptoscope::Error;
using haptoscope::Result;
using haptoscope::Status;
using haptoscope::app::FlagSpec;
using haptoscope::widgets::FigureRecipe;

const std::vector<FlagSpec> kRenderFlags = {
    {"db", true, "DB: the object database (required)"},
    {"step", true, "K: the step to show, 0-based (required)"},
    {"panel", true, "NAME: one panel filling the image (scene, ...), or window (default)"},
    {"size", true, "WxH: image size at scale 1 (default 1600x1000; one panel: 900x700)"},
    {"scale", true, "S: 1, 2, 3 or 4; re-renders with fonts, sizes and pixels multiplied by S (default 1)"},
    {"method", true, "batch-ransac|batch-ransac-icp|bricpsf|bricpsf-movable|parts (default: the session's)"},
    {"params", true, "FILE.json: recognition parameters (keys as in METHOD.md)"},
    {"set", true, "name=value: override one parameter (repeatable)"},
    {"select", true, "ID: the selected hypothesis (default: none, the scene shows the top-1)"},
    {"out", true,
     "FILE.png: the image; its recipe is written to FILE.json (required). --panel plots also takes "
     "FILE.pdf or FILE.eps (vector charts, their data in FILE.csv beside) or FILE.csv (the data alone)"},
    {"input", true, "SCRIPT.json: input actions played before the image is taken (widgets/input_script.hpp)"},
    {"layout", true,
     "FILE.ini: the window layout is read from and written back to FILE as the GUI does with imgui.ini "
     "(windows move and resize, Reset layout), instead of the fixed default layout"},
    {"gl", true, "osmesa|egl: the headless GL provider (default osmesa, or $HAPTOSCOPE_GL); same images"},
    {"help", false, "this text"},
};
constexpr const char* kRenderSynopsis =
    "haptoscope render SESSION --db DB --step K [--panel NAME] [--size WxH] [--scale S] [--method M] "
    "[--params FILE.json] [--set name=value]... [--select ID] --out FILE.png|.pdf|.eps|.csv";

const std::vector<FlagSpec> kFigureFlags = {
    {"out", true,
     "FILE.png|.pdf|.eps|.csv: where to write (default: the recipe's path with its output's extension)"},
    {"gl", true, "osmesa|egl: the headless GL provider (default osmesa, or $HAPTOSCOPE_GL); same images"},
    {"help", false, "this text"},
};
constexpr const char* kFigureSynopsis = "haptoscope figure RECIPE.json [--out FILE.png]";

Result<FigureRecipe> recipe_from_args(const haptoscope::app::ParsedArgs& a) {
  namespace app = haptoscope::app;
  namespace rec = haptoscope::recognition;
  FigureRecipe r;
  if (a.positional.size() != 1)
    return Error{a.positional.empty() ? "render: give one SESSION file"
                                      : "render: unexpected argument \"" + a.positional[1] + "\""};
  r.session_path = a.positional[0];
  auto db = a.get("db");
  if (!db) return Error{"render: --db DB is required"};
  r.database_path = *db;
  auto step = a.get("step");
  if (!step) return Error{"render: --step K is required"};
  auto k = app::parse_integer(*step, "step");
  if (!k) return k.error();
  if (*k < 0 || *k > 1000000) return Error{"--step: expected a step number >= 0, got " + *step};
  r.step = static_cast<int>(*k);
  if (auto p = a.get("panel")) r.panel = *p;
  if (r.panel != "window") {
    r.width = 900;
    r.height = 700;
  }
  if (auto size = a.get("size")) {
    int w = 0, h = 0;
    char extra = 0;
    if (std::sscanf(size->c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w < 16 || h < 16 || w > 8192 ||
        h > 8192)
      return Error{"--size: expected WxH with 16..8192 pixels each, got \"" + *size + "\""};
    r.width = w;
    r.height = h;
  }
  if (auto s = a.get("scale")) {
    auto v = app::parse_integer(*s, "scale");
    if (!v) return v.error();
    if (*v < 1 || *v > 4) return Error{"--scale: expected 1, 2, 3 or 4, got " + *s};
    r.scale = static_cast<int>(*v);
  }
  if (r.width * r.scale > 16384 || r.height * r.scale > 16384)
    return Error{"--size x --scale: at most 16384 pixels per side"};
  if (auto m = a.get("method"))
    if (!rec::parse_method(*m, r.method))
      return Error{
          "--method: expected batch-ransac, batch-ransac-icp, bricpsf, bricpsf-movable or parts, got \"" +
          *m + "\""};
  // parts: the region filters' defaults (docs/parts.md), as `haptoscope run --method parts`.
  if (r.method == rec::Method::parts) r.params = haptoscope::parts::PartsParams{}.filter;
  if (auto file = a.get("params")) {
    auto loaded = rec::load_params(*file);
    if (!loaded) return loaded.error();
    r.params = *loaded;
  }
  if (a.has("set"))
    for (const std::string& assignment : a.flags.at("set"))
      if (Status s = rec::set_param(r.params, assignment); !s) return Error{"--set: " + s.error().message};
  if (auto id = a.get("select")) {
    auto v = app::parse_integer(*id, "select");
    if (!v) return v.error();
    r.selected_id = *v;
  }
  return r;
}

int report(const Result<haptoscope::app::RenderOutcome>& outcome) {
  if (!outcome) {
    std::fprintf(stderr, "haptoscope %s\n", outcome.error().message.c_str());
    return 1;
  }
  std::printf("wrote %s (%dx%d)%s%s%s%s\n", outcome->png_path.c_str(), outcome->width, outcome->height,
              outcome->csv_path.empty() || outcome->csv_path == outcome->png_path ? "" : ", its data ",
              outcome->csv_path == outcome->png_path ? "" : outcome->csv_path.c_str(),
              outcome->recipe_path.empty() ? "" : " and its recipe ", outcome->recipe_path.c_str());
  for (const std::string& r : outcome->export_recipes)
    std::printf("export: wrote the recipe %s (haptoscope figure %s renders it)\n", r.c_str(), r.c_str());
  return 0;
}

int run_render(const std::vector<std::string>& args) {
  auto parsed = haptoscope::app::parse_args(args, kRenderFlags, "render");
  if (!parsed) {
    std::fprintf(stderr, "haptoscope %s\n", parsed.error().message.c_str());
    return 2;
  }
  if (parsed->has("help")) {
    std::printf("%s", haptoscope::app::usage_of(kRenderSynopsis, kRenderFlags).c_str());
    std::printf("\npanels: window");
    for (const auto& p : haptoscope::widgets::panels()) std::printf(", %s", p.name);
    std::printf("\n");
    return 0;
  }
  auto recipe = recipe_from_args(*parsed);
  if (!recipe) {
    std::fprintf(stderr, "haptoscope %s\n", recipe.error().message.c_str());
    return 2;
  }
  auto out = parsed->get("out");
  if (!out) {
    std::fprintf(stderr, "haptoscope render: --out FILE.png is required\n");
    return 2;
  }
  auto output = haptoscope::app::figure_output_of(*out, recipe->panel);
  if (!output) {
    std::fprintf(stderr, "haptoscope render: %s\n", output.error().message.c_str());
    return 2;
  }
  recipe->output = *output;
  haptoscope::app::RenderRequest request{*recipe, *out};
  request.session_method = !parsed->has("method");
  if (auto script = parsed->get("input")) request.input_script = *script;
  if (auto layout = parsed->get("layout")) request.layout_file = *layout;
  return report(haptoscope::app::render_recipe(std::move(request)));
}

int run_figure(const std::vector<std::string>& args) {
  auto parsed = haptoscope::app::parse_args(args, kFigureFlags, "figure");
  if (!parsed) {
    std::fprintf(stderr, "haptoscope %s\n", parsed.error().message.c_str());
    return 2;
  }
  if (parsed->has("help")) {
    std::printf("%s", haptoscope::app::usage_of(kFigureSynopsis, kFigureFlags).c_str());
    return 0;
  }
  if (parsed->positional.size() != 1) {
    std::fprintf(stderr, "haptoscope figure: give one RECIPE.json\n");
    return 2;
  }
  const std::string recipe_path = parsed->positional[0];
  auto recipe = haptoscope::widgets::load_recipe(recipe_path);
  if (!recipe) {
    std::fprintf(stderr, "haptoscope figure: %s\n", recipe.error().message.c_str());
    return 2;
  }
  std::string out = parsed->get("out").value_or(
      std::filesystem::path(recipe_path).replace_extension("." + recipe->output).string());
  auto output = haptoscope::app::figure_output_of(out, recipe->panel);
  if (!output) {
    std::fprintf(stderr, "haptoscope figure: %s\n", output.error().message.c_str());
    return 2;
  }
  recipe->output = *output;
  const bool write_recipe = haptoscope::widgets::recipe_path_for(out) != recipe_path;
  haptoscope::app::RenderRequest request{*recipe, out};
  request.check_hashes = true;
  request.write_recipe = write_recipe;
  return report(haptoscope::app::render_recipe(std::move(request)));
}

}  // namespace

// --gl NAME (or $HAPTOSCOPE_GL): the other provider is the executable next to this one
// (haptoscope-render: OSMesa, haptoscope-render-egl: EGL); run it with the same arguments. Returns
// the exit code of a failure; on success execv does not return.
int run_other_provider(const std::string& gl, const std::vector<std::string>& args) {
  if (gl != "osmesa" && gl != "egl") {
    std::fprintf(stderr, "haptoscope: --gl: expected osmesa or egl, got \"%s\"\n", gl.c_str());
    return 2;
  }
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const auto other = self.parent_path() / (gl == "egl" ? "haptoscope-render-egl" : "haptoscope-render");
  std::vector<std::string> argv_strings = {other.string()};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::setenv("HAPTOSCOPE_GL", gl.c_str(), 1);
  ::execv(other.c_str(), argv.data());
  std::fprintf(stderr, "haptoscope: --gl %s: cannot run %s (%s)\n", gl.c_str(), other.c_str(),
               std::strerror(errno));
  return 2;
}

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string gl = std::getenv("HAPTOSCOPE_GL") ? std::getenv("HAPTOSCOPE_GL") : "";
  for (std::size_t i = 0; i < args.size(); ++i) {  // --gl NAME / --gl=NAME, taken out of the arguments
    if (args[i] == "--gl" && i + 1 < args.size()) {
      gl = args[i + 1];
      args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
      break;
    }
    if (args[i].rfind("--gl=", 0) == 0) {
      gl = args[i].substr(5);
      args.erase(args.begin() + static_cast<long>(i));
      break;
    }
  }
  if (!gl.empty() && gl != haptoscope::app::headless_provider()) return run_other_provider(gl, args);
  if (args.empty()) {
    std::fprintf(stderr, "usage: haptoscope-render render|figure ARGS (see haptoscope render --help)\n");
    return 2;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "render") return run_render(rest);
  if (command == "figure") return run_figure(rest);
  std::fprintf(stderr, "haptoscope-render: unknown command \"%s\" (render or figure)\n", command.c_str());
  return 2;
}
