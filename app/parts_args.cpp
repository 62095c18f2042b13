#include "app/parts_args.hpp"

#include "app/recognition_args.hpp"

namespace haptoscope::app {

Result<parts::PartsParams> parts_params_from(const ParsedArgs& args) {
  ParsedArgs without_method = args;
  without_method.flags.erase("method");
  if (auto it = without_method.flags.find("set"); it != without_method.flags.end()) {
    // The parts' own names (part_*, parts::set_parts_param) are not recognition parameters.
    std::erase_if(it->second, [](const std::string& a) { return a.rfind("part_", 0) == 0; });
    if (it->second.empty()) without_method.flags.erase(it);
  }
  auto recognition = recognition_args_from(without_method);
  if (!recognition) return recognition.error();
  parts::PartsParams params;
  // The region filters' parameters: the parts defaults, then --params / --set on top of them.
  if (args.has("params") || args.has("set") || args.has("no-free-space")) {
    params.filter = recognition->params;
    if (!args.has("params")) {  // --set / --no-free-space alone start from the parts defaults
      params.filter = parts::PartsParams{}.filter;
      if (args.has("no-free-space")) params.filter.use_free_space = false;
      if (args.has("set"))
        for (const std::string& a : args.flags.at("set"))
          if (Status s = parts::set_parts_param(params, a); !s) return Error{"--set: " + s.error().message};
    } else if (args.has("set")) {  // --params took the recognition names; the part_* ones go here
      for (const std::string& a : args.flags.at("set"))
        if (a.rfind("part_", 0) == 0)
          if (Status s = parts::set_parts_param(params, a); !s) return Error{"--set: " + s.error().message};
    }
  }
  return params;
}

}  // namespace haptoscope::app
