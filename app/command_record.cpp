// haptoscope record: a simulated exploration session written step by step to a .hsession file.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/record_parts_feedback.hpp"
#include "core/assets/manifest.hpp"
#include "core/recording/recorder.hpp"

namespace haptoscope::app {

namespace {

const std::vector<FlagSpec> kRecordFlags = {
    {"mesh", true, "FILE: object mesh (OBJ, STL, PLY, OFF, glTF)"},
    {"units", true, "m|cm|mm: units of the mesh file (default m)"},
    {"fit-max-length", true, "L: rescale the mesh so its largest side is L metres"},
    {"object", true, "NAME: object from the assets manifest instead of --mesh"},
    {"manifest", true, "FILE: assets manifest for --object (default assets/manifest.json)"},
    {"preset", true, "ground|underwater|deep-sea|movable|corroded (required)"},
    {"strategy", true, "random-grasps|wuc|edge-following (default wuc; edge-following: one hi-res sensor)"},
    {"steps", true, "N: exploration steps (default 20)"},
    {"sensor", true, "standard|hi-res pads (default: standard, hi-res for movable and edge-following)"},
    {"motion-cm", true, "S: movable preset, object motion sigma per axis in cm (default 1)"},
    {"seed", true, "S: random seed (default 1)"},
    {"pose", true, "random|x,y,z,rx,ry,rz: initial object pose in m and rad (default random)"},
    {"out", true, "FILE: the session file to write (required)"},
    {"force", false, "overwrite an existing output file"},
    {"db", true, "DB: edge-following: the part recogniser (DB built with --parts) steers the exploration"},
    {"edge-max-rise", true,
     "X: edge-following: do not follow edges whose compression rises inward by more than X (contact "
     "peripheries on curved surfaces; default 1 = follow every edge)"},
    {"no-end-approach", false,
     "edge-following: after an image of contact peripheries only, slide at random instead of "
     "approaching the surface's end along them (the end approach acts only with --edge-max-rise < 1)"},
    {"quiet", false, "no progress lines"},
    {"help", false, "this text"},
};

constexpr const char* kSynopsis =
    "haptoscope record (--mesh FILE [--units m|cm|mm] [--fit-max-length L] | --object NAME) --preset P "
    "[--strategy random-grasps|wuc|edge-following] [--steps N] [--sensor standard|hi-res] [--motion-cm S] "
    "[--seed S] "
    "[--pose random|x,y,z,rx,ry,rz] [--db DB] [--edge-max-rise X] [--no-end-approach] --out FILE [--force]";

std::string joined_command_line(const std::vector<std::string>& args) {
  std::string line = "haptoscope record";
  for (const std::string& a : args) line += " " + a;
  return line;
}

Result<recording::RecordOptions> options_from(const ParsedArgs& a, const std::vector<std::string>& raw) {
  recording::RecordOptions o;
  if (!a.positional.empty()) return Error{"record: unexpected argument \"" + a.positional[0] + "\""};
  const bool has_mesh = a.has("mesh"), has_object = a.has("object");
  if (has_mesh == has_object) return Error{"record: give exactly one of --mesh FILE or --object NAME"};
  if (has_mesh) {
    o.mesh_path = *a.get("mesh");
    if (!std::filesystem::exists(o.mesh_path)) return Error{o.mesh_path + ": mesh file does not exist"};
  } else {
    const std::string manifest_path = a.get("manifest").value_or(assets::default_manifest_path());
    auto manifest = assets::load_manifest(manifest_path);
    if (!manifest) return manifest.error();
    auto entry = assets::find_object(*manifest, *a.get("object"));
    if (!entry) return entry.error();
    o.mesh_path = entry->file;
    o.object_name = entry->name;
    // Stored relative to the assets folder's parent (the source tree), so sessions travel.
    const auto base = std::filesystem::path(manifest_path).parent_path().parent_path();
    o.recorded_mesh_path = std::filesystem::relative(entry->file, base).generic_string();
    if (!sim::parse_units(entry->units, o.mesh_options.units))
      return Error{manifest_path + ": " + entry->name + ": bad units"};
    o.mesh_options.fit_max_length = entry->fit_max_length;
  }
  if (auto units = a.get("units")) {
    if (!sim::parse_units(*units, o.mesh_options.units))
      return Error{"--units: expected m, cm or mm, got \"" + *units + "\""};
  }
  if (auto fit = a.get("fit-max-length")) {
    auto v = parse_double(*fit, "fit-max-length");
    if (!v) return v.error();
    if (*v <= 0.0 || *v > 1.0) return Error{"--fit-max-length: expected metres in (0, 1], got " + *fit};
    o.mesh_options.fit_max_length = *v;
  }
  auto preset = a.get("preset");
  if (!preset) return Error{"record: --preset is required (ground, underwater, deep-sea, movable, corroded)"};
  o.preset = *preset;
  if (auto s = a.get("strategy")) {
    if (!recording::parse_strategy(*s, o.strategy))
      return Error{"--strategy: expected random-grasps, wuc or edge-following, got \"" + *s + "\""};
  }
  if (auto s = a.get("steps")) {
    auto v = parse_integer(*s, "steps");
    if (!v) return v.error();
    if (*v < 1 || *v > 10000) return Error{"--steps: expected 1..10000, got " + *s};
    o.steps = static_cast<int>(*v);
  }
  if (auto s = a.get("sensor")) {
    sensor::PadKind kind;
    if (!sensor::parse_pad_kind(*s, kind))
      return Error{"--sensor: expected standard or hi-res, got \"" + *s + "\""};
    o.pad_kind = kind;
  }
  if (auto s = a.get("motion-cm")) {
    auto v = parse_double(*s, "motion-cm");
    if (!v) return v.error();
    if (*v < 0.0 || *v > 20.0) return Error{"--motion-cm: expected 0..20, got " + *s};
    o.motion_sigma_t = *v / 100.0;
  }
  if (auto s = a.get("edge-max-rise")) {
    auto v = parse_double(*s, "edge-max-rise");
    if (!v) return v.error();
    if (!(*v >= 0.0 && *v <= 1.0)) return Error{"--edge-max-rise: expected 0..1, got " + *s};
    o.edge_max_rise = *v;
  }
  o.end_approach = !a.has("no-end-approach");
  if (auto s = a.get("seed")) {
    auto v = parse_integer(*s, "seed");
    if (!v) return v.error();
    if (*v < 0) return Error{"--seed: expected a non-negative integer, got " + *s};
    o.seed = static_cast<std::uint64_t>(*v);
  }
  if (auto s = a.get("pose"); s && *s != "random") {
    auto v = parse_double_list(*s, "pose");
    if (!v) return v.error();
    if (v->size() != 6) return Error{"--pose: expected random or six numbers x,y,z,rx,ry,rz (m, rad)"};
    const auto& p = *v;
    o.T_world_object = geometry::pose_from_xyz_rpy(p[0], p[1], p[2], p[3], p[4], p[5]);
  }
  auto out = a.get("out");
  if (!out) return Error{"record: --out FILE is required"};
  o.out_path = *out;
  o.overwrite = a.has("force");
  if (std::filesystem::exists(o.out_path) && !o.overwrite)
    return Error{o.out_path + ": already exists (use --force to overwrite)"};
  o.notes = joined_command_line(raw);
  return o;
}

}  // namespace

int run_record(const std::vector<std::string>& args) {
  auto parsed = parse_args(args, kRecordFlags, "record");
  if (!parsed) {
    std::fprintf(stderr, "haptoscope %s\n", parsed.error().message.c_str());
    return 2;
  }
  if (parsed->has("help")) {
    std::printf("%s", usage_of(kSynopsis, kRecordFlags).c_str());
    return 0;
  }
  auto options = options_from(*parsed, args);
  if (!options) {
    std::fprintf(stderr, "haptoscope: %s\n", options.error().message.c_str());
    return 2;
  }
  if (auto db = parsed->get("db")) {  // the closed loop (app/record_parts_feedback.cpp)
    if (options->strategy != recording::Strategy::edge_following) {
      std::fprintf(stderr, "haptoscope: --db: only with --strategy edge-following\n");
      return 2;
    }
    auto source = parts_request_source(*db, options->seed);
    if (!source) {
      std::fprintf(stderr, "haptoscope: %s\n", source.error().message.c_str());
      return 2;
    }
    options->request_source = std::move(*source);
  }
  const bool quiet = parsed->has("quiet");
  std::printf("recording %s (%s, %s, %d steps, seed %llu) -> %s\n",
              options->object_name.empty() ? options->mesh_path.c_str() : options->object_name.c_str(),
              options->preset.c_str(), recording::to_string(options->strategy), options->steps,
              static_cast<unsigned long long>(options->seed), options->out_path.c_str());
  auto summary = recording::record_session(*options, [&](const recording::StepReport& r) {
    if (quiet) return;
    if (options->strategy == recording::Strategy::edge_following) {
      std::printf("step %3d/%d  %-7s %5d contact sensels %3d cumulative edges  %s\n", r.step + 1, r.steps,
                  r.valid ? "valid" : "INVALID", r.contact_points, r.cumulative_edges, r.action.c_str());
    } else {
      std::printf("step %3d/%d  %-7s %5d contact sensels %6d free-space samples  %s\n", r.step + 1, r.steps,
                  r.valid ? "valid" : "INVALID", r.contact_points, r.free_points, r.action.c_str());
    }
    std::fflush(stdout);
  });
  if (!summary) {
    std::fprintf(stderr, "haptoscope: record failed: %s\n", summary.error().message.c_str());
    return 1;
  }
  for (const std::string& w : summary->mesh_warnings) std::printf("warning: %s\n", w.c_str());
  std::printf("recorded %d steps (%d valid, %d contact sensels) in %.2f s: %s\n", summary->steps,
              summary->valid_steps, summary->contact_points, summary->seconds, options->out_path.c_str());
  return 0;
}

}  // namespace haptoscope::app
