// Free-space cloud PC_free,t (Eq 3.4) per step of recorded sessions: how many points each step has
// and how close they come to the cumulative contact cloud PC_cum,t (brute force over all pairs), the
// figure Eq 5.3's d_thresh = res_free / 2 assumes stays above d_thresh. Prints figures; asserts nothing.
// Usage: bench_free_space_counts [SESSION.hsession ...] (default: the two example sessions).

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/mapping/session_mapper.hpp"
#include "core/session/session_store.hpp"

int main(int argc, char** argv) {
  using namespace haptoscope;
  std::vector<std::string> paths(argv + 1, argv + argc);
  if (paths.empty())
    for (const char* s : {"hex_nut_ground_wuc", "cuboid_underwater_random"})
      paths.push_back(std::string(HAPTOSCOPE_SOURCE_DIR) + "/sessions/" + s + ".hsession");
  for (const std::string& path : paths) {
    auto r = session::read_session(path);
    if (!r.ok()) {
      std::fprintf(stderr, "%s\n", r.error().message.c_str());
      return 1;
    }
    const session::Session s = std::move(r).value();
    const mapping::MappingParams params;
    std::printf(
        "%s (res_free %.3f m)\n  step  PC_cum  PC_free  min dist PC_free-PC_cum (mm)  within d_thresh\n",
        path.c_str(), params.res_free);
    const std::vector<mapping::StepMaps> maps = mapping::map_session(s, params);
    for (const mapping::StepMaps& m : maps) {
      double min_d = std::numeric_limits<double>::infinity();
      int near = 0;
      for (const geometry::Vec3& q : m.free_space_cloud) {
        double d = std::numeric_limits<double>::infinity();
        for (const geometry::Vec3& p : m.cumulative_cloud) d = std::min(d, (p - q).norm());
        min_d = std::min(min_d, d);
        near += d <= 0.5 * params.res_free ? 1 : 0;
      }
      std::printf("  %4d  %6zu  %7zu  %10.1f  %6d\n", m.step, m.cumulative_cloud.size(),
                  m.free_space_cloud.size(), 1000.0 * min_d, near);
    }
  }
  return 0;
}
