// haptoscope db build | db info: object databases (thesis §4.2, docs/database.md).

#include <unistd.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "core/assets/manifest.hpp"
#include "core/database/database.hpp"
#include "core/database/database_build.hpp"
#include "core/database/part_store.hpp"
#include "core/parts/part_db_build.hpp"

namespace haptoscope::app {

namespace {

using database::BuildProgress;
using database::ObjectReport;
using database::ObjectStatus;

const std::vector<FlagSpec> kBuildFlags = {
    {"manifest", true, "FILE: assets manifest (default assets/manifest.json when no meshes are given)"},
    {"units", true, "m|cm|mm: units of the mesh files given as arguments (default m)"},
    {"fit-max-length", true, "L: rescale those meshes so their largest side is L metres"},
    {"jobs", true, "N: objects built in parallel (default 2)"},
    {"out", true, "DB: the database file to write or update (required)"},
    {"quiet", false, "no progress, only the summary"},
    {"parts", false, "also build the part database (thesis 9.2, docs/parts.md) into DB's parts table"},
    {"help", false, "this text"},
};
constexpr const char* kBuildSynopsis =
    "haptoscope db build [--manifest FILE] [MESH_OR_DIR...] [--units m|cm|mm] [--fit-max-length L] [--jobs "
    "N] "
    "--out DB [--parts]";

const std::vector<FlagSpec> kInfoFlags = {
    {"json", false, "print one JSON object instead of text"},
    {"help", false, "this text"},
};

const char* const kStages[] = {"hash",    "load",     "reachability",   "scan", "merge",
                               "normals", "features", "distance field", "write"};
constexpr int kStageCount = 9;

int stage_index(const std::string& s) {
  for (int i = 0; i < kStageCount; ++i)
    if (s == kStages[i]) return i;
  return 0;
}

// Progress display: on a terminal one status line (a bar per object being built) redrawn with \r
// and a line per finished object; otherwise one line per stage.
class ProgressPrinter {
 public:
  ProgressPrinter(std::size_t total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(1) != 0) {}

  void operator()(const BuildProgress& p) {
    if (quiet_) return;
    if (p.stage == "done") {
      active_.erase(p.object);
      ++finished_;
      if (tty_) std::printf("\r\033[K");
      const ObjectReport& r = *p.report;
      std::printf("[%zu/%zu] %-24s %s", finished_, total_, r.name.c_str(), database::to_string(r.status));
      if (r.status != ObjectStatus::failed)
        std::printf(
            "  %zu fine, %zu coarse points, coverage %.1f %% of the reachable surface (raw %.1f %%, "
            "reachable "
            "%.1f %%)",
            r.fine, r.coarse, 100.0 * r.coverage_of_reachable, 100.0 * r.coverage, 100.0 * r.reachable);
      else
        std::printf("  %s", r.error.c_str());
      std::printf("\n");
      if (tty_) redraw();
    } else if (tty_) {
      if (p.stage != "hash") active_[p.object] = {p.name, p.stage};
      redraw();
    } else if (p.stage != "hash") {
      std::printf("  %s: %s\n", p.name.c_str(), p.stage.c_str());
    }
    std::fflush(stdout);
  }

 private:
  void redraw() {
    std::string line;
    for (const auto& [i, a] : active_) {
      const int k = stage_index(a.second);
      std::string bar(kStageCount - 1, '.');
      for (int j = 0; j < k; ++j) bar[static_cast<std::size_t>(j)] = '#';
      line += (line.empty() ? "" : "  ") + a.first + " [" + bar + "] " + a.second;
    }
    if (line.size() > 150) line.resize(150);
    std::printf("\r\033[K%s", line.c_str());
  }

  std::size_t total_, finished_ = 0;
  bool quiet_, tty_;
  std::map<std::size_t, std::pair<std::string, std::string>> active_;
};

// What the three coverage columns mean (docs/database.md, "Coverage").
void print_coverage_legend(double coverage_target) {
  std::printf(
      "coverage: share of the reachable surface within 2 mm of a scanned point (target %.0f %%); raw cov.: "
      "the "
      "same over the whole mesh, hidden surface included; reachable: share of the mesh area visible from "
      "outside\n",
      100.0 * coverage_target);
}

void print_summary(const database::BuildSummary& s, double coverage_target) {
  std::printf("\n%-24s %9s %8s %9s %9s %9s %9s %8s  %s\n", "object", "fine", "coarse", "features", "coverage",
              "raw cov.", "reachable", "time s", "status");
  for (const ObjectReport& r : s.objects) {
    if (r.status == ObjectStatus::failed) {
      std::printf("%-24s %9s %8s %9s %9s %9s %9s %8.2f  FAILED %s\n", r.name.c_str(), "-", "-", "-", "-", "-",
                  "-", r.seconds, r.error.c_str());
      continue;
    }
    const bool low = r.coverage_of_reachable < coverage_target;
    std::printf("%-24s %9zu %8zu %9zu %8.1f%% %8.1f%% %8.1f%% %8.2f  %s%s\n", r.name.c_str(), r.fine,
                r.coarse, r.features, 100.0 * r.coverage_of_reachable, 100.0 * r.coverage,
                100.0 * r.reachable, r.seconds, database::to_string(r.status), low ? " (below target)" : "");
  }
  print_coverage_legend(coverage_target);
  const database::StageTimes& t = s.times;
  std::printf("\n%zu built, %zu unchanged, %zu failed, %zu dropped in %.1f s -> %s\n", s.built, s.unchanged,
              s.failed, s.dropped, s.seconds, s.path.c_str());
  if (s.built > 0)
    std::printf(
        "stage times (s, summed over objects): load %.2f  reachability %.2f  scan %.2f  merge %.2f  normals "
        "%.2f  features %.2f  distance field %.2f  write %.2f\n",
        t.load, t.reach, t.scan, t.merge, t.normals, t.features, t.distance_field, t.write);
  std::printf("content hash %s\n", s.content_hash.c_str());
  // The target is checked on the reachable surface: a warning, not an error (docs/database.md).
  for (const ObjectReport& r : s.objects)
    if (r.status != ObjectStatus::failed && r.coverage_of_reachable < coverage_target)
      std::printf(
          "warning: %s: coverage of the reachable surface %.1f %% is below the %.0f %% target (raw coverage "
          "%.1f "
          "%%, reachable %.1f %%)\n",
          r.name.c_str(), 100.0 * r.coverage_of_reachable, 100.0 * coverage_target, 100.0 * r.coverage,
          100.0 * r.reachable);
}

// --parts: the parts of every object from its mesh (docs/parts.md), written into the parts table.
int build_parts(const std::string& out, const std::vector<database::BuildInput>& inputs, bool quiet) {
  const parts::PartBuildParams params;
  if (!quiet)
    std::printf("\n%-24s %6s %6s %9s %8s %8s\n", "object", "edges", "parts", "dense", "sparse", "time s");
  auto reports = parts::build_database_parts(out, inputs, params, [&](const parts::PartsBuildReport& r) {
    if (!quiet)
      std::printf("%-24s %6zu %6zu %9zu %8zu %8.2f\n", r.object.c_str(), r.edges, r.parts, r.dense, r.sparse,
                  r.seconds);
    std::fflush(stdout);
  });
  if (!reports) {
    std::fprintf(stderr, "haptoscope: db build --parts failed: %s\n", reports.error().message.c_str());
    return 1;
  }
  std::size_t n = 0;
  for (const auto& r : *reports) n += r.parts;
  std::printf("%zu parts of %zu objects -> %s (parts table)\n", n, reports->size(), out.c_str());
  return 0;
}

int run_build(const std::vector<std::string>& args) {
  auto a = parse_args(args, kBuildFlags, "db build");
  if (!a) {
    std::fprintf(stderr, "haptoscope %s\n", a.error().message.c_str());
    return 2;
  }
  if (a->has("help")) {
    std::printf("%s", usage_of(kBuildSynopsis, kBuildFlags).c_str());
    return 0;
  }
  const auto fail = [](const std::string& m) {
    std::fprintf(stderr, "haptoscope: %s\n", m.c_str());
    return 2;
  };
  auto out = a->get("out");
  if (!out) return fail("db build: --out DB is required");
  std::string units = "m";
  if (auto u = a->get("units")) {
    sim::Units parsed;
    if (!sim::parse_units(*u, parsed)) return fail("--units: expected m, cm or mm, got \"" + *u + "\"");
    units = *u;
  }
  double fit = 0.0;
  if (auto f = a->get("fit-max-length")) {
    auto v = parse_double(*f, "fit-max-length");
    if (!v) return fail(v.error().message);
    if (*v <= 0.0 || *v > 1.0) return fail("--fit-max-length: expected metres in (0, 1], got " + *f);
    fit = *v;
  }
  database::BuildOptions options;
  if (auto j = a->get("jobs")) {
    auto v = parse_integer(*j, "jobs");
    if (!v) return fail(v.error().message);
    if (*v < 1 || *v > 64) return fail("--jobs: expected 1..64, got " + *j);
    options.jobs = static_cast<int>(*v);
  }
  std::vector<database::BuildInput> inputs;
  if (a->has("manifest") || a->positional.empty()) {
    const std::string manifest = a->get("manifest").value_or(assets::default_manifest_path());
    auto m = database::inputs_from_manifest(manifest);
    if (!m) return fail(m.error().message);
    inputs = std::move(*m);
  }
  if (!a->positional.empty()) {
    auto m = database::inputs_from_paths(a->positional, units, fit);
    if (!m) return fail(m.error().message);
    inputs.insert(inputs.end(), m->begin(), m->end());
  }
  if (inputs.empty()) return fail("db build: no objects to build");

  const database::DatabaseParams params;
  std::printf("building %zu objects with %d job%s -> %s\n", inputs.size(), options.jobs,
              options.jobs == 1 ? "" : "s", out->c_str());
  std::fflush(stdout);
  ProgressPrinter printer(inputs.size(), a->has("quiet"));
  options.progress = [&](const BuildProgress& p) { printer(p); };
  auto summary = database::build_database(inputs, params, *out, options);
  if (!summary) {
    std::fprintf(stderr, "haptoscope: db build failed: %s\n", summary.error().message.c_str());
    return 1;
  }
  print_summary(*summary, params.coverage_target);
  if (summary->failed > 0) {
    for (const ObjectReport& r : summary->objects)
      if (r.status == ObjectStatus::failed) std::fprintf(stderr, "haptoscope: %s\n", r.error.c_str());
    std::fprintf(stderr, "haptoscope: %zu of %zu objects failed (the others are in %s)\n", summary->failed,
                 summary->objects.size(), out->c_str());
    return 1;
  }
  if (a->has("parts")) return build_parts(*out, inputs, a->has("quiet"));
  return 0;
}

nlohmann::ordered_json info_json(const database::DatabaseInfo& info) {
  nlohmann::ordered_json j;
  j["path"] = info.path;
  j["format_version"] = info.format_version;
  j["tool_version"] = info.tool_version;
  j["content_hash"] = info.content_hash;
  j["params_hash"] = info.params_hash;
  j["params"] = nlohmann::ordered_json::parse(info.params_json, nullptr, false);
  j["objects"] = nlohmann::ordered_json::array();
  for (const database::ObjectInfo& o : info.objects) {
    nlohmann::ordered_json x;
    x["name"] = o.name;
    x["source"] = o.source;
    x["licence"] = o.licence;
    x["mesh_path"] = o.mesh_path;
    x["units"] = o.units;
    x["tags"] = o.tags;
    x["extent_m"] = {o.extent.x(), o.extent.y(), o.extent.z()};
    x["surface_area_m2"] = o.surface_area;
    x["triangles"] = o.triangles;
    x["fine_points"] = o.fine_count;
    x["coarse_points"] = o.coarse_count;
    x["features"] = o.feature_count;
    x["coverage"] = o.coverage;
    x["reachable"] = o.reachable;
    x["coverage_of_reachable"] = o.coverage_of_reachable;
    x["scan_iterations"] = o.scan_iterations;
    x["input_hash"] = o.input_hash;
    x["model_hash"] = o.model_hash;
    x["timings_s"] = {{"load", o.times.load},
                      {"reachability", o.times.reach},
                      {"scan", o.times.scan},
                      {"merge", o.times.merge},
                      {"normals", o.times.normals},
                      {"features", o.times.features},
                      {"distance_field", o.times.distance_field},
                      {"write", o.times.write}};
    j["objects"].push_back(x);
  }
  return j;
}

// The parts table (docs/parts.md): one row per part, or an empty list for a database without parts.
nlohmann::ordered_json parts_json(const database::PartsSummary& summary) {
  nlohmann::ordered_json j;
  j["params"] = summary.params_json.empty()
                    ? nlohmann::ordered_json(nullptr)
                    : nlohmann::ordered_json::parse(summary.params_json, nullptr, false);
  j["parts"] = nlohmann::ordered_json::array();
  for (const auto& r : summary.rows)
    j["parts"].push_back({{"object", r.object_name},
                          {"part_index", r.part_index},
                          {"kind", r.kind},
                          {"edge_points", r.edge_points},
                          {"dense_points", r.dense_points},
                          {"sparse_points", r.sparse_points}});
  return j;
}

int run_info(const std::vector<std::string>& args) {
  auto a = parse_args(args, kInfoFlags, "db info");
  if (!a) {
    std::fprintf(stderr, "haptoscope %s\n", a.error().message.c_str());
    return 2;
  }
  if (a->has("help") || a->positional.size() != 1) {
    std::printf("%s", usage_of("haptoscope db info DB [--json]", kInfoFlags).c_str());
    return a->has("help") ? 0 : 2;
  }
  auto info = database::read_database_info(a->positional[0]);
  if (!info) {
    std::fprintf(stderr, "haptoscope: %s\n", info.error().message.c_str());
    return 1;
  }
  auto parts = database::read_parts_summary(a->positional[0]);
  if (!parts) {
    std::fprintf(stderr, "haptoscope: %s\n", parts.error().message.c_str());
    return 1;
  }
  if (a->has("json")) {
    nlohmann::ordered_json j = info_json(*info);
    j["parts"] = parts_json(*parts);
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("database      %s (format %d, built by haptoscope %s)\n", info->path.c_str(),
              info->format_version, info->tool_version.c_str());
  std::printf("content hash  %s\nparams hash   %s\nparameters    %s\n\n", info->content_hash.c_str(),
              info->params_hash.c_str(), info->params_json.c_str());
  std::printf("%-24s %-28s %-20s %8s %7s %8s %9s %9s %9s\n", "object", "source", "extent (cm)", "fine",
              "coarse", "features", "coverage", "raw cov.", "reachable");
  std::size_t fine = 0, features = 0;
  for (const database::ObjectInfo& o : info->objects) {
    char extent[64];
    std::snprintf(extent, sizeof extent, "%.1f x %.1f x %.1f", 100 * o.extent.x(), 100 * o.extent.y(),
                  100 * o.extent.z());
    std::string source = o.source.size() > 28 ? o.source.substr(0, 25) + "..." : o.source;
    std::printf("%-24s %-28s %-20s %8zu %7zu %8zu %8.1f%% %8.1f%% %8.1f%%\n", o.name.c_str(), source.c_str(),
                extent, o.fine_count, o.coarse_count, o.feature_count, 100.0 * o.coverage_of_reachable,
                100.0 * o.coverage, 100.0 * o.reachable);
    fine += o.fine_count;
    features += o.feature_count;
  }
  print_coverage_legend(info->params.coverage_target);
  std::printf("\n%zu objects, %zu fine points, %zu features\n", info->objects.size(), fine, features);
  if (parts->rows.empty()) {
    std::printf("parts: none (haptoscope db build ... --out %s --parts builds them)\n", info->path.c_str());
    return 0;
  }
  std::printf("\n%-28s %-6s %8s %8s %8s\n", "part", "kind", "edge", "dense", "sparse");
  for (const auto& r : parts->rows)
    std::printf("%-28s %-6s %8zu %8zu %8zu\n", (r.object_name + "#" + std::to_string(r.part_index)).c_str(),
                r.kind.c_str(), r.edge_points, r.dense_points, r.sparse_points);
  std::printf("%zu parts; parameters %s\n", parts->rows.size(), parts->params_json.c_str());
  return 0;
}

}  // namespace

int run_db(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "build") return run_build({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "info") return run_info({args.begin() + 1, args.end()});
  std::fprintf(
      stderr,
      "usage: haptoscope db build [--manifest FILE] [MESH_OR_DIR...] --out DB | db info DB [--json]\n");
  return 2;
}

}  // namespace haptoscope::app
