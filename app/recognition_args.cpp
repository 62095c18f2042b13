#include "app/recognition_args.hpp"

#include <string>

namespace haptoscope::app {

std::vector<FlagSpec> recognition_flag_specs() {
  return {
      {"method", true,
       "batch-ransac|batch-ransac-icp|bricpsf|bricpsf-movable (default bricpsf, bricpsf-movable for "
       "movable sessions)"},
      {"params", true,
       "FILE.json: recognition parameters (keys as in METHOD.md; missing keys keep defaults)"},
      {"set", true, "name=value: override one parameter (repeatable; applied after --params)"},
      {"no-free-space", false, "evaluate without free space (use_free_space=false)"},
  };
}

Result<RecognitionArgs> recognition_args_from(const ParsedArgs& a) {
  RecognitionArgs r;
  if (auto m = a.get("method")) {
    recognition::Method method;
    if (!recognition::parse_method(*m, method))
      return Error{"--method: expected batch-ransac, batch-ransac-icp, bricpsf or bricpsf-movable, got \"" +
                   *m + "\""};
    if (method == recognition::Method::parts)
      return Error{"--method parts: recognition by parts runs in `haptoscope run` and the viewer only"};
    r.method = method;
  }
  if (auto file = a.get("params")) {
    auto loaded = recognition::load_params(*file);
    if (!loaded) return loaded.error();
    r.params = *loaded;
  }
  if (a.has("no-free-space")) r.params.use_free_space = false;
  if (a.has("set"))
    for (const std::string& assignment : a.flags.at("set"))
      if (Status s = recognition::set_param(r.params, assignment); !s)
        return Error{"--set: " + s.error().message};
  if (Status s = recognition::validate(r.params); !s) return s.error();
  return r;
}

}  // namespace haptoscope::app
