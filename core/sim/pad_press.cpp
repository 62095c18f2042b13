// Pressing the sensing pad onto the surface: align (wrist turn about the contact point), centre, and
// a guarded move along the pad normal up to the target compression (see pad_press.hpp).

#include "core/sim/pad_press.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "core/sim/contact_probe.hpp"
#include "core/sim/grasp.hpp"
#include "core/sim/gripper_body.hpp"

namespace haptoscope::sim {

namespace {

constexpr double kBodyProbeSpacing = 0.006;  // m, as the grasp's link probes

struct SurfaceContact {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  // outward, facing the pad
};

// The surface point nearest to the pad along its normal: the first front-face hit of the sensels'
// rays within z_max + search_distance of their foam bases.
std::optional<SurfaceContact> nearest_contact(const sensor::SensorLayout& layout,
                                              const geometry::Pose& T_world_pad, const RayCaster& object,
                                              double search_distance) {
  const Eigen::Vector3d a = T_world_pad.linear().col(2);
  double best = std::numeric_limits<double>::infinity();
  std::optional<SurfaceContact> contact;
  for (const Eigen::Vector2d& xy : layout.sensel_xy) {
    const Eigen::Vector3d base = T_world_pad * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    const std::optional<RayHit> hit = object.cast(base, a, layout.foam_thickness + search_distance);
    if (!hit || hit->normal.dot(a) >= 0.0 || hit->t >= best) continue;
    best = hit->t;
    contact = SurfaceContact{hit->point, hit->normal};
  }
  return contact;
}

// Travel along the pad normal from T_world_pad until the deepest sensel reaches `target` compression
// (rays are parallel to the motion, so this is exact for the noiseless pad); nullopt when a foam base
// starts inside the object or no sensel finds the surface within max_distance.
std::optional<double> press_travel(const sensor::SensorLayout& layout, const geometry::Pose& T_world_pad,
                                   const RayCaster& object, double max_distance, double target) {
  const Eigen::Vector3d a = T_world_pad.linear().col(2);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& xy : layout.sensel_xy) {
    const Eigen::Vector3d base = T_world_pad * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    const std::optional<RayHit> hit = object.cast(base, a, max_distance);
    if (!hit) continue;
    if (hit->normal.dot(a) > 0.0) return std::nullopt;  // leaving the object first: the base is inside
    nearest = std::min(nearest, hit->t);
  }
  if (!std::isfinite(nearest)) return std::nullopt;
  return nearest - layout.foam_thickness * (1.0 - target);
}

// Rotation about `pivot` followed by a translation, as a world-frame transform.
geometry::Pose turn_about(const Eigen::Matrix3d& R, const Eigen::Vector3d& pivot,
                          const Eigen::Vector3d& shift) {
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = R;
  T.translation() = pivot - R * pivot + shift;
  return T;
}

}  // namespace

bool gripper_penetrates(const Gripper& gripper, const GripperState& state, const RayCaster& object,
                        const geometry::Pose& T_world_eef) {
  const Bounds bounds = mesh_bounds(object.mesh());
  const auto inside = [&](const Eigen::Vector3d& w) {
    return bounds.touches_ball(w, 0.0) && inside_object(object, w);
  };
  for (const Eigen::Vector3d& p : palm_samples(gripper.geometry(), kBodyProbeSpacing))
    if (inside(T_world_eef * p)) return true;
  for (int link = 0; link < 2; ++link) {
    const std::vector<Eigen::Vector3d> samples =
        link_box_samples(gripper.geometry(), link, kBodyProbeSpacing, /*surface_only=*/true);
    for (int finger = 0; finger < 3; ++finger) {
      const geometry::Pose T = T_world_eef * gripper.T_eef_link(finger, link, state);
      for (const Eigen::Vector3d& p : samples)
        if (inside(T * p)) return true;
    }
  }
  return false;
}

namespace {

// press_pad at one joint state, with the misalignment tilts given.
std::optional<PadPress> press_at_state(const Gripper& gripper, int pad_id, const GripperState& state,
                                       const RayCaster& object, const geometry::Pose& T_world_eef,
                                       const PadPressOptions& options, double tilt_x, double tilt_y) {
  const sensor::SensorLayout& layout = gripper.pads()[static_cast<std::size_t>(pad_id)];
  const geometry::Pose T_eef_pad = gripper.T_eef_pad(pad_id, state);
  const geometry::Pose T_world_pad = T_world_eef * T_eef_pad;
  const std::optional<SurfaceContact> contact =
      nearest_contact(layout, T_world_pad, object, options.search_distance);
  if (!contact) return std::nullopt;

  // Target pad normal: minus the surface normal, tilted by the residual misalignment about two
  // in-plane axes (the pad's x projected onto the tangent plane, and the normal x that).
  const Eigen::Vector3d n = contact->normal.normalized();
  Eigen::Vector3d e1 = T_world_pad.linear().col(0) - T_world_pad.linear().col(0).dot(n) * n;
  if (e1.norm() < 1e-6) e1 = n.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3d e2 = n.cross(e1);
  const Eigen::Vector3d target_normal =
      (Eigen::AngleAxisd(tilt_x, e1) * Eigen::AngleAxisd(tilt_y, e2) * (-n)).normalized();

  // Full alignment: the minimal rotation taking the pad normal onto the target, at most max_turn.
  const Eigen::Vector3d a = T_world_pad.linear().col(2);
  Eigen::AngleAxisd full(Eigen::Quaterniond::FromTwoVectors(a, target_normal));
  full.angle() = std::min(full.angle(), options.max_turn);

  // Retry with halved adjustments when a link or the palm would penetrate; the last try is a plain
  // guarded press along the current pad normal.
  for (int attempt = 0; attempt <= options.penetration_retries + 1; ++attempt) {
    const double f = attempt > options.penetration_retries ? 0.0 : std::pow(0.5, attempt);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(f * full.angle(), full.axis()).toRotationMatrix();
    const Eigen::Vector3d normal = R * a;
    // Centre the pad over the contact point (in the pad plane).
    const Eigen::Vector3d centre = contact->point + R * (T_world_pad.translation() - contact->point);
    Eigen::Vector3d offset = contact->point - centre;
    offset -= offset.dot(normal) * normal;
    // Back off along the normal, then the guarded move.
    const double back = layout.foam_thickness + options.standoff;
    const geometry::Pose aligned = turn_about(R, contact->point, f * offset - back * normal) * T_world_eef;
    const std::optional<double> travel =
        press_travel(layout, aligned * T_eef_pad, object,
                     back + layout.foam_thickness + options.search_distance, options.target_compression);
    if (!travel || *travel < 0.0) continue;
    geometry::Pose pressed = aligned;
    pressed.translation() += *travel * normal;
    if (gripper_penetrates(gripper, state, object, pressed)) continue;
    return PadPress{pressed, state, f * full.angle(), f * offset.norm(), *travel - back};
  }
  return std::nullopt;
}

// Sensels of the pressed pad over 10 % compression (noiseless).
int pressed_sensels(const Gripper& gripper, int pad_id, const PadPress& press, const RayCaster& object) {
  const sensor::SensorLayout& layout = gripper.pads()[static_cast<std::size_t>(pad_id)];
  int n = 0;
  for (double c :
       pad_compressions(layout, press.T_world_eef * gripper.T_eef_pad(pad_id, press.state), object))
    n += c > 0.1 ? 1 : 0;
  return n;
}

}  // namespace

std::optional<PadPress> press_pad(const Gripper& gripper, int pad_id, const GripperState& state,
                                  const RayCaster& object, const geometry::Pose& T_world_eef,
                                  const PadPressOptions& options, Rng& rng) {
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  const double tilt_x = options.misalignment_sigma * standard_normal(rng);
  const double tilt_y = options.misalignment_sigma * standard_normal(rng);
  // A distal pad whose flexed finger cannot lie flat (the proximal link's inner face rises in front
  // of the distal pad's plane behind the joint) retries with the distal joint opened in equal steps.
  const std::size_t finger = static_cast<std::size_t>(pad_id / 2);
  const int tries = pad_id % 2 == 1 ? 1 + std::max(0, options.distal_fallbacks) : 1;
  for (int k = 0; k < tries; ++k) {
    GripperState s = state;
    s.distal[finger] = state.distal[finger] * (1.0 - static_cast<double>(k) / std::max(1, tries - 1));
    if (k > 0 && gripper_penetrates(gripper, s, object, T_world_eef)) continue;
    std::optional<PadPress> pressed =
        press_at_state(gripper, pad_id, s, object, T_world_eef, options, tilt_x, tilt_y);
    if (!pressed) continue;
    // The first contact may lie on an edge or far from the final patch: press again from the pressed
    // pose (its nearest contact now lies under the aligned pad) while that touches more sensels.
    int touching = pressed_sensels(gripper, pad_id, *pressed, object);
    for (int pass = 1; pass < options.passes; ++pass) {
      std::optional<PadPress> again = press_at_state(gripper, pad_id, pressed->state, object,
                                                     pressed->T_world_eef, options, tilt_x, tilt_y);
      if (!again) break;
      const int n = pressed_sensels(gripper, pad_id, *again, object);
      if (n <= touching) break;
      again->turn += pressed->turn;
      again->shift += pressed->shift;
      pressed = again;
      touching = n;
    }
    return pressed;
  }
  return std::nullopt;
}

}  // namespace haptoscope::sim
