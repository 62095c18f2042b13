#pragma once
// Records a simulated exploration session (METHOD.md §8, §10): places the object, runs an exploration
// strategy with the simulated gripper, applies the preset's noise, and appends each step to a
// .hsession file as it completes (a killed recorder leaves every finished step readable).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/exploration/exploration_request.hpp"
#include "core/geometry/pose.hpp"
#include "core/mapping/cumulative_edges.hpp"
#include "core/sensor/sensor_layouts.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::recording {

enum class Strategy { random_grasps, wuc, edge_following };
[[nodiscard]] bool parse_strategy(const std::string& text, Strategy& out);
[[nodiscard]] const char* to_string(Strategy strategy);

// Feedback from recognition to the edge follower (§8.5): called before each step with the step index,
// the cumulative edges and the contact cloud measured so far; a returned request steers that step
// and is written into its action text (exploration::format_request). Empty: no feedback.
using RequestSource = std::function<std::optional<exploration::ExplorationRequest>(
    int step, const mapping::CumulativeEdges& edges, const geometry::Cloud& believed_cloud)>;

struct RecordOptions {
  std::string mesh_path;              // object mesh (already resolved from --object NAME)
  sim::MeshLoadOptions mesh_options;  // units and optional rescale
  std::string recorded_mesh_path;     // mesh path stored with the ground truth (default: mesh_path)
  std::string object_name;            // ground-truth name; defaults to the mesh file's stem
  std::string preset = "ground";      // ground | underwater | deep-sea | movable | corroded
  Strategy strategy = Strategy::wuc;
  int steps = 20;                           // exploration steps (Tactile Image sets) to record
  std::optional<sensor::PadKind> pad_kind;  // default: the preset's (hi-res for movable)
  double motion_sigma_t = 0.01;             // movable: N(0, sigma_t) per axis per step (m)
  std::uint64_t seed = 1;
  std::optional<geometry::Pose> T_world_object;  // initial object pose; random when empty
  double s_objmax = 0.20;                        // largest expected object size (m), Eq 3.4 / WUC sphere
  int rotations_per_placement = 3;  // WUC fine exploration: Rotate-and-Touch grasps per wrist pose
  std::string out_path;
  bool overwrite = false;
  std::string notes;             // stored in the metadata (the command line, for example)
  RequestSource request_source;  // edge-following only: the recogniser's requests (see RequestSource)
  double edge_max_rise = 1.0;    // edge-following only: EdgeFollowingParams::edge_max_rise (>= 1: off)
  bool end_approach = true;      // edge-following only: EdgeFollowingParams::end_approach
};

struct StepReport {
  int step = 0;
  int steps = 0;
  bool valid = false;
  int contact_points = 0;  // sensels over the contact threshold on the pads used for contact
  int free_points = 0;
  std::string action;
  int cumulative_edges = 0;  // edge-following: independent cumulative edges after the step
};

struct RecordSummary {
  int steps = 0;
  int valid_steps = 0;
  int contact_points = 0;
  double seconds = 0.0;
  std::vector<std::string> mesh_warnings;  // from the mesh loader: several parts, open edges, size
};

using ProgressFn = std::function<void(const StepReport&)>;

[[nodiscard]] Result<RecordSummary> record_session(const RecordOptions& options,
                                                   const ProgressFn& progress = {});

}  // namespace haptoscope::recording
