// haptoscope: command-line entry point. Subcommands share the core library with the viewer.

#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/common/version.hpp"

namespace {

constexpr const char* kUsage =
    "Haptoscope %s: tactile object recognition sessions\n"
    "\n"
    "usage: haptoscope COMMAND [ARGS]\n"
    "\n"
    "commands:\n"
    "  record           record a simulated exploration session (--help for flags)\n"
    "  session info     summarise a session file\n"
    "  session export   write the cumulative contact cloud of a step as PLY or PCD\n"
    "  db build         build or update an object database from meshes / a manifest\n"
    "  db info          summarise an object database (--json)\n"
    "  run              recognise a session's object step by step, store the results (--help for flags)\n"
    "  eval             recognition rate, pose error and step time over many sessions (--help)\n"
    "  annotate         edit a session's annotations from scripts (--help)\n"
    "  view             open the viewer on a session (also: haptoscope SESSION)\n"
    "  render           render a viewer panel of a session step headlessly to PNG\n"
    "  figure           re-render a figure from its recipe JSON\n"
    "  features study   thesis §4.1 descriptor comparison: heat maps of FPFH, PFH, SHOT, Spin Images\n"
    "  features edges   Canny + Sobel edges of a session's Tactile Images (PNG figures, cumulative edges)\n"
    "  features rank    thesis §9.1.3: mean rank of the true DB point, PC_cum vs Tactile-Image features\n"
    "  --version        print the version\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::printf(kUsage, haptoscope::kToolVersion);
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "--version") {
    std::printf("haptoscope %s\n", haptoscope::kToolVersion);
    return 0;
  }
  if (command == "record") return haptoscope::app::run_record(rest);
  if (command == "session") return haptoscope::app::run_session(rest);
  if (command == "db") return haptoscope::app::run_db(rest);
  if (command == "features") return haptoscope::app::run_features(rest);
  if (command == "run") return haptoscope::app::run_run(rest);
  if (command == "eval") return haptoscope::app::run_eval(rest);
  if (command == "annotate") return haptoscope::app::run_annotate(rest);
  if (command == "view") return haptoscope::app::run_view(rest);
  if (command == "render") return haptoscope::app::run_render(rest);
  if (command == "figure") return haptoscope::app::run_figure(rest);
  if (command.size() > 9 && command.ends_with(".hsession")) return haptoscope::app::run_view(args);
  std::fprintf(stderr, "haptoscope: unknown command \"%s\" (see: haptoscope --help)\n", command.c_str());
  return 2;
}
