#pragma once
// Pressing one sensing pad onto the surface (single-sensor presets, thesis §6.1.1, §8.6): after
// CloseFingers the pad usually touches with one edge only (a rigid flat pad meeting the surface at an
// angle reads a line of a few sensels). The operator / the arm's guarded move then turns the wrist
// about the pad's contact point until the pad lies on the local surface (up to a residual
// misalignment), centres the pad over that point and moves along the pad normal until the deepest
// sensel reaches the target compression (a contact threshold on compression). All poses are TRUE
// poses; the recorder applies the EEF error to what it records.

#include <optional>

#include "core/common/rng.hpp"
#include "core/geometry/pose.hpp"
#include "core/sim/gripper.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::sim {

struct PadPressOptions {
  double target_compression = 0.75;   // the guarded move stops when the deepest sensel reaches this
  double search_distance = 0.03;      // m: a pad without contact looks this far along its normal
  double max_turn = 1.0;              // rad: largest wrist turn that aligns the pad
  double misalignment_sigma = 0.035;  // rad: residual tilt N(0, sigma) about each in-plane pad axis
  double standoff = 0.01;             // m: the press starts this far behind the foam's reach
  int penetration_retries = 4;        // a pose that makes a link penetrate halves the adjustment
  int distal_fallbacks = 2;           // distal pads: then retry with the distal joint opened in this
                                      // many equal steps (to straight)
  int passes = 3;                     // presses from the pressed pose while they touch more sensels
};

struct PadPress {
  geometry::Pose T_world_eef;  // wrist pose with the pad pressed
  GripperState state;          // joint state of the press (the distal joint may have opened)
  double turn = 0.0;           // rad: the wrist turn applied
  double shift = 0.0;          // m: the in-plane wrist shift applied
  double press = 0.0;          // m: travel along the pad normal from the aligned standoff
};

// The pressed wrist pose for pad `pad_id` of `gripper` at joint state `state` (the fingers keep
// their angles; a distal pad's finger may open its distal joint, see distal_fallbacks), starting
// from `T_world_eef`. nullopt when the pad finds no surface within search_distance, or when every
// adjusted pose (halved penetration_retries times, at each distal opening) makes a link or the palm
// penetrate the object: the caller keeps the unpressed grasp. Draws two standard normals (the
// misalignment) from `rng`.
[[nodiscard]] std::optional<PadPress> press_pad(const Gripper& gripper, int pad_id, const GripperState& state,
                                                const RayCaster& object, const geometry::Pose& T_world_eef,
                                                const PadPressOptions& options, Rng& rng);

// True when a sample of a link box or the palm at (T_world_eef, state) lies inside the object.
[[nodiscard]] bool gripper_penetrates(const Gripper& gripper, const GripperState& state,
                                      const RayCaster& object, const geometry::Pose& T_world_eef);

}  // namespace haptoscope::sim
