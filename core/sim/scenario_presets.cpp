#include "core/sim/scenario_presets.hpp"

#include <algorithm>
#include <numbers>
#include <random>

namespace haptoscope::sim {

namespace {

constexpr double kMm = 0.001;
constexpr double kDeg = std::numbers::pi / 180.0;

// "20 %" sensel noise: Q = diag(1, 1, 0.8) mm; "50 %": Q = diag(2, 2, 2) mm (METHOD.md §10).
SenselNoise noise_20_percent() {
  SenselNoise n;
  n.sigma_x = 1.0 * kMm;
  n.sigma_y = 1.0 * kMm;
  n.sigma_z = 0.8 * kMm;
  n.gain_spread = 0.10;    // 10 % sensel-to-sensel sensitivity spread, calibrated away (§3.1)
  n.signal_sigma = 0.005;  // 0.5 % of e_max: far below the 10 % contact threshold
  return n;
}

SenselNoise noise_50_percent() {
  SenselNoise n = noise_20_percent();
  n.sigma_x = 2.0 * kMm;
  n.sigma_y = 2.0 * kMm;
  n.sigma_z = 2.0 * kMm;
  return n;
}

std::vector<ScenarioPreset> all_presets() {
  std::vector<ScenarioPreset> presets;
  {
    ScenarioPreset p;
    p.name = "ground";
    p.sensel_noise = noise_20_percent();
    p.eef_sigma = 2.0 * kMm;  // PA10; not given in the thesis, this project's choice
    presets.push_back(p);
  }
  {
    ScenarioPreset p;
    p.name = "underwater";
    p.single_contact_pad = true;
    p.sensel_noise = noise_20_percent();
    p.eef_sigma = 10.0 * kMm;  // Orion7P
    presets.push_back(p);
  }
  {
    ScenarioPreset p;
    p.name = "deep-sea";
    p.single_contact_pad = true;
    p.sensel_noise = noise_50_percent();
    p.eef_sigma = 10.0 * kMm;
    presets.push_back(p);
  }
  {
    ScenarioPreset p;
    p.name = "movable";
    p.sensel_noise = noise_20_percent();
    p.eef_sigma = 2.0 * kMm;  // not given for the movable simulation; the ground arm's figure
    p.movable = true;
    p.motion_sigma_t = 10.0 * kMm;  // default of --motion-cm (1, 2 or 3 cm in §6.4)
    p.motion_sigma_r = 5.0 * kDeg;
    p.default_pad = sensor::PadKind::hi_res;
    presets.push_back(p);
  }
  {
    ScenarioPreset p;
    p.name = "corroded";
    p.sensel_noise = noise_20_percent();
    p.eef_sigma = 10.0 * kMm;
    p.corroded = true;
    presets.push_back(p);
  }
  return presets;
}

double standard_normal(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return n(rng);
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ScenarioPreset& p : all_presets()) out.push_back(p.name);
    return out;
  }();
  return names;
}

Result<ScenarioPreset> preset_by_name(const std::string& name) {
  for (ScenarioPreset& p : all_presets())
    if (p.name == name) return p;
  std::string valid;
  for (const std::string& n : preset_names()) valid += (valid.empty() ? "" : ", ") + n;
  return make_error("", "--preset", "unknown preset '" + name + "'; expected one of: " + valid);
}

geometry::Pose sample_eef_error(const ScenarioPreset& preset, Rng& rng) {
  geometry::Pose T = geometry::Pose::Identity();
  for (int axis = 0; axis < 3; ++axis) T.translation()[axis] = preset.eef_sigma * standard_normal(rng);
  return T;
}

geometry::Pose sample_object_motion(double sigma_t, double sigma_r, Rng& rng) {
  geometry::Pose T = geometry::Pose::Identity();
  for (int axis = 0; axis < 3; ++axis) T.translation()[axis] = sigma_t * standard_normal(rng);
  Eigen::Vector3d w;
  for (int axis = 0; axis < 3; ++axis) w[axis] = sigma_r * standard_normal(rng);
  const double angle = w.norm();
  if (angle > 0.0) T.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  return T;
}

void draw_calibration_gains(sensor::SensorLayout& layout, double spread, Rng& rng) {
  layout.gain.assign(layout.sensel_xy.size(), 1.0);
  if (spread <= 0.0) return;
  for (double& g : layout.gain) g = std::clamp(1.0 + spread * standard_normal(rng), 0.2, 5.0);
}

}  // namespace haptoscope::sim
