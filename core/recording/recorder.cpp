#include "core/recording/recorder.hpp"

#include "core/recording/edge_following_recorder.hpp"
#include "core/recording/recording_common.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <numbers>

#include "core/common/rng.hpp"
#include "core/common/version.hpp"
#include "core/exploration/random_grasp.hpp"
#include "core/exploration/widest_unexplored_cone.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_store.hpp"
#include "core/sim/corrosion.hpp"
#include "core/sim/grasp.hpp"
#include "core/sim/gripper.hpp"
#include "core/sim/pad_press.hpp"
#include "core/sim/ray_caster.hpp"
#include "core/sim/scenario_presets.hpp"

namespace haptoscope::recording {

namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

constexpr double kCumulativeLeaf = 0.002;  // believed cloud kept for WUC only (m)
constexpr int kMovableMinContacts = 40;    // METHOD.md §7: valid only with > 40 contact points
constexpr int kSingleContactPadId = 5;
constexpr int kDistalPreshapes = 4;       // CloseFingers: distal pre-flexions tried per finger (grasp.hpp)
constexpr double kSensingRetreat = 0.03;  // single-pad presets: back-off after the first touch (m)     //
                                          // middle finger (2), distal link (1): id = 2 * finger + link

// Wrist pose looking along -approach_from (z axis = approach direction) at `start`, with a roll.
Pose wrist_pose(const Vec3& start, const Vec3& approach_dir, double roll) {
  Pose T = Pose::Identity();
  T.linear() =
      geometry::frame_with_z_axis(approach_dir) * Eigen::AngleAxisd(roll, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = start;
  return T;
}

// Coupled base-joint angles of the Rotate-and-Touch grasps from one wrist pose, between the extremes.
double rotate_and_touch_angle(int index, int count, double max_rotation) {
  if (count <= 1) return 0.0;
  const double span = 0.8 * max_rotation;
  return -span + 2.0 * span * index / (count - 1);
}

Status validate(const RecordOptions& o) {
  if (o.steps < 1 || o.steps > 10000)
    return make_error("", "--steps", "must be between 1 and 10000, got " + std::to_string(o.steps));
  if (!(o.motion_sigma_t >= 0.0 && o.motion_sigma_t <= 0.2))
    return make_error("", "--motion-cm", "must be between 0 and 20 cm");
  if (o.out_path.empty()) return make_error("", "--out", "an output file is required");
  if (o.rotations_per_placement < 1) return make_error("", "rotations_per_placement", "must be >= 1");
  return ok_status();
}

// The exploration strategy's wrist placements (true poses: the simulated robot moves in the true world).
class Explorer {
 public:
  Explorer(Strategy strategy, const RecordOptions& options, const sim::Gripper& gripper,
           double sensing_retreat, int rotations_per_placement)
      : strategy_(strategy),
        options_(options),
        gripper_(gripper),
        sensing_retreat_(sensing_retreat),
        rotations_(rotations_per_placement) {}

  struct Placement {
    Pose T_world_eef;  // wrist pose for CloseFingers
    bool touched = false;
    double base_rotation = 0.0;
    std::string action;
  };

  Placement next(const sim::Mesh& world_mesh, const sim::RayCaster& caster, const Cloud& believed_cloud,
                 const Vec3& approximate_object_position, Rng& rng) {
    const sim::GripperState open;
    const double max_rotation = gripper_.geometry().base_rotation_max;
    std::uniform_real_distribution<double> roll(-std::numbers::pi, std::numbers::pi);
    if (strategy_ == Strategy::random_grasps) {
      const exploration::GraspTarget target =
          exploration::random_grasp_target(world_mesh, rng, options_.s_objmax);
      std::uniform_real_distribution<double> rotation(-max_rotation, max_rotation);
      return approach(target.T_world_eef_start, caster, open, rotation(rng), "random-grasp");
    }
    // Widest Unexplored Cone: a new wrist pose after the Rotate-and-Touch grasps of the last one.
    if (rotation_index_ == 0 || !placement_) {
      Vec3 axis;
      Vec3 vertex;
      if (believed_cloud.empty()) {
        axis = random_unit_vector(rng);  // first approach: the approximate object position is known
        vertex = approximate_object_position;
      } else {
        vertex = Vec3::Zero();
        for (const Vec3& p : believed_cloud) vertex += p;
        vertex /= static_cast<double>(believed_cloud.size());
        axis = exploration::widest_unexplored_cone(believed_cloud, vertex).axis;
      }
      const Vec3 start = vertex + axis * 2.0 * options_.s_objmax;
      placement_ = approach(wrist_pose(start, -axis, roll(rng)), caster, open, 0.0, "wuc-approach");
    }
    Placement p = *placement_;
    p.base_rotation = rotate_and_touch_angle(rotation_index_, rotations_, max_rotation);
    if (rotation_index_ > 0) p.action = "rotate-and-touch";
    rotation_index_ = (rotation_index_ + 1) % rotations_;
    return p;
  }

 private:
  Placement approach(const Pose& start, const sim::RayCaster& caster, const sim::GripperState& open,
                     double base_rotation, const std::string& action) {
    const double max_travel = 4.0 * options_.s_objmax;
    Placement p;
    p.base_rotation = base_rotation;
    if (auto touch = sim::approach_until_contact(gripper_, open, caster, start, max_travel)) {
      p.T_world_eef = *touch;
      // With a single sensing pad on the distal link, back off a little so that the fingertips rather
      // than the palm and proximal links close on the object (chosen by trial over the object set).
      p.T_world_eef.translation() -= touch->linear().col(2) * sensing_retreat_;
      p.touched = true;
      p.action = action;
    } else {
      // Missed: close the fingers where the wrist passed closest to the target.
      p.T_world_eef = start;
      p.T_world_eef.translation() += start.linear().col(2) * 2.0 * options_.s_objmax;
      p.action = action + "-missed";
    }
    return p;
  }

  Strategy strategy_;
  const RecordOptions& options_;
  const sim::Gripper& gripper_;
  double sensing_retreat_;  // m back along the approach after the first touch
  int rotations_;           // Rotate-and-Touch grasps per WUC wrist pose
  std::optional<Placement> placement_;
  int rotation_index_ = 0;
};

}  // namespace

bool parse_strategy(const std::string& text, Strategy& out) {
  if (text == "random-grasps") {
    out = Strategy::random_grasps;
    return true;
  }
  if (text == "wuc") {
    out = Strategy::wuc;
    return true;
  }
  if (text == "edge-following") {
    out = Strategy::edge_following;
    return true;
  }
  return false;
}

const char* to_string(Strategy strategy) {
  switch (strategy) {
    case Strategy::wuc:
      return "wuc";
    case Strategy::edge_following:
      return "edge-following";
    case Strategy::random_grasps:
      break;
  }
  return "random-grasps";
}

Result<RecordSummary> record_session(const RecordOptions& options, const ProgressFn& progress) {
  const auto started = std::chrono::steady_clock::now();
  if (Status valid = validate(options); !valid) return valid.error();
  if (options.strategy == Strategy::edge_following) return record_edge_following(options, progress);
  Result<sim::ScenarioPreset> preset = sim::preset_by_name(options.preset);
  if (!preset) return preset.error();
  Result<sim::LoadedMesh> loaded = sim::load_mesh(options.mesh_path, options.mesh_options);
  if (!loaded) return loaded.error();

  const std::uint64_t seed = options.seed;
  sim::Mesh object = loaded->mesh;
  if (preset->corroded)
    object = sim::corrode(object, sim::CorrosionParams{}, derive_seed(seed, kCorrosion, 0));

  const sensor::PadKind pad_kind = options.pad_kind.value_or(preset->default_pad);
  const sim::Gripper gripper(pad_kind);
  std::vector<sensor::SensorLayout> layouts = gripper.pads();
  Rng gain_rng(derive_seed(seed, kGains, 0));
  for (sensor::SensorLayout& layout : layouts)
    sim::draw_calibration_gains(layout, preset->sensel_noise.gain_spread, gain_rng);

  // Underwater / deep-sea: one pad (middle finger distal) senses contact; the other links only sweep
  // free space, so only that pad's Tactile Images are recorded.
  std::vector<int> recorded_pads;
  if (preset->single_contact_pad) {
    recorded_pads = {kSingleContactPadId};
  } else {
    for (const sensor::SensorLayout& layout : layouts) recorded_pads.push_back(layout.id);
  }
  std::vector<sensor::SensorLayout> recorded_layouts;
  for (int id : recorded_pads) recorded_layouts.push_back(layouts[static_cast<std::size_t>(id)]);

  session::SessionMetadata metadata;
  metadata.created_utc = utc_now();
  metadata.tool_version = kToolVersion;
  metadata.seed = seed;
  metadata.preset = preset->name;
  metadata.strategy = to_string(options.strategy);
  const std::string object_name = options.object_name.empty()
                                      ? std::filesystem::path(options.mesh_path).stem().string()
                                      : options.object_name;
  metadata.object = object_name;
  metadata.sensor_kind = sensor::to_string(pad_kind);
  metadata.movable = preset->movable;
  metadata.notes = options.notes;

  const std::string& gt_mesh =
      options.recorded_mesh_path.empty() ? options.mesh_path : options.recorded_mesh_path;
  auto writer = session::SessionWriter::create(options.out_path, metadata, recorded_layouts, object_name,
                                               gt_mesh, options.overwrite);
  if (!writer) return writer.error();

  Pose T_world_object = options.T_world_object.value_or(Pose::Identity());
  if (!options.T_world_object) {
    Rng pose_rng(derive_seed(seed, kObjectPose, 0));
    T_world_object = random_object_pose(pose_rng);
  }

  const sensor::SensorModelParams sensor_model;
  // Single-pad presets: Rotate-and-Touch turns fingers 0 and 1 only, which carry no sensing pad there,
  // so every step is a new WUC wrist pose (the middle finger's pad would repeat its last touch).
  Explorer explorer(options.strategy, options, gripper, preset->single_contact_pad ? kSensingRetreat : 0.0,
                    preset->single_contact_pad ? 1 : options.rotations_per_placement);
  Cloud believed_cloud;
  RecordSummary summary;
  std::unique_ptr<sim::RayCaster> caster;
  sim::Mesh world_mesh;

  // One exploration step's measurement from a wrist placement with the object in `world` (a ray
  // caster over the object at its pose of this step): CloseFingers (single-pad presets: the pressed
  // pad), the Tactile Images at the believed wrist pose, the free space; `contacts` counts the
  // recorded pads' contact sensels.
  struct Measured {
    session::Step step;
    Pose T_world_eef_true = Pose::Identity();
    Cloud points;  // believed world frame, for WUC
    int contacts = 0;
  };
  const auto measure = [&](int t, const Explorer::Placement& placement, const sim::RayCaster& world) {
    Measured m;
    sim::GripperState start;
    start.base_rotation = placement.base_rotation;
    Rng sensel_rng(derive_seed(seed, kSensel, static_cast<std::uint64_t>(t)));
    sim::CloseFingersOptions close_options;
    close_options.target_compression = 0.75;  // press to just below the signal peak (Fig. 3.4)
    close_options.distal_preshapes = kDistalPreshapes;
    // Tactile Images are recorded when CloseFingers completes (§3.6).
    sim::GraspOutcome grasp = sim::close_fingers(gripper, start, world, placement.T_world_eef,
                                                 preset->sensel_noise, close_options, sensel_rng);
    m.T_world_eef_true = placement.T_world_eef;
    if (preset->single_contact_pad) {
      // Press the sensing pad onto the surface (sim/pad_press.hpp): the middle finger keeps its
      // closed angles, the other fingers open while the wrist moves and close again afterwards.
      sim::GripperState hand = start;
      const std::size_t f = static_cast<std::size_t>(kSingleContactPadId / 2);
      hand.proximal[f] = grasp.state.proximal[f];
      hand.distal[f] = grasp.state.distal[f];
      Rng press_rng(derive_seed(seed, kPadPress, static_cast<std::uint64_t>(t)));
      if (const auto pressed = sim::press_pad(gripper, kSingleContactPadId, hand, world,
                                              placement.T_world_eef, sim::PadPressOptions{}, press_rng)) {
        m.T_world_eef_true = pressed->T_world_eef;
        close_options.hold[f] = true;
        Rng pressed_sensel_rng(derive_seed(seed, kSensel, static_cast<std::uint64_t>(t)));
        grasp = sim::close_fingers(gripper, pressed->state, world, m.T_world_eef_true, preset->sensel_noise,
                                   close_options, pressed_sensel_rng);
      }
    }

    // The robot records where it believes the wrist was: the EEF error enters the recorded poses,
    // not the true contact (METHOD.md §10).
    Rng eef_rng(derive_seed(seed, kEefError, static_cast<std::uint64_t>(t)));
    const Pose T_world_eef_believed = sim::sample_eef_error(*preset, eef_rng) * m.T_world_eef_true;

    session::Step& step = m.step;
    step.index = t;
    step.action = placement.action;
    step.T_world_eef = T_world_eef_believed;
    for (std::size_t k = 0; k < recorded_pads.size(); ++k) {
      sensor::TactileImage image = grasp.images[static_cast<std::size_t>(recorded_pads[k])];
      image.T_world_sensor = T_world_eef_believed * gripper.T_eef_pad(recorded_pads[k], grasp.state);
      const sensor::SensorLayout& layout = recorded_layouts[k];
      // The simulated pads have unit gains; the session's pads have calibration gains (§3.1).
      for (std::size_t j = 0; j < image.signals.size(); ++j)
        image.signals[j] = static_cast<float>(image.signals[j] * layout.gain[j]);
      m.contacts += count_contacts(image, layout, sensor_model.contact_threshold);
      const Cloud points = sensor::contact_points_world(image, layout, sensor_model);
      m.points.insert(m.points.end(), points.begin(), points.end());
      if (preset->single_contact_pad) {
        // Single-sensor free space (§8.6): rays behind every sensel's base, and through the foam of
        // the sensels the robot saw no contact on (from the measurement, not the simulation).
        sim::sensel_free_rays(layout, image.T_world_sensor,
                              sensor::compression_image(image, layout, sensor_model.contact_threshold),
                              gripper.geometry().link_thickness, step.free_space.ray_origins,
                              step.free_space.ray_ends);
      }
      step.images.push_back(std::move(image));
    }
    const Eigen::Isometry3f T_believed_f = T_world_eef_believed.cast<float>();
    step.free_space.points.reserve(grasp.swept_free_eef.size());
    for (const Eigen::Vector3f& p : grasp.swept_free_eef) step.free_space.points.push_back(T_believed_f * p);
    step.valid = preset->movable ? m.contacts > kMovableMinContacts : m.contacts > 0;
    return m;
  };

  for (int t = 0; t < options.steps; ++t) {
    // Movable objects (METHOD.md §7, §10, thesis §6.4): the object moves at every exploration step
    // after the first, by N(0, sigma_t) per axis and N(0, sigma_r) per rotation axis about its origin,
    // before the grasp, so the pads read it at its new pose; a step that turns out invalid (no more
    // than 40 contact sensels) did not move it ("the object was not moved in this iteration"): the
    // same grasp is simulated again with the object where it was, and that is what is recorded.
    Pose T_world_object_before = T_world_object;
    if (preset->movable && t > 0) {
      Rng motion_rng(derive_seed(seed, kObjectMotion, static_cast<std::uint64_t>(t)));
      const Pose motion =
          sim::sample_object_motion(options.motion_sigma_t, preset->motion_sigma_r, motion_rng);
      Pose moved = Pose::Identity();
      moved.linear() = motion.linear() * T_world_object.linear();
      moved.translation() = T_world_object.translation() + motion.translation();
      T_world_object = moved;
      caster.reset();
    }
    if (!caster) {
      world_mesh = transform_mesh(object, T_world_object);
      caster = std::make_unique<sim::RayCaster>(world_mesh);
    }
    Rng strategy_rng(derive_seed(seed, kStrategy, static_cast<std::uint64_t>(t)));
    const auto placement =
        explorer.next(world_mesh, *caster, believed_cloud, T_world_object.translation(), strategy_rng);
    Measured m = measure(t, placement, *caster);
    if (preset->movable && t > 0 && !m.step.valid) {
      T_world_object = T_world_object_before;  // an invalid step does not move the object
      world_mesh = transform_mesh(object, T_world_object);
      caster = std::make_unique<sim::RayCaster>(world_mesh);
      m = measure(t, placement, *caster);
    }

    session::Step& step = m.step;
    const int contacts = m.contacts;
    believed_cloud.insert(believed_cloud.end(), m.points.begin(), m.points.end());
    const session::GroundTruthStep truth{T_world_object, m.T_world_eef_true};
    if (Status appended = (*writer)->append_step(step, truth); !appended) return appended.error();

    believed_cloud = geometry::voxel_grid_filter(believed_cloud, kCumulativeLeaf);
    summary.steps += 1;
    summary.valid_steps += step.valid ? 1 : 0;
    summary.contact_points += contacts;
    if (progress)
      progress(StepReport{t, options.steps, step.valid, contacts,
                          static_cast<int>(step.free_space.points.size()), step.action});
  }
  if (Status closed = (*writer)->close(); !closed) return closed.error();
  summary.mesh_warnings = loaded->report.warnings;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

}  // namespace haptoscope::recording
