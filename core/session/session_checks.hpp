#pragma once
// Semantic checks shared by the writer (before it writes) and the reader (after it decodes), so a
// file the writer accepts is always a file the reader accepts. Messages use the FORMAT.md names.

#include <map>
#include <optional>
#include <string>

#include "core/session/session_types.hpp"

namespace haptoscope::session::detail {

struct Problem {
  std::string where;  // e.g. "step 3, tactile_images.signals (sensor 2)"
  std::string what;   // e.g. "320 values, expected 324 (27 x 12)"
};

using SensorIndex = std::map<int, const SensorLayout*>;

[[nodiscard]] std::optional<Problem> check_metadata(const SessionMetadata& metadata);
[[nodiscard]] std::optional<Problem> check_sensor(const SensorLayout& sensor);
// Checks ids are unique and builds the index (valid while sensors lives).
[[nodiscard]] std::optional<Problem> index_sensors(const std::vector<SensorLayout>& sensors,
                                                   SensorIndex& out);
[[nodiscard]] std::optional<Problem> check_step(const Step& step, const SensorIndex& sensors);
[[nodiscard]] std::optional<Problem> check_pose(const geometry::Pose& T, const std::string& where);

[[nodiscard]] std::string step_where(int step, const std::string& field);

}  // namespace haptoscope::session::detail
