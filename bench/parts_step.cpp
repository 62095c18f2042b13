// One recognition-by-parts step (issue 6 budget): all regions (segmentation, the New / Modified /
// Merged region filters) and part fitting, per step of an edge-following session, against a
// database built with --parts. Budget: median <= 250 ms on this 2-core machine.
//
// Baseline in the same run: the whole-object BRICPSF step (thesis parameters, core/recognition) on
// the same session's PC_cum / PC_free and database, i.e. what one step of the method without parts
// costs here; the ratio is parts / BRICPSF (< 1: the parts step is cheaper).
//
// Also printed: the free-space cloud extraction per step of the mapping (PC_free,t) with the parts'
// parameters (1 cm cubes) and with the whole-object ones (4 cm), which the step times above exclude.
//
//   bench_parts_step --db DB --session FILE [--seed S] [--set name=value]... (parts::set_parts_param)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/engine/engine.hpp"
#include "core/engine/session_params.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/parts/part_params.hpp"
#include "core/parts/parts_session.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/session_store.hpp"

using namespace haptoscope;

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  std::string db_path, session_path;
  std::uint64_t seed = 1;
  parts::PartsParams params;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--set"))
      if (Status st = parts::set_parts_param(params, argv[i + 1]); !st)
        return std::fprintf(stderr, "--set %s: %s\n", argv[i + 1], st.error().message.c_str()), 2;
    if (!std::strcmp(argv[i], "--db")) db_path = argv[i + 1];
    if (!std::strcmp(argv[i], "--session")) session_path = argv[i + 1];
    if (!std::strcmp(argv[i], "--seed")) seed = std::stoull(argv[i + 1]);
  }
  if (db_path.empty() || session_path.empty()) {
    std::fprintf(stderr, "usage: bench_parts_step --db DB --session FILE [--seed S]\n");
    return 2;
  }
  auto session = session::read_session(session_path);
  if (!session) return std::fprintf(stderr, "%s\n", session.error().message.c_str()), 1;
  auto db = database::load_database(db_path);
  if (!db) return std::fprintf(stderr, "%s\n", db.error().message.c_str()), 1;
  const auto t_load = std::chrono::steady_clock::now();
  auto part_db = parts::load_part_database(*db, db_path);
  if (!part_db) return std::fprintf(stderr, "%s\n", part_db.error().message.c_str()), 1;
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
  std::printf("database %s: %zu objects, %zu parts (part database loaded in %.2f s)\n", db_path.c_str(),
              db->objects.size(), part_db->size(), load_s);
  std::printf("session %s: %zu steps\n\n", session_path.c_str(), session->steps.size());

  std::vector<double> ours, regions_ms, filters_ms, fitting_ms;
  std::size_t max_regions = 0;
  const Status st =
      parts::run_parts_session(*session, *part_db, params, seed, [&](const parts::PartsSessionStep& s) {
        ours.push_back(s.out.times.total_ms);
        regions_ms.push_back(s.out.times.regions_ms);
        filters_ms.push_back(s.out.times.filters_ms);
        fitting_ms.push_back(s.out.times.fitting_ms);
        max_regions = std::max(max_regions, s.out.regions.size());
      });
  if (!st) return std::fprintf(stderr, "%s\n", st.error().message.c_str()), 1;

  // Baseline: the whole-object BRICPSF step on the same maps.
  // As the engine runs `--method bricpsf` on this session (sigma_eef from the session's preset).
  const recognition::RecognitionParams rp = engine::effective_params(
      recognition::RecognitionParams{}, recognition::Method::bricpsf, session->metadata);
  const auto maps = mapping::map_session(*session, engine::mapping_params_for(rp));
  const auto part_maps = mapping::map_session(*session, engine::mapping_params_for(params.filter));
  std::vector<double> free_parts, free_base;
  for (const auto& m : part_maps) free_parts.push_back(m.free_cloud_ms);
  for (const auto& m : maps) free_base.push_back(m.free_cloud_ms);
  auto bricpsf = recognition::make_recognizer(recognition::Method::bricpsf, *db, rp, seed);
  std::vector<double> base;
  for (const auto& m : maps) {
    recognition::StepInput in;
    in.step = m.step;
    in.valid = m.valid;
    in.contact_cloud = &m.cumulative_cloud;
    in.free_cloud = &m.free_space_cloud;
    const auto t0 = std::chrono::steady_clock::now();
    (void)bricpsf->step(in, nullptr);
    base.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("%-34s %10s %10s %10s\n", "per step (ms)", "median", "p95", "max");
  const auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("%-34s %10.1f %10.1f %10.1f\n", name, percentile(v, 0.5), percentile(v, 0.95),
                v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
  };
  row("parts step (all regions + fitting)", ours);
  row("  region segmentation", regions_ms);
  row("  region filters", filters_ms);
  row("  part fitting", fitting_ms);
  row("baseline: whole-object BRICPSF", base);
  row("mapping: PC_free, parts' res_free", free_parts);
  row("mapping: PC_free, whole-object res_free", free_base);
  const double med = percentile(ours, 0.5);
  std::printf("\nregions at most %zu; budget: median <= 250 ms: %s (%.1f ms); parts / BRICPSF median %.2f\n",
              max_regions, med <= 250.0 ? "met" : "MISSED", med, med / std::max(percentile(base, 0.5), 1e-9));
  return 0;
}
