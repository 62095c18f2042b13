// Database build and load on the default object set (issue 3 budgets): the first 45 manifest
// objects built with 2 jobs (budget <= 60 s) against 1 job as the in-run baseline, per-stage times,
// database load (budget <= 1 s) and peak RSS (budget <= 1 GB), the load measured in a fresh process.
//
//   bench_database [--objects N] [--manifest FILE] [--keep DIR]
//   bench_database --load-only DB      (internal: the load measurement)

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/assets/manifest.hpp"
#include "core/database/database.hpp"
#include "core/database/database_build.hpp"

namespace {

using namespace haptoscope;
namespace fs = std::filesystem;

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// User + system CPU seconds of this process so far (less sensitive than wall time to other load).
double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int load_only(const std::string& path) {
  const double rss0 = peak_rss_mb();
  double best = 1e9;
  std::size_t objects = 0, features = 0;
  for (int i = 0; i < 5; ++i) {
    const double t0 = now_s();
    auto db = database::load_database(path);
    const double t = now_s() - t0;
    if (!db) {
      std::fprintf(stderr, "%s\n", db.error().message.c_str());
      return 1;
    }
    best = std::min(best, t);
    objects = db->objects.size();
    features = db->feature_index.size();
  }
  std::printf("load: %zu objects, %zu features in %.3f s (best of 5; budget <= 1 s) %s\n", objects, features,
              best, best <= 1.0 ? "OK" : "OVER BUDGET");
  std::printf("load: peak RSS %.0f MB (process start %.0f MB; budget <= 1024 MB) %s\n", peak_rss_mb(), rss0,
              peak_rss_mb() <= 1024 ? "OK" : "OVER BUDGET");
  return 0;
}

void print_stages(const char* label, const database::BuildSummary& s) {
  const auto& t = s.times;
  std::printf(
      "%s: %zu objects in %.2f s wall; stages (s, summed over objects): load %.2f reachability %.2f scan "
      "%.2f "
      "merge %.2f "
      "normals %.2f "
      "features %.2f distance field %.2f write %.2f\n",
      label, s.objects.size(), s.seconds, t.load, t.reach, t.scan, t.merge, t.normals, t.features,
      t.distance_field, t.write);
}

}  // namespace

int main(int argc, char** argv) {
  std::string manifest = assets::default_manifest_path();
  std::size_t count = 45;
  std::string keep;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--load-only" && i + 1 < argc) return load_only(argv[i + 1]);
    if (a == "--objects" && i + 1 < argc) count = std::strtoul(argv[++i], nullptr, 10);
    if (a == "--manifest" && i + 1 < argc) manifest = argv[++i];
    if (a == "--keep" && i + 1 < argc) keep = argv[++i];
  }
  auto inputs = database::inputs_from_manifest(manifest);
  if (!inputs) {
    std::fprintf(stderr, "%s\n", inputs.error().message.c_str());
    return 1;
  }
  if (inputs->size() > count) inputs->resize(count);
  double load_avg[1] = {0.0};
  if (getloadavg(load_avg, 1) == 1) std::printf("machine load average at start: %.2f\n", load_avg[0]);
  const fs::path dir = keep.empty()
                           ? fs::temp_directory_path() / ("bench_database_" + std::to_string(::getpid()))
                           : fs::path(keep);
  fs::create_directories(dir);
  const std::string db2 = (dir / "jobs2.hdb").string(), db1 = (dir / "jobs1.hdb").string();
  fs::remove(db2);
  fs::remove(db1);
  const database::DatabaseParams params;

  database::BuildOptions two;
  two.jobs = 2;
  const double cpu0 = cpu_s();
  auto s2 = database::build_database(*inputs, params, db2, two);
  const double cpu2 = cpu_s() - cpu0;
  if (!s2) {
    std::fprintf(stderr, "%s\n", s2.error().message.c_str());
    return 1;
  }
  print_stages("build, 2 jobs", *s2);
  std::printf("build, 2 jobs: %.2f s for %zu objects (budget <= 60 s for 45) %s; %zu failed\n", s2->seconds,
              s2->objects.size(),
              s2->seconds <= 60.0 * static_cast<double>(s2->objects.size()) / 45.0 ? "OK" : "OVER",
              s2->failed);
  database::BuildOptions one;
  one.jobs = 1;
  const double cpu1_0 = cpu_s();
  auto s1 = database::build_database(*inputs, params, db1, one);
  const double cpu1 = cpu_s() - cpu1_0;
  if (!s1) {
    std::fprintf(stderr, "%s\n", s1.error().message.c_str());
    return 1;
  }
  print_stages("build, 1 job (baseline)", *s1);
  std::printf(
      "speed-up 2 jobs vs 1 job: %.2fx wall; CPU %.1f s (2 jobs) vs %.1f s (1 job); same content hash: %s\n",
      s1->seconds / s2->seconds, cpu2, cpu1, s1->content_hash == s2->content_hash ? "yes" : "NO");
  // Headline: coverage of the reachable surface (the target's figure); raw: over the whole mesh.
  double min_reach = 1.0, sum_reach = 0.0, min_raw = 1.0, sum_raw = 0.0;
  std::size_t below = 0, raw_below = 0;
  for (const auto& r : s2->objects) {
    min_reach = std::min(min_reach, r.coverage_of_reachable);
    sum_reach += r.coverage_of_reachable;
    min_raw = std::min(min_raw, r.coverage);
    sum_raw += r.coverage;
    below += r.coverage_of_reachable < params.coverage_target ? 1 : 0;
    raw_below += r.coverage < params.coverage_target ? 1 : 0;
  }
  const auto n_objects = static_cast<double>(s2->objects.size());
  std::printf(
      "coverage of the reachable surface: mean %.1f %%, min %.1f %%, %zu of %zu objects below %.0f %%\n",
      100.0 * sum_reach / n_objects, 100.0 * min_reach, below, s2->objects.size(),
      100.0 * params.coverage_target);
  std::printf("raw coverage (whole mesh): mean %.1f %%, min %.1f %%, %zu of %zu objects below %.0f %%\n",
              100.0 * sum_raw / n_objects, 100.0 * min_raw, raw_below, s2->objects.size(),
              100.0 * params.coverage_target);
  for (const auto& r : s2->objects)
    if (r.coverage_of_reachable < params.coverage_target)
      std::printf("  below: %s %.1f %% of reachable (raw %.1f %%, reachable %.1f %%)\n", r.name.c_str(),
                  100.0 * r.coverage_of_reachable, 100.0 * r.coverage, 100.0 * r.reachable);
  std::printf("build: peak RSS %.0f MB (budget <= 1024 MB); file %.1f MB\n", peak_rss_mb(),
              static_cast<double>(fs::file_size(db2)) / 1e6);
  std::fflush(stdout);

  // The load in a fresh process, so that its peak RSS is the load's own.
  const pid_t child = fork();
  if (child == 0) {
    execl("/proc/self/exe", argv[0], "--load-only", db2.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (keep.empty()) fs::remove_all(dir);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}
