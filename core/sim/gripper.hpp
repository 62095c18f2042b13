#pragma once
// A SeeGrip-like three-finger gripper (thesis §3.1, §3.6): fingers are two-link chains (proximal,
// distal) with a tactile pad on the inner face of each link. Fingers 0 and 1 have coupled base joints
// that rotate about the palm normal (Rotate-and-Touch); finger 2 (the "middle" finger) is fixed.
// EEF frame: origin at the palm centre, +z = approach direction (out of the palm, towards the object).
// Finger bases sit on the palm circle at 60 deg (finger 0), -60 deg (finger 1) and 180 deg (finger 2)
// about +z from +x. Each finger flexes in a vertical plane through its base; at base_rotation = 0 that
// plane contains the palm axis, fingers 0 and 1 turn by -/+ base_rotation about their base's z
// (at +60 deg both face the middle finger). The proximal joint lies on the palm (z = 0), the distal joint
// at the proximal link's end; joint axes lie in the links' inner faces (the foam base planes).

#include <array>
#include <vector>

#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_layouts.hpp"
#include "core/sensor/sensor_types.hpp"

namespace haptoscope::sim {

struct GripperGeometry {
  double palm_radius = 0.045;      // finger bases on a circle of this radius (m)
  double proximal_length = 0.075;  // link lengths (m); pads are 60 mm long, centred on the link
  double distal_length = 0.070;
  double link_width = 0.034;                         // across the link (m); pads are 30 mm wide
  double link_thickness = 0.016;                     // behind the pad's foam base (m)
  double proximal_min = -0.70, proximal_max = 1.50;  // joint limits (rad); 0 = link along +z
  double distal_min = 0.0, distal_max = 1.40;
  double base_rotation_max = 1.05;  // coupled base joints rotate in [-max, max] (rad)
};

// Joint angles: base_rotation couples fingers 0 and 1; per finger proximal and distal flexion.
struct GripperState {
  double base_rotation = 0.0;
  std::array<double, 3> proximal{{-0.6, -0.6, -0.6}};  // open wide: objects up to s_objmax fit between
  std::array<double, 3> distal{{0.0, 0.0, 0.0}};
};

class Gripper {
 public:
  Gripper(sensor::PadKind pad_kind, GripperGeometry geometry = {});

  // The six pads: id = 2 * finger + link (link 0 proximal, 1 distal).
  [[nodiscard]] const std::vector<sensor::SensorLayout>& pads() const { return pads_; }
  [[nodiscard]] const GripperGeometry& geometry() const { return geometry_; }

  // Forward kinematics: pad frame (z = pad outward normal, z = 0 at the foam base, x along the link
  // towards the fingertip, y = z x x; origin at the pad centre = the link centre) in the EEF frame.
  [[nodiscard]] geometry::Pose T_eef_pad(int pad_id, const GripperState& state) const;
  // Link body frame in the EEF frame (pad frame of that link; the rigid body is the box behind z = 0).
  [[nodiscard]] geometry::Pose T_eef_link(int finger, int link, const GripperState& state) const;
  // Joint angles of one finger in recording order (base rotation, proximal, distal); the base entry is the
  // finger's own signed base joint (-b for finger 0, +b for finger 1, 0 for the fixed finger 2).
  [[nodiscard]] std::vector<double> finger_joint_angles(int finger, const GripperState& state) const;

 private:
  GripperGeometry geometry_;
  std::vector<sensor::SensorLayout> pads_;
};

}  // namespace haptoscope::sim
