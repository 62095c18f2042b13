// Grasp behaviours (§3.6): approach until contact and CloseFingers with the swept free-space volume.

#include "core/sim/grasp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include "core/sensor/sensor_model.hpp"
#include "core/sim/contact_probe.hpp"
#include "core/sim/gripper_body.hpp"

namespace haptoscope::sim {

namespace {

constexpr double kFullCompression = 1.0 - 1e-9;  // a step reaching this is undone (never bottom out)
constexpr double kBodyProbeSpacing = 0.006;      // surface samples of the link boxes for contact tests (m)
constexpr double kApproachBackOff = 1e-5;        // stop this short of the first touch (m): zero compression
constexpr double kContactThreshold = 0.1;        // §3.3, for GraspOutcome::contact_sensels
constexpr double kPreshapeContactCompression = 0.05;  // a sensel counts as touching for the pre-shape choice

// Contact and penetration tests of the links of one gripper at a fixed wrist pose.
class LinkProbe {
 public:
  LinkProbe(const Gripper& gripper, const RayCaster& object, const geometry::Pose& T_world_eef)
      : gripper_(gripper), object_(object), T_world_eef_(T_world_eef), bounds_(mesh_bounds(object.mesh())) {
    for (int link = 0; link < 2; ++link) {
      surface_[static_cast<std::size_t>(link)] =
          link_box_samples(gripper.geometry(), link, kBodyProbeSpacing, /*surface_only=*/true);
      const double length = link == 0 ? gripper.geometry().proximal_length : gripper.geometry().distal_length;
      reach_[static_cast<std::size_t>(link)] = 0.5 * Eigen::Vector3d(length, gripper.geometry().link_width,
                                                                     2.0 * gripper.geometry().link_thickness)
                                                         .norm();
    }
  }

  [[nodiscard]] std::vector<double> compressions(int pad_id, const GripperState& state) const {
    const sensor::SensorLayout& layout = gripper_.pads()[static_cast<std::size_t>(pad_id)];
    return pad_compressions_within(layout, T_world_eef_ * gripper_.T_eef_pad(pad_id, state), object_,
                                   bounds_);
  }

  [[nodiscard]] double max_compression(int pad_id, const GripperState& state) const {
    const std::vector<double> c = compressions(pad_id, state);
    return c.empty() ? 0.0 : *std::max_element(c.begin(), c.end());
  }

  // True when a sample of the link's rigid box lies inside the object.
  [[nodiscard]] bool penetrates(int finger, int link, const GripperState& state) const {
    const geometry::Pose T = T_world_eef_ * gripper_.T_eef_link(finger, link, state);
    const std::size_t l = static_cast<std::size_t>(link);
    if (!bounds_.touches_ball(T.translation(), reach_[l])) return false;
    for (const Eigen::Vector3d& p : surface_[l]) {
      const Eigen::Vector3d w = T * p;
      if (bounds_.touches_ball(w, 0.0) && inside_object(object_, w)) return true;
    }
    return false;
  }

  [[nodiscard]] bool free_point(const Eigen::Vector3d& p_world) const {
    return !bounds_.touches_ball(p_world, 0.0) || !inside_object(object_, p_world);
  }

 private:
  const Gripper& gripper_;
  const RayCaster& object_;
  const geometry::Pose& T_world_eef_;
  Bounds bounds_;
  std::array<std::vector<Eigen::Vector3d>, 2> surface_;
  std::array<double, 2> reach_{};
};

// The swept link volume in the EEF frame, one sample per voxel of the sample spacing.
class SweptVolume {
 public:
  SweptVolume(const Gripper& gripper, const LinkProbe& probe, const geometry::Pose& T_world_eef,
              double spacing)
      : gripper_(gripper), probe_(probe), T_world_eef_(T_world_eef), spacing_(spacing) {
    for (int link = 0; link < 2; ++link)
      volume_[static_cast<std::size_t>(link)] =
          link_box_samples(gripper.geometry(), link, spacing, /*surface_only=*/false);
  }

  void add_link(int finger, int link, const GripperState& state) {
    const geometry::Pose T_eef_link = gripper_.T_eef_link(finger, link, state);
    for (const Eigen::Vector3d& p_link : volume_[static_cast<std::size_t>(link)]) {
      const Eigen::Vector3d p = T_eef_link * p_link;
      const std::uint64_t key = voxel_key(p);
      if (seen_.count(key) != 0) continue;
      // Free by construction when no link penetrates; checked to be safe (a voxel stays open for a
      // later sample when this one is inside).
      if (!probe_.free_point(T_world_eef_ * p)) continue;
      seen_.insert(key);
      points_.push_back(p.cast<float>());
    }
  }

  void add_finger(int finger, const GripperState& state) {
    add_link(finger, 0, state);
    add_link(finger, 1, state);
  }

  [[nodiscard]] std::vector<Eigen::Vector3f> take() { return std::move(points_); }

 private:
  [[nodiscard]] std::uint64_t voxel_key(const Eigen::Vector3d& p) const {
    std::uint64_t key = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const auto cell = static_cast<std::int64_t>(std::floor(p[axis] / spacing_));
      key = (key << 21) | (static_cast<std::uint64_t>(cell + (1 << 20)) & 0x1FFFFFu);
    }
    return key;
  }

  const Gripper& gripper_;
  const LinkProbe& probe_;
  const geometry::Pose& T_world_eef_;
  double spacing_;
  std::array<std::vector<Eigen::Vector3d>, 2> volume_;
  std::unordered_set<std::uint64_t> seen_;
  std::vector<Eigen::Vector3f> points_;
};

// Closes one joint of a finger in joint_step increments (§3.6: "each individual finger is moved
// successively towards the object till there is contact"). A step is taken only when no moving pad would
// bottom out and no moving link would penetrate; the joint stops once a moving pad reaches the target.
void close_joint(int finger, bool distal, const Gripper& gripper, const LinkProbe& probe,
                 const CloseFingersOptions& options, SweptVolume* swept, GripperState& state) {
  const std::size_t f = static_cast<std::size_t>(finger);
  const GripperGeometry& g = gripper.geometry();
  const double limit = distal ? g.distal_max : g.proximal_max;
  const int first_link = distal ? 1 : 0;
  const double step = std::max(options.joint_step, 1e-4);
  for (;;) {
    GripperState candidate = state;
    double& q = distal ? candidate.distal[f] : candidate.proximal[f];
    if (q >= limit) return;
    q = std::min(q + step, limit);
    double deepest = 0.0;
    for (int link = first_link; link < 2; ++link) {
      const double c = probe.max_compression(2 * finger + link, candidate);
      if (c >= kFullCompression || probe.penetrates(finger, link, candidate)) return;  // back off this step
      deepest = std::max(deepest, c);
    }
    state = candidate;
    if (swept != nullptr)
      for (int link = first_link; link < 2; ++link) swept->add_link(finger, link, state);
    if (deepest >= options.target_compression) return;
  }
}

// Sensels of a finger's two pads over the contact compression (noiseless), to compare pre-shapes.
int finger_contacts(int finger, const LinkProbe& probe, const GripperState& state) {
  int n = 0;
  for (int link = 0; link < 2; ++link)
    for (double c : probe.compressions(2 * finger + link, state))
      n += c > kPreshapeContactCompression ? 1 : 0;
  return n;
}

// CloseFingers of one finger: with distal_preshapes > 1, the distal joint is first flexed to each of
// that many angles evenly spread over [its start, distal_max] (the first is the start angle itself),
// then the proximal and the distal joint close as usual; the pre-shape whose pads touch most wins
// (ties: the smaller angle). A pre-shape whose links penetrate at the start is skipped. Only the
// chosen closing is swept into the free space.
void close_finger(int finger, const Gripper& gripper, const LinkProbe& probe,
                  const CloseFingersOptions& options, SweptVolume& swept, GripperState& state) {
  const std::size_t f = static_cast<std::size_t>(finger);
  const int shapes = std::max(1, options.distal_preshapes);
  double chosen = state.distal[f];
  if (shapes > 1) {
    int best = -1;
    const double lo = state.distal[f], hi = gripper.geometry().distal_max;
    for (int k = 0; k < shapes; ++k) {
      GripperState trial = state;
      trial.distal[f] = lo + (hi - lo) * k / (shapes - 1);
      if (probe.penetrates(finger, 0, trial) || probe.penetrates(finger, 1, trial)) continue;
      close_joint(finger, /*distal=*/false, gripper, probe, options, nullptr, trial);
      close_joint(finger, /*distal=*/true, gripper, probe, options, nullptr, trial);
      const int n = finger_contacts(finger, probe, trial);
      if (n > best) {
        best = n;
        chosen = lo + (hi - lo) * k / (shapes - 1);
      }
    }
  }
  // The executed motion: flex the distal joint to the pre-shape, then close.
  state.distal[f] = chosen;
  swept.add_finger(finger, state);
  close_joint(finger, /*distal=*/false, gripper, probe, options, &swept, state);
  close_joint(finger, /*distal=*/true, gripper, probe, options, &swept, state);
}

}  // namespace

std::optional<geometry::Pose> approach_until_contact(const Gripper& gripper, const GripperState& open_state,
                                                     const RayCaster& object,
                                                     const geometry::Pose& T_world_eef_start,
                                                     double max_travel) {
  // Probe points in the EEF frame: every sensel's foam top, the link boxes' faces and the palm.
  std::vector<Eigen::Vector3d> probes = palm_samples(gripper.geometry(), kBodyProbeSpacing);
  for (const sensor::SensorLayout& pad : gripper.pads()) {
    const geometry::Pose T = gripper.T_eef_pad(pad.id, open_state);
    for (const Eigen::Vector2d& xy : pad.sensel_xy)
      probes.push_back(T * Eigen::Vector3d(xy.x(), xy.y(), pad.foam_thickness));
  }
  for (int finger = 0; finger < 3; ++finger) {
    for (int link = 0; link < 2; ++link) {
      const geometry::Pose T = gripper.T_eef_link(finger, link, open_state);
      for (const Eigen::Vector3d& p : link_box_samples(gripper.geometry(), link, kBodyProbeSpacing, true))
        probes.push_back(T * p);
    }
  }
  const Eigen::Vector3d dir = T_world_eef_start.linear().col(2);
  double travel = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : probes) {
    const std::optional<RayHit> hit = object.cast(T_world_eef_start * p, dir, max_travel);
    if (!hit) continue;
    // Front or back face alike: real meshes have open, single-sided parts (cup rims, labels), so a
    // back face first does not mean the probe starts inside (the start pose is outside by design).
    travel = std::min(travel, hit->t);
  }
  if (!std::isfinite(travel)) return std::nullopt;
  geometry::Pose T = T_world_eef_start;
  T.translation() += std::max(0.0, travel - kApproachBackOff) * dir;
  return T;
}

GraspOutcome close_fingers(const Gripper& gripper, const GripperState& start, const RayCaster& object,
                           const geometry::Pose& T_world_eef, const SenselNoise& noise,
                           const CloseFingersOptions& options, Rng& rng) {
  const LinkProbe probe(gripper, object, T_world_eef);
  SweptVolume swept(gripper, probe, T_world_eef, std::max(options.free_space_spacing, 1e-3));
  GraspOutcome outcome;
  outcome.state = start;
  for (int finger = 0; finger < 3; ++finger) swept.add_finger(finger, outcome.state);
  for (int finger = 0; finger < 3; ++finger) {
    if (options.hold[static_cast<std::size_t>(finger)]) continue;
    close_finger(finger, gripper, probe, options, swept, outcome.state);
  }
  outcome.swept_free_eef = swept.take();

  // Tactile Images are recorded when CloseFingers completes (§3.6), at the TRUE pad poses.
  for (const sensor::SensorLayout& pad : gripper.pads()) {
    const geometry::Pose T_world_pad = T_world_eef * gripper.T_eef_pad(pad.id, outcome.state);
    sensor::TactileImage image = simulate_pad(pad, T_world_pad, object, noise, rng);
    image.joint_angles = gripper.finger_joint_angles(pad.finger, outcome.state);
    for (int j = 0; j < static_cast<int>(image.signals.size()); ++j)
      if (sensor::calibrated_signal(pad, image, j) > kContactThreshold * pad.e_max) ++outcome.contact_sensels;
    outcome.images.push_back(std::move(image));
  }
  return outcome;
}

}  // namespace haptoscope::sim
