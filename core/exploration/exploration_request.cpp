#include "core/exploration/exploration_request.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace haptoscope::exploration {

namespace {

constexpr const char* kKey = "request=";

bool parse_double(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}

}  // namespace

std::string format_request(const ExplorationRequest& request) {
  char buf[160];
  if (request.kind == ExplorationRequest::Kind::explore_region) {
    std::snprintf(buf, sizeof buf, "%sexplore-region:%d", kKey, request.region);
  } else {
    std::snprintf(buf, sizeof buf, "%sgo-to-point:%.6g,%.6g,%.6g", kKey, request.point.x(), request.point.y(),
                  request.point.z());
  }
  return buf;
}

std::optional<ExplorationRequest> parse_request(const std::string& action) {
  std::stringstream fields(action);
  std::string field;
  while (std::getline(fields, field, ';')) {
    if (field.rfind(kKey, 0) != 0) continue;
    const std::string body = field.substr(std::string(kKey).size());
    const std::size_t colon = body.find(':');
    if (colon == std::string::npos) return std::nullopt;
    const std::string kind = body.substr(0, colon), value = body.substr(colon + 1);
    ExplorationRequest r;
    if (kind == "explore-region") {
      double id = 0.0;
      if (!parse_double(value, id) || id < 0 || id != std::floor(id) || id > 1e9) return std::nullopt;
      r.kind = ExplorationRequest::Kind::explore_region;
      r.region = static_cast<int>(id);
      return r;
    }
    if (kind == "go-to-point") {
      std::vector<double> xyz;
      std::stringstream parts(value);
      std::string part;
      while (std::getline(parts, part, ',')) {
        double v = 0.0;
        if (!parse_double(part, v)) return std::nullopt;
        xyz.push_back(v);
      }
      if (xyz.size() != 3) return std::nullopt;
      r.kind = ExplorationRequest::Kind::go_to_point;
      r.point = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
      return r;
    }
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace haptoscope::exploration
