// haptoscope view / render / figure: placeholders until the viewer lands (issue 5).
#include <cstdio>

#include "app/commands.hpp"

namespace haptoscope::app {

namespace {
int not_yet(const char* name) {
  std::fprintf(stderr, "haptoscope %s: not available in this build yet\n", name);
  return 2;
}
}  // namespace

int run_view(const std::vector<std::string>& /*args*/) { return not_yet("view"); }
int run_render(const std::vector<std::string>& /*args*/) { return not_yet("render"); }
int run_figure(const std::vector<std::string>& /*args*/) { return not_yet("figure"); }

}  // namespace haptoscope::app
