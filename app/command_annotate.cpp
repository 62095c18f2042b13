// haptoscope annotate: placeholder until the annotation layer lands (issue 7).
#include <cstdio>

#include "app/commands.hpp"

namespace haptoscope::app {

int run_annotate(const std::vector<std::string>& /*args*/) {
  std::fprintf(stderr, "haptoscope annotate: not available in this build yet\n");
  return 2;
}

}  // namespace haptoscope::app
