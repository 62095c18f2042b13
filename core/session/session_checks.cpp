#include "core/session/session_checks.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/session/session_limits.hpp"

namespace haptoscope::session::detail {
namespace {

std::string sensor_where(const SensorLayout& s, const std::string& field) {
  return "sensors." + field + " (sensor " + std::to_string(s.id) + ")";
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

std::optional<Problem> check_text(const std::string& text, const std::string& where) {
  if (text.size() > kMaxTextBytes)
    return Problem{where, std::to_string(text.size()) + " bytes, at most " + std::to_string(kMaxTextBytes)};
  return std::nullopt;
}

template <class Vec>
bool all_finite(const std::vector<Vec>& values) {
  for (const Vec& v : values)
    if (!v.allFinite()) return false;
  return true;
}

}  // namespace

std::string step_where(int step, const std::string& field) {
  return "step " + std::to_string(step) + ", " + field;
}

std::optional<Problem> check_metadata(const SessionMetadata& m) {
  for (const auto& [text, name] : {std::pair{&m.created_utc, "created_utc"},
                                   {&m.tool_version, "tool_version"},
                                   {&m.preset, "preset"},
                                   {&m.strategy, "strategy"},
                                   {&m.object, "object"},
                                   {&m.sensor_kind, "sensor_kind"},
                                   {&m.notes, "notes"}}) {
    if (auto p = check_text(*text, std::string("metadata.") + name)) return p;
  }
  if (m.recording_params.size() > kMaxRecordingParams)
    return Problem{"recording_params", std::to_string(m.recording_params.size()) + " rows, at most " +
                                           std::to_string(kMaxRecordingParams)};
  std::set<std::string> names;
  for (const RecordingParam& p : m.recording_params) {
    const bool valid_name = !p.name.empty() && p.name.size() <= kMaxRecordingParamName &&
                            std::all_of(p.name.begin(), p.name.end(), [](char c) {
                              return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
                            });
    std::string quoted = "'";
    quoted.append(p.name, 0, std::min(p.name.size(), kMaxRecordingParamName));
    quoted += "'";
    if (!valid_name)
      return Problem{
          "recording_params.name",
          quoted + ": expected 1-" + std::to_string(kMaxRecordingParamName) + " characters of a-z, 0-9, _"};
    if (!names.insert(p.name).second) return Problem{"recording_params.name", quoted + " appears twice"};
    if (!std::isfinite(p.value))
      return Problem{"recording_params.value (" + p.name + ")", "expected a finite number"};
  }
  return std::nullopt;
}

std::optional<Problem> check_sensor(const SensorLayout& s) {
  if (auto p = check_text(s.name, sensor_where(s, "name"))) return p;
  if (s.rows < 1 || s.cols < 1 ||
      static_cast<std::size_t>(s.rows) * static_cast<std::size_t>(s.cols) > kMaxSensels)
    return Problem{sensor_where(s, "rows/cols"), std::to_string(s.rows) + " x " + std::to_string(s.cols) +
                                                     ", expected at least 1 x 1 and at most " +
                                                     std::to_string(kMaxSensels) + " sensels"};
  const std::size_t n = static_cast<std::size_t>(s.rows) * static_cast<std::size_t>(s.cols);
  const std::string dims = " (" + std::to_string(s.rows) + " x " + std::to_string(s.cols) + ")";
  if (!std::isfinite(s.pitch_row) || s.pitch_row < 0.0)
    return Problem{sensor_where(s, "pitch_row"), "expected a finite value >= 0"};
  if (!std::isfinite(s.pitch_col) || s.pitch_col < 0.0)
    return Problem{sensor_where(s, "pitch_col"), "expected a finite value >= 0"};
  if (!finite_positive(s.foam_thickness))
    return Problem{sensor_where(s, "foam_thickness"), "expected a finite value > 0"};
  if (!finite_positive(s.e_max)) return Problem{sensor_where(s, "e_max"), "expected a finite value > 0"};
  if (s.sensel_xy.size() != n)
    return Problem{sensor_where(s, "sensel_xy"),
                   std::to_string(s.sensel_xy.size()) + " positions, expected " + std::to_string(n) + dims};
  if (!all_finite(s.sensel_xy)) return Problem{sensor_where(s, "sensel_xy"), "NaN or infinite position"};
  if (s.gain.size() != n)
    return Problem{sensor_where(s, "gain"),
                   std::to_string(s.gain.size()) + " values, expected " + std::to_string(n) + dims};
  for (double g : s.gain)
    if (!std::isfinite(g)) return Problem{sensor_where(s, "gain"), "NaN or infinite gain"};
  if (s.curve.compression.size() != s.curve.signal.size())
    return Problem{sensor_where(s, "curve_signal"),
                   std::to_string(s.curve.signal.size()) + " samples, expected " +
                       std::to_string(s.curve.compression.size()) + " (one per curve_compression sample)"};
  if (s.curve.compression.size() > kMaxCurveSamples)
    return Problem{
        sensor_where(s, "curve_compression"),
        std::to_string(s.curve.compression.size()) + " samples, at most " + std::to_string(kMaxCurveSamples)};
  for (std::size_t i = 0; i < s.curve.compression.size(); ++i) {
    if (!std::isfinite(s.curve.compression[i]) || !std::isfinite(s.curve.signal[i]))
      return Problem{sensor_where(s, "curve_compression"), "NaN or infinite sample " + std::to_string(i)};
    if (i > 0 && !(s.curve.compression[i] > s.curve.compression[i - 1]))
      return Problem{sensor_where(s, "curve_compression"),
                     "not strictly increasing at sample " + std::to_string(i)};
  }
  if (s.finger < -1 || s.finger > 15) return Problem{sensor_where(s, "finger"), "expected -1 ... 15"};
  if (s.link < -1 || s.link > 15) return Problem{sensor_where(s, "link"), "expected -1 ... 15"};
  return std::nullopt;
}

std::optional<Problem> index_sensors(const std::vector<SensorLayout>& sensors, SensorIndex& out) {
  out.clear();
  if (sensors.size() > kMaxSensors)
    return Problem{"sensors",
                   std::to_string(sensors.size()) + " sensors, at most " + std::to_string(kMaxSensors)};
  for (const SensorLayout& s : sensors) {
    if (auto p = check_sensor(s)) return p;
    if (!out.emplace(s.id, &s).second)
      return Problem{"sensors.id", "duplicate sensor id " + std::to_string(s.id)};
  }
  return std::nullopt;
}

std::optional<Problem> check_pose(const geometry::Pose& T, const std::string& where) {
  if (!geometry::is_valid_rigid(T.matrix()))
    return Problem{
        where,
        "not a rigid transform (NaN/infinite entry, non-orthonormal rotation or last row not 0 0 0 1)"};
  return std::nullopt;
}

std::optional<Problem> check_step(const Step& step, const SensorIndex& sensors) {
  const int k = step.index;
  if (auto p = check_text(step.action, step_where(k, "steps.action"))) return p;
  if (auto p = check_pose(step.T_world_eef, step_where(k, "steps.T_world_eef"))) return p;
  if (step.images.size() > kMaxImagesPerStep)
    return Problem{step_where(k, "tactile_images"), std::to_string(step.images.size()) + " images, at most " +
                                                        std::to_string(kMaxImagesPerStep)};
  std::set<int> seen;
  for (const TactileImage& image : step.images) {
    const std::string sensor = " (sensor " + std::to_string(image.sensor_id) + ")";
    const auto it = sensors.find(image.sensor_id);
    if (it == sensors.end())
      return Problem{step_where(k, "tactile_images.sensor_id"),
                     "unknown sensor id " + std::to_string(image.sensor_id)};
    if (!seen.insert(image.sensor_id).second)
      return Problem{step_where(k, "tactile_images.sensor_id"),
                     "two images of sensor " + std::to_string(image.sensor_id)};
    const SensorLayout& s = *it->second;
    const std::size_t n = static_cast<std::size_t>(s.rows) * static_cast<std::size_t>(s.cols);
    if (image.signals.size() != n)
      return Problem{step_where(k, "tactile_images.signals" + sensor),
                     std::to_string(image.signals.size()) + " values, expected " + std::to_string(n) + " (" +
                         std::to_string(s.rows) + " x " + std::to_string(s.cols) + ")"};
    for (float v : image.signals)
      if (!std::isfinite(v))
        return Problem{step_where(k, "tactile_images.signals" + sensor), "NaN or infinite signal"};
    if (auto p = check_pose(image.T_world_sensor, step_where(k, "tactile_images.T_world_sensor" + sensor)))
      return p;
    if (image.joint_angles.size() > kMaxJointAngles)
      return Problem{
          step_where(k, "tactile_images.joint_angles" + sensor),
          std::to_string(image.joint_angles.size()) + " values, at most " + std::to_string(kMaxJointAngles)};
    for (double a : image.joint_angles)
      if (!std::isfinite(a))
        return Problem{step_where(k, "tactile_images.joint_angles" + sensor), "NaN or infinite angle"};
  }
  const FreeSpace& fs = step.free_space;
  if (fs.points.size() > kMaxFreePoints)
    return Problem{step_where(k, "free_space.points"),
                   std::to_string(fs.points.size()) + " points, at most " + std::to_string(kMaxFreePoints)};
  if (!all_finite(fs.points)) return Problem{step_where(k, "free_space.points"), "NaN or infinite point"};
  if (fs.ray_origins.size() > kMaxFreeRays)
    return Problem{step_where(k, "free_space.ray_origins"),
                   std::to_string(fs.ray_origins.size()) + " rays, at most " + std::to_string(kMaxFreeRays)};
  if (fs.ray_ends.size() != fs.ray_origins.size())
    return Problem{step_where(k, "free_space.ray_ends"),
                   std::to_string(fs.ray_ends.size()) + " ends, expected " +
                       std::to_string(fs.ray_origins.size()) + " (one per ray origin)"};
  if (!all_finite(fs.ray_origins))
    return Problem{step_where(k, "free_space.ray_origins"), "NaN or infinite point"};
  if (!all_finite(fs.ray_ends)) return Problem{step_where(k, "free_space.ray_ends"), "NaN or infinite point"};
  return std::nullopt;
}

}  // namespace haptoscope::session::detail
