// Method names as typed on the command line and stored with results (recognizer.hpp).

#include <array>
#include <utility>

#include "core/recognition/recognizer.hpp"

namespace haptoscope::recognition {
namespace {

constexpr std::array<std::pair<Method, const char*>, 5> kNames{{
    {Method::batch_ransac, "batch-ransac"},
    {Method::batch_ransac_icp, "batch-ransac-icp"},
    {Method::bricpsf, "bricpsf"},
    {Method::bricpsf_movable, "bricpsf-movable"},
    {Method::parts, "parts"},
}};

}  // namespace

bool parse_method(const std::string& text, Method& out) {
  for (const auto& [method, name] : kNames)
    if (text == name) {
      out = method;
      return true;
    }
  return false;
}

const char* to_string(Method method) {
  for (const auto& [m, name] : kNames)
    if (m == method) return name;
  return "unknown";
}

}  // namespace haptoscope::recognition
