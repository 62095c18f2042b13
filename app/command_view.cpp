// haptoscope view [SESSION] [--db DB]: the interactive viewer (GLFW). `render` and `figure` run the
// headless renderer haptoscope-render (OSMesa, app/render/), found next to this executable: its GL
// overrides (glewInit, glXGetProcAddressARB, libOSMesa first) would break GLX in this process.

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/glfw_viewer.hpp"

namespace haptoscope::app {

namespace {

const std::vector<FlagSpec> kViewFlags = {
    {"db", true, "DB: the object database (recognition runs when a session and a database are open)"},
    {"size", true, "WxH: window size (default 1600x1000)"},
    {"help", false, "this text"},
};
constexpr const char* kViewSynopsis = "haptoscope view [SESSION] [--db DB] [--size WxH]";

std::filesystem::path self_directory() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : exe.parent_path();
}

int exec_renderer(const char* command, const std::vector<std::string>& args) {
  const std::filesystem::path renderer = self_directory() / "haptoscope-render";
  std::vector<std::string> argv_strings = {renderer.string(), command};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(renderer.c_str(), argv.data());
  std::fprintf(stderr, "haptoscope %s: cannot run the headless renderer %s (%s)\n", command, renderer.c_str(),
               std::strerror(errno));
  return 2;
}

}  // namespace

int run_view(const std::vector<std::string>& args) {
  auto parsed = parse_args(args, kViewFlags, "view");
  if (!parsed) {
    std::fprintf(stderr, "haptoscope %s\n", parsed.error().message.c_str());
    return 2;
  }
  if (parsed->has("help")) {
    std::printf("%s", usage_of(kViewSynopsis, kViewFlags).c_str());
    return 0;
  }
  if (parsed->positional.size() > 1) {
    std::fprintf(stderr, "haptoscope view: unexpected argument \"%s\"\n", parsed->positional[1].c_str());
    return 2;
  }
  ViewOptions options;
  if (!parsed->positional.empty()) options.session_path = parsed->positional[0];
  if (auto db = parsed->get("db")) options.database_path = *db;
  if (auto size = parsed->get("size")) {
    int w = 0, h = 0;
    if (std::sscanf(size->c_str(), "%dx%d", &w, &h) != 2 || w < 200 || h < 150 || w > 16384 || h > 16384) {
      std::fprintf(stderr, "haptoscope view: --size: expected WxH with 200x150..16384x16384, got \"%s\"\n",
                   size->c_str());
      return 2;
    }
    options.width = w;
    options.height = h;
  }
  if (Status s = run_glfw_viewer(options); !s) {
    std::fprintf(stderr, "haptoscope %s\n", s.error().message.c_str());
    std::fprintf(stderr,
                 "haptoscope view: without a display, render figures headlessly: haptoscope render --help\n");
    return 1;
  }
  return 0;
}

int run_render(const std::vector<std::string>& args) { return exec_renderer("render", args); }
int run_figure(const std::vector<std::string>& args) { return exec_renderer("figure", args); }

}  // namespace haptoscope::app
