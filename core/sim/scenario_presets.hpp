#pragma once
// Scenario presets (METHOD.md §10): sensel noise, EEF position error, object motion, corrosion.

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/common/rng.hpp"
#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_layouts.hpp"
#include "core/sensor/sensor_types.hpp"
#include "core/sim/sensel_noise.hpp"

namespace haptoscope::sim {

// Id of the single contact pad of the underwater / deep-sea presets: the middle finger's distal pad.
inline constexpr int kSingleContactPadId = 5;

struct ScenarioPreset {
  std::string name;
  bool single_contact_pad = false;  // underwater, deep-sea: contact from pad kSingleContactPadId only,
                                    // all fingers still contribute free space
  SenselNoise sensel_noise;
  double eef_sigma = 0.0;       // EEF / sensor position error per step, std-dev per axis (m)
  bool movable = false;         // the object moves between steps (§5.5)
  double motion_sigma_t = 0.0;  // object translation per step, std-dev per axis (m); --motion-cm
  double motion_sigma_r = 0.0;  // object rotation per step, std-dev per rotation axis (rad)
  bool corroded = false;        // object surface partly removed, database unchanged
  sensor::PadKind default_pad = sensor::PadKind::standard;
};

// The preset names in table order: ground, underwater, deep-sea, movable, corroded.
[[nodiscard]] const std::vector<std::string>& preset_names();

// The preset of that name; an Error listing the valid names otherwise.
[[nodiscard]] Result<ScenarioPreset> preset_by_name(const std::string& name);

// Believed-minus-true EEF error of one step, to be applied as T_believed = error * T_true:
// translation N(0, eef_sigma) per world axis, no rotation (METHOD.md §10 gives a position error only).
[[nodiscard]] geometry::Pose sample_eef_error(const ScenarioPreset& preset, Rng& rng);

// Object motion of one step (movable preset): translation N(0, sigma_t) per axis; rotation
// exp([w]x) with the rotation vector w ~ N(0, sigma_r) per axis (so each axis' angle is N(0, sigma_r)).
[[nodiscard]] geometry::Pose sample_object_motion(double sigma_t, double sigma_r, Rng& rng);

// Per-sensel calibration gains g_j = 1 + spread * N(0, 1), clamped to [0.2, 5] so that a gain is never
// zero or negative; drawn once per session (§3.1). spread = 0 sets unit gains.
void draw_calibration_gains(sensor::SensorLayout& layout, double spread, Rng& rng);

}  // namespace haptoscope::sim
