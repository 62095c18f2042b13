#pragma once
// Grasping behaviours in simulation (§3.6): approach until contact, CloseFingers, OpenFingers.
// All poses here are TRUE poses; the recorder applies the EEF error to what it records.

#include <array>
#include <optional>
#include <vector>

#include "core/common/rng.hpp"
#include "core/sensor/sensor_types.hpp"
#include "core/sim/gripper.hpp"
#include "core/sim/ray_caster.hpp"
#include "core/sim/sensel_noise.hpp"

namespace haptoscope::sim {

struct CloseFingersOptions {
  double target_compression = 0.5;    // a link stops when its deepest sensel reaches this compression
  double joint_step = 0.01;           // rad per closing increment
  double free_space_spacing = 0.008;  // sample spacing of the swept link volume (m)
  std::array<bool, 3> hold{};         // fingers that keep their start angles (still sweep free space)
  int distal_preshapes = 1;           // > 1: try that many distal pre-flexions per finger, keep the one
                                      // whose pads touch most (a finger rolling its pads onto the surface)
};

struct GraspOutcome {
  GripperState state;                           // final joint angles
  std::vector<sensor::TactileImage> images;     // one per pad, T_world_sensor = TRUE pose
  std::vector<Eigen::Vector3f> swept_free_eef;  // free-space samples in the EEF frame
  int contact_sensels = 0;                      // sensels over the contact threshold (all pads)
};

// Pure signal generation for one pad at a true pose: compression per sensel from rays along the pad
// normal, gain, curve (Fig. 3.4) and noise. The object mesh is in world coordinates in `object`.
// Noise: the ray origin shifts by N(0, sigma_x/y) in the pad plane, a contacting sensel's height by
// N(0, sigma_z); compression clamped to [0, 1]; raw = gain_j * (curve(c) + N(0, signal_sigma * e_max)),
// clamped >= 0. Four standard-normal draws per sensel in sensel order. T_world_sensor = T_world_pad,
// sensor_id = layout.id, joint_angles left empty.
[[nodiscard]] sensor::TactileImage simulate_pad(const sensor::SensorLayout& layout,
                                                const geometry::Pose& T_world_pad, const RayCaster& object,
                                                const SenselNoise& noise, Rng& rng);

// Compression in [0, 1] of every sensel of a pad (noiseless), for tests and the free-space rays: a ray
// from the sensel's foam base along the pad normal hitting at distance d < z_max gives 1 - d / z_max;
// a base inside the object (backward check) gives 1.
[[nodiscard]] std::vector<double> pad_compressions(const sensor::SensorLayout& layout,
                                                   const geometry::Pose& T_world_pad,
                                                   const RayCaster& object);

// Moves the open gripper from T_world_eef_start along its +z until the first link or pad touches
// the object or max_travel is used up. Returns the touching pose or nullopt when nothing was touched.
[[nodiscard]] std::optional<geometry::Pose> approach_until_contact(const Gripper& gripper,
                                                                   const GripperState& open_state,
                                                                   const RayCaster& object,
                                                                   const geometry::Pose& T_world_eef_start,
                                                                   double max_travel);

// CloseFingers from `start` (base rotation kept): each finger closes until its links touch or reach
// their limits; records Tactile Images of all pads when done and the swept link volume.
[[nodiscard]] GraspOutcome close_fingers(const Gripper& gripper, const GripperState& start,
                                         const RayCaster& object, const geometry::Pose& T_world_eef,
                                         const SenselNoise& noise, const CloseFingersOptions& options,
                                         Rng& rng);

// Single-sensor free space (§8.6), appended to origins/ends in the world frame: per sensel a ray from
// ray_length behind its foam base up to the base when the sensel is in contact (compression > 0), or
// on through the full foam (to base + z_max * normal) when it is not.
void sensel_free_rays(const sensor::SensorLayout& layout, const geometry::Pose& T_world_pad,
                      const std::vector<double>& compressions, double ray_length,
                      std::vector<Eigen::Vector3f>& origins, std::vector<Eigen::Vector3f>& ends);

}  // namespace haptoscope::sim
