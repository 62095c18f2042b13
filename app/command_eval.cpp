// haptoscope eval: placeholder until the evaluation command lands (issue 4).
#include <cstdio>

#include "app/commands.hpp"

namespace haptoscope::app {

int run_eval(const std::vector<std::string>& /*args*/) {
  std::fprintf(stderr, "haptoscope eval: not available in this build yet\n");
  return 2;
}

}  // namespace haptoscope::app
