#include "core/recording/edge_following_recorder.hpp"

#include <chrono>
#include <filesystem>

#include "core/common/version.hpp"
#include "core/exploration/edge_following.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/recording/recording_common.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_store.hpp"
#include "core/sim/corrosion.hpp"
#include "core/sim/grasp.hpp"
#include "core/sim/ray_caster.hpp"
#include "core/sim/scenario_presets.hpp"

namespace haptoscope::recording {

namespace {

constexpr double kCumulativeLeaf = 0.002;  // believed contact cloud of the explorer (m)
constexpr double kFreeRayLength = 0.016;   // free-space rays start this far behind the foam base (m)

}  // namespace

Result<RecordSummary> record_edge_following(const RecordOptions& options, const ProgressFn& progress) {
  const auto started = std::chrono::steady_clock::now();
  Result<sim::ScenarioPreset> preset = sim::preset_by_name(options.preset);
  if (!preset) return preset.error();
  if (preset->movable)
    return make_error("", "--preset",
                      "edge-following explores a static object: use ground, underwater, "
                      "deep-sea or corroded, not movable");
  Result<sim::LoadedMesh> loaded = sim::load_mesh(options.mesh_path, options.mesh_options);
  if (!loaded) return loaded.error();
  const std::uint64_t seed = options.seed;
  sim::Mesh object = loaded->mesh;
  if (preset->corroded)
    object = sim::corrode(object, sim::CorrosionParams{}, derive_seed(seed, kCorrosion, 0));

  // One sensor (§8.6): hi-res unless asked otherwise. The simulation uses unit gains; the session's
  // layout carries the calibration gains that the recorded raw signals include (§3.1).
  const sensor::PadKind pad_kind = options.pad_kind.value_or(sensor::PadKind::hi_res);
  const sensor::SensorLayout sim_layout = sensor::make_pad_layout(pad_kind, 0, kEdgeFollowingSensorName);
  sensor::SensorLayout layout = sim_layout;
  Rng gain_rng(derive_seed(seed, kGains, 0));
  sim::draw_calibration_gains(layout, preset->sensel_noise.gain_spread, gain_rng);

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
  metadata.movable = false;
  metadata.notes = options.notes;
  // What a replay must know to see the edges the follower saw (docs/parts.md, "Recording parameters").
  metadata.recording_params = {{"edge_max_rise", options.edge_max_rise},
                               {"end_approach", options.end_approach ? 1.0 : 0.0}};
  const std::string& gt_mesh =
      options.recorded_mesh_path.empty() ? options.mesh_path : options.recorded_mesh_path;
  auto writer = session::SessionWriter::create(options.out_path, metadata, {layout}, object_name, gt_mesh,
                                               options.overwrite);
  if (!writer) return writer.error();

  geometry::Pose T_world_object = options.T_world_object.value_or(geometry::Pose::Identity());
  if (!options.T_world_object) {
    Rng pose_rng(derive_seed(seed, kObjectPose, 0));
    T_world_object = random_object_pose(pose_rng);
  }
  const sim::Mesh world_mesh = transform_mesh(object, T_world_object);
  const sim::RayCaster caster(world_mesh);

  exploration::EdgeFollowingParams params;
  params.s_objmax = options.s_objmax;
  params.edge_max_rise = options.edge_max_rise;
  params.end_approach = options.end_approach;
  exploration::EdgeFollower follower(sim_layout, params);
  const sensor::SensorModelParams sensor_model;
  geometry::Cloud believed_cloud;
  RecordSummary summary;
  for (int t = 0; t < options.steps; ++t) {
    std::optional<exploration::ExplorationRequest> request;
    if (options.request_source) request = options.request_source(t, follower.edges(), believed_cloud);
    Rng strategy_rng(derive_seed(seed, kStrategy, static_cast<std::uint64_t>(t)));
    const exploration::EdgeFollowingMove move =
        follower.next(caster, believed_cloud, T_world_object.translation(), request, strategy_rng);

    Rng sensel_rng(derive_seed(seed, kSensel, static_cast<std::uint64_t>(t)));
    sensor::TactileImage image =
        sim::simulate_pad(sim_layout, move.T_world_pad, caster, preset->sensel_noise, sensel_rng);
    for (std::size_t j = 0; j < image.signals.size(); ++j)
      image.signals[j] = static_cast<float>(image.signals[j] * layout.gain[j]);
    // The robot records where it believes the sensor was (METHOD.md §10).
    Rng eef_rng(derive_seed(seed, kEefError, static_cast<std::uint64_t>(t)));
    const geometry::Pose T_believed = sim::sample_eef_error(*preset, eef_rng) * move.T_world_pad;
    image.T_world_sensor = T_believed;

    session::Step step;
    step.index = t;
    step.action = move.action;
    if (move.followed_edge >= 0) step.action += ";edge=" + std::to_string(move.followed_edge);
    if (request) step.action += ";" + exploration::format_request(*request);
    step.T_world_eef = T_believed;
    const int contacts = count_contacts(image, layout, sensor_model.contact_threshold);
    sim::sensel_free_rays(layout, T_believed,
                          sensor::compression_image(image, layout, sensor_model.contact_threshold),
                          kFreeRayLength, step.free_space.ray_origins, step.free_space.ray_ends);
    const geometry::Cloud points = sensor::contact_points_world(image, layout, sensor_model);
    believed_cloud.insert(believed_cloud.end(), points.begin(), points.end());
    believed_cloud = geometry::voxel_grid_filter(believed_cloud, kCumulativeLeaf);
    // The explorer sees what was recorded: the calibrated image at the believed pose.
    sensor::TactileImage seen = image;
    for (std::size_t j = 0; j < seen.signals.size(); ++j)
      seen.signals[j] = static_cast<float>(sensor::calibrated_signal(layout, image, static_cast<int>(j)));
    follower.observe(seen, t);
    step.images.push_back(std::move(image));
    step.valid = contacts > 0;

    const session::GroundTruthStep truth{T_world_object, move.T_world_pad};
    if (Status appended = (*writer)->append_step(step, truth); !appended) return appended.error();
    summary.steps += 1;
    summary.valid_steps += step.valid ? 1 : 0;
    summary.contact_points += contacts;
    if (progress) {
      StepReport report{t,
                        options.steps,
                        step.valid,
                        contacts,
                        static_cast<int>(step.free_space.ray_origins.size()),
                        step.action,
                        0};
      report.cumulative_edges = static_cast<int>(follower.edges().edges().size());
      progress(report);
    }
  }
  if (Status closed = (*writer)->close(); !closed) return closed.error();
  summary.mesh_warnings = loaded->report.warnings;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

}  // namespace haptoscope::recording
