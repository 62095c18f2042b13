// haptoscope session info | export: inspect a session file and hand its contact cloud to other tools.

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/point_cloud_writer.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::app {

namespace {

const std::vector<FlagSpec> kInfoFlags = {
    {"json", false, "print one JSON object instead of text"},
    {"help", false, "this text"},
};
const std::vector<FlagSpec> kExportFlags = {
    {"step", true, "K: last step (0-based) of the cumulative cloud (default: last step)"},
    {"format", true, "ply|pcd (default: from the --out extension)"},
    {"frame", true, "believed|true: world frame as the robot believed it, or the true world frame"},
    {"out", true, "FILE: output point cloud"},
    {"force", false, "overwrite an existing output file"},
    {"help", false, "this text"},
};

const sensor::SensorLayout* layout_of(const session::Session& s, int sensor_id) {
  for (const auto& layout : s.sensors)
    if (layout.id == sensor_id) return &layout;
  return nullptr;
}

// Contact points of one step's images (pads used for contact only), in the believed or true world frame.
geometry::Cloud step_contact_points(const session::Session& s, std::size_t step_index, bool true_frame) {
  const session::Step& step = s.steps[step_index];
  const sensor::SensorModelParams params;
  geometry::Cloud cloud;
  for (const sensor::TactileImage& image : step.images) {
    const sensor::SensorLayout* layout = layout_of(s, image.sensor_id);
    if (!layout || !layout->used_for_contact) continue;
    sensor::TactileImage framed = image;
    if (true_frame) framed.T_world_sensor = session::true_sensor_pose(s, step_index, image);
    const geometry::Cloud points = sensor::contact_points_world(framed, *layout, params);
    cloud.insert(cloud.end(), points.begin(), points.end());
  }
  return cloud;
}

int contact_count(const session::Session& s, std::size_t step_index) {
  return static_cast<int>(step_contact_points(s, step_index, false).size());
}

int info(const std::vector<std::string>& args) {
  auto a = parse_args(args, kInfoFlags, "session info");
  if (!a) {
    std::fprintf(stderr, "haptoscope %s\n", a.error().message.c_str());
    return 2;
  }
  if (a->has("help") || a->positional.size() != 1) {
    std::printf("%s", usage_of("haptoscope session info FILE [--json]", kInfoFlags).c_str());
    return a->has("help") ? 0 : 2;
  }
  auto s = session::read_session(a->positional[0]);
  if (!s) {
    std::fprintf(stderr, "haptoscope: %s\n", s.error().message.c_str());
    return 1;
  }
  int valid = 0;
  std::vector<int> contacts;
  for (std::size_t i = 0; i < s->steps.size(); ++i) {
    valid += s->steps[i].valid ? 1 : 0;
    contacts.push_back(contact_count(*s, i));
  }
  const auto& m = s->metadata;
  if (a->has("json")) {
    nlohmann::json j;
    j["file"] = s->path;
    j["format_version"] = s->format_version;
    j["created"] = m.created_utc;
    j["tool_version"] = m.tool_version;
    j["seed"] = m.seed;
    j["preset"] = m.preset;
    j["strategy"] = m.strategy;
    j["object"] = m.object;
    j["sensor_kind"] = m.sensor_kind;
    j["movable"] = m.movable;
    j["notes"] = m.notes;
    j["recording_params"] = nlohmann::json::object();  // format 3 (FORMAT.md); empty before
    for (const auto& p : m.recording_params) j["recording_params"][p.name] = p.value;
    j["steps"] = s->steps.size();
    j["valid_steps"] = valid;
    j["sensors"] = nlohmann::json::array();
    for (const auto& l : s->sensors)
      j["sensors"].push_back({{"id", l.id},
                              {"name", l.name},
                              {"rows", l.rows},
                              {"cols", l.cols},
                              {"pitch_row_m", l.pitch_row},
                              {"pitch_col_m", l.pitch_col},
                              {"foam_thickness_m", l.foam_thickness},
                              {"used_for_contact", l.used_for_contact}});
    j["per_step"] = nlohmann::json::array();
    for (std::size_t i = 0; i < s->steps.size(); ++i) {
      const auto& st = s->steps[i];
      j["per_step"].push_back({{"step", st.index},
                               {"valid", st.valid},
                               {"action", st.action},
                               {"images", st.images.size()},
                               {"contact_points", contacts[i]},
                               {"free_space_points", st.free_space.points.size()},
                               {"free_space_rays", st.free_space.ray_origins.size()}});
    }
    if (s->has_ground_truth) {
      nlohmann::json gt;
      gt["object"] = s->ground_truth.object;
      gt["mesh"] = s->ground_truth.mesh_path;
      gt["T_world_object"] = nlohmann::json::array();
      for (const auto& T : s->ground_truth.T_world_object)
        gt["T_world_object"].push_back(geometry::to_row_major(T));
      j["ground_truth"] = gt;
    } else {
      j["ground_truth"] = nullptr;
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("session      %s (format %d, written by Haptoscope %s on %s)\n", s->path.c_str(),
              s->format_version, m.tool_version.c_str(), m.created_utc.c_str());
  std::printf("preset       %s%s, strategy %s, seed %llu\n", m.preset.c_str(),
              m.movable ? " (movable object)" : "", m.strategy.c_str(),
              static_cast<unsigned long long>(m.seed));
  if (!m.recording_params.empty()) {
    std::printf("recording   ");
    for (const auto& p : m.recording_params) std::printf(" %s=%g", p.name.c_str(), p.value);
    std::printf("\n");
  }
  std::printf("steps        %zu (%d valid)\n", s->steps.size(), valid);
  std::printf("sensors      %zu x %s pads:", s->sensors.size(), m.sensor_kind.c_str());
  for (const auto& l : s->sensors) std::printf(" %s(%dx%d)", l.name.c_str(), l.rows, l.cols);
  std::printf("\n");
  if (s->has_ground_truth) {
    const auto& T0 = s->ground_truth.T_world_object.front();
    std::printf("ground truth %s at (%.3f, %.3f, %.3f) m at step 0, mesh %s\n",
                s->ground_truth.object.c_str(), T0.translation().x(), T0.translation().y(),
                T0.translation().z(), s->ground_truth.mesh_path.c_str());
  } else {
    std::printf("ground truth none\n");
  }
  if (!m.notes.empty()) std::printf("notes        %s\n", m.notes.c_str());
  std::printf("\n step  valid  contacts  free-space  action\n");
  for (std::size_t i = 0; i < s->steps.size(); ++i) {
    const auto& st = s->steps[i];
    std::printf("%5d  %-5s  %8d  %10zu  %s\n", st.index, st.valid ? "yes" : "NO", contacts[i],
                st.free_space.points.size() + st.free_space.ray_origins.size(), st.action.c_str());
  }
  return 0;
}

int export_cloud(const std::vector<std::string>& args) {
  constexpr const char* synopsis =
      "haptoscope session export FILE [--step K] [--format ply|pcd] [--frame believed|true] --out FILE "
      "[--force]";
  auto a = parse_args(args, kExportFlags, "session export");
  if (!a) {
    std::fprintf(stderr, "haptoscope %s\n", a.error().message.c_str());
    return 2;
  }
  if (a->has("help") || a->positional.size() != 1 || !a->has("out")) {
    std::printf("%s", usage_of(synopsis, kExportFlags).c_str());
    return a->has("help") ? 0 : 2;
  }
  const std::string out = *a->get("out");
  std::string format = a->get("format").value_or(std::filesystem::path(out).extension().string());
  if (!format.empty() && format[0] == '.') format = format.substr(1);
  if (format != "ply" && format != "pcd") {
    std::fprintf(stderr, "haptoscope: --format: expected ply or pcd, got \"%s\"\n", format.c_str());
    return 2;
  }
  const std::string frame = a->get("frame").value_or("believed");
  if (frame != "believed" && frame != "true") {
    std::fprintf(stderr, "haptoscope: --frame: expected believed or true, got \"%s\"\n", frame.c_str());
    return 2;
  }
  if (std::filesystem::exists(out) && !a->has("force")) {
    std::fprintf(stderr, "haptoscope: %s: already exists (use --force to overwrite)\n", out.c_str());
    return 2;
  }
  auto s = session::read_session(a->positional[0]);
  if (!s) {
    std::fprintf(stderr, "haptoscope: %s\n", s.error().message.c_str());
    return 1;
  }
  if (s->steps.empty()) {
    std::fprintf(stderr, "haptoscope: %s: the session has no steps\n", s->path.c_str());
    return 1;
  }
  long long last = static_cast<long long>(s->steps.size()) - 1;
  if (auto k = a->get("step")) {
    auto v = parse_integer(*k, "step");
    if (!v) {
      std::fprintf(stderr, "haptoscope: %s\n", v.error().message.c_str());
      return 2;
    }
    if (*v < 0 || *v > last) {
      std::fprintf(stderr, "haptoscope: --step: %lld is outside 0..%lld\n", *v, last);
      return 2;
    }
    last = *v;
  }
  if (frame == "true" && !s->has_ground_truth) {
    std::fprintf(stderr, "haptoscope: %s: no ground truth, so no true frame\n", s->path.c_str());
    return 1;
  }
  PointCloudExport cloud;
  for (long long i = 0; i <= last; ++i) {
    const geometry::Cloud points = step_contact_points(*s, static_cast<std::size_t>(i), frame == "true");
    for (const auto& p : points) {
      cloud.points.push_back(p);
      cloud.step.push_back(static_cast<int>(i));
    }
  }
  if (Status written = write_point_cloud(out, format, cloud); !written) {
    std::fprintf(stderr, "haptoscope: %s\n", written.error().message.c_str());
    return 1;
  }
  std::printf("wrote %zu contact points of steps 0..%lld (%s frame) to %s\n", cloud.points.size(), last,
              frame.c_str(), out.c_str());
  return 0;
}

}  // namespace

int run_session(const std::vector<std::string>& args) {
  if (args.empty() || (args[0] != "info" && args[0] != "export")) {
    std::fprintf(stderr,
                 "usage: haptoscope session info FILE [--json] | session export FILE --out FILE ...\n");
    return 2;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  return args[0] == "info" ? info(rest) : export_cloud(rest);
}

}  // namespace haptoscope::app
