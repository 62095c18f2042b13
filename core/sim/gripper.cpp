#include "core/sim/gripper.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace haptoscope::sim {

namespace {

constexpr int kFingers = 3;

// Finger bases on the palm circle (angle about the EEF z from +x): the coupled fingers 0 and 1 at
// +-60 deg, the middle finger 2 opposite them at 180 deg (a Schunk-SDH-like arrangement).
constexpr double kBaseAngle[kFingers] = {std::numbers::pi / 3.0, -std::numbers::pi / 3.0, std::numbers::pi};
// Sign of the coupled base rotation per finger: at base_rotation = +60 deg fingers 0 and 1 both flex
// towards the middle finger (parallel, opposing it); negative values spread them.
constexpr double kBaseRotationSign[kFingers] = {-1.0, 1.0, 0.0};

const char* link_name(int link) { return link == 0 ? "proximal" : "distal"; }

// Pad frame from the link's origin, its long axis d (pad x) and its inner-face normal n (pad z).
geometry::Pose frame(const Eigen::Vector3d& origin, const Eigen::Vector3d& d, const Eigen::Vector3d& n) {
  geometry::Pose T = geometry::Pose::Identity();
  T.linear().col(0) = d;
  T.linear().col(1) = n.cross(d);
  T.linear().col(2) = n;
  T.translation() = origin;
  return T;
}

}  // namespace

Gripper::Gripper(sensor::PadKind pad_kind, GripperGeometry geometry) : geometry_(geometry) {
  for (int finger = 0; finger < kFingers; ++finger) {
    for (int link = 0; link < 2; ++link) {
      const int id = 2 * finger + link;
      sensor::SensorLayout pad =
          sensor::make_pad_layout(pad_kind, id, "finger" + std::to_string(finger) + "_" + link_name(link));
      pad.finger = finger;
      pad.link = link;
      pads_.push_back(std::move(pad));
    }
  }
}

geometry::Pose Gripper::T_eef_pad(int pad_id, const GripperState& state) const {
  return T_eef_link(pad_id / 2, pad_id % 2, state);
}

geometry::Pose Gripper::T_eef_link(int finger, int link, const GripperState& state) const {
  const std::size_t f = static_cast<std::size_t>(finger);
  const double phi = kBaseAngle[f];
  const double psi = phi + std::numbers::pi + kBaseRotationSign[f] * state.base_rotation;
  const Eigen::Vector3d base(geometry_.palm_radius * std::cos(phi), geometry_.palm_radius * std::sin(phi),
                             0.0);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u(std::cos(psi), std::sin(psi), 0.0);  // inward, in the finger's flexion plane
  // A link at flexion angle q points along cos(q) z + sin(q) u (q = 0: along the approach axis, q > 0:
  // towards the palm axis); its inner face (the pad) looks along cos(q) u - sin(q) z.
  const auto along = [&](double q) -> Eigen::Vector3d { return std::cos(q) * z + std::sin(q) * u; };
  const auto inward = [&](double q) -> Eigen::Vector3d { return std::cos(q) * u - std::sin(q) * z; };
  const double q1 = state.proximal[f];
  if (link == 0) return frame(base + 0.5 * geometry_.proximal_length * along(q1), along(q1), inward(q1));
  const double q12 = q1 + state.distal[f];
  const Eigen::Vector3d distal_joint = base + geometry_.proximal_length * along(q1);
  return frame(distal_joint + 0.5 * geometry_.distal_length * along(q12), along(q12), inward(q12));
}

std::vector<double> Gripper::finger_joint_angles(int finger, const GripperState& state) const {
  const std::size_t f = static_cast<std::size_t>(finger);
  return {kBaseRotationSign[f] * state.base_rotation, state.proximal[f], state.distal[f]};
}

}  // namespace haptoscope::sim
