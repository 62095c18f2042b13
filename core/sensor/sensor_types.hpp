#pragma once
// Tactile sensor units and Tactile Images (METHOD.md §1) as plain values.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::sensor {

// Sensel signal as a function of foam compression, tabulated (Fig. 3.4): compression in [0, 1]
// (share of the foam thickness). The rising part is normalised to e = compression, i.e. e_max = 1 is
// the signal a full compression would give if the rise continued, so that Eq 3.1 inverts the rising
// part exactly; the default curve peaks at 0.8 (80 % compression) and falls to 0.55 at 1.0.
// Piecewise linear between samples; compression strictly increasing.
struct SignalCurve {
  std::vector<double> compression;
  std::vector<double> signal;
};

// One tactile sensor unit (a pad). Sensel j sits at sensel_xy[j] in the pad frame (x along rows,
// y along columns, z = outward normal, z = 0 at the foam base). Row-major order: j = row * cols + col.
struct SensorLayout {
  int id = 0;        // index used by TactileImage::sensor_id
  std::string name;  // e.g. "finger1_distal"
  int rows = 0;
  int cols = 0;
  double pitch_row = 0.0;                  // m between rows
  double pitch_col = 0.0;                  // m between columns
  double foam_thickness = 0.004;           // z_max (m)
  double e_max = 1.0;                      // maximum expected signal of the rising part
  std::vector<Eigen::Vector2d> sensel_xy;  // rows*cols positions (m)
  std::vector<double> gain;                // per-sensel calibration gain: raw = gain * signal(compression)
  SignalCurve curve;
  int finger = -1;               // gripper finger carrying the pad (-1: no gripper model)
  int link = -1;                 // 0 proximal, 1 distal
  bool used_for_contact = true;  // false: the pad only contributes free space (underwater preset)
};

// The unit of recording (METHOD.md §1): one sensor's raw signals and its pose as the robot believed it.
struct TactileImage {
  int sensor_id = 0;
  std::vector<float> signals;  // rows*cols raw sensel signals (before gain correction)
  geometry::Pose T_world_sensor = geometry::Pose::Identity();  // believed (includes EEF error)
  std::vector<double> joint_angles;                            // finger joint angles at recording time (rad)
};

}  // namespace haptoscope::sensor
