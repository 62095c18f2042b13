#pragma once
// Folds a session's steps into the cumulative contact cloud and the free-space map, one step at a
// time (step t+1 costs only its own update plus the free-space cloud), and returns plain values.

#include <vector>

#include "core/features/tactile_feature_fusion.hpp"
#include "core/geometry/pose.hpp"
#include "core/mapping/contact_map.hpp"
#include "core/mapping/free_space_map.hpp"
#include "core/mapping/mapping_params.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::mapping {

struct StepMaps {
  int step = 0;
  bool valid = true;                 // Step::valid; an invalid step leaves both maps as they were
  geometry::Cloud cumulative_cloud;  // PC_cum,t (believed world frame)
  std::vector<int> acquired_step;    // per point of cumulative_cloud: step it was first acquired at
  // Per point of cumulative_cloud: unit outward normal fused from the Tactile Images' own sensel
  // fits (contact_normals.hpp) and 1 = on a contact patch border (ContactMap::boundary).
  std::vector<Eigen::Vector3d> cumulative_normals;
  std::vector<std::uint8_t> cumulative_boundary;
  // MappingParams::tactile_image_features only (else empty). Per point of cumulative_cloud: the Eq 9.1
  // running mean of the Tactile-Image FPFH of the images that observed it (all-zero when only border
  // sensels did; features/tactile_feature_fusion.hpp). Per contact point of this step (the order of
  // step_contact_points, PC_new of the movable method): its image's FPFH, all-zero on the image border.
  std::vector<features::Fpfh> cumulative_features;
  std::vector<features::Fpfh> step_features;
  geometry::Cloud free_space_cloud;  // PC_free,t (Eq 3.4)
  Box box;                           // B of Eq 3.4
  int new_contact_points = 0;        // raw contact points of this step (pads used for contact)
  int new_voxels = 0;                // voxels of PC_cum created by this step
  FreeSpaceUpdate free_update;       // cells this step marked occupied / free
  double fusion_ms = 0.0;            // sensor model + voxel fusion
  double octomap_ms = 0.0;           // occupancy update
  double free_cloud_ms = 0.0;        // free-space cloud extraction
};

class SessionMapper {
 public:
  SessionMapper(std::vector<session::SensorLayout> sensors, const MappingParams& params = {});

  // Processes the next step (steps must come in session order; step.index is taken as its number).
  [[nodiscard]] StepMaps add(const session::Step& step);

  [[nodiscard]] const ContactMap& contacts() const { return contacts_; }
  [[nodiscard]] const FreeSpaceMap& free_space() const { return free_space_; }
  [[nodiscard]] const MappingParams& params() const { return params_; }
  [[nodiscard]] int steps_processed() const { return steps_; }

 private:
  std::vector<session::SensorLayout> sensors_;
  MappingParams params_;
  ContactMap contacts_;
  features::TactileFeatureFusion tactile_features_;  // params.tactile_image_features only
  FreeSpaceMap free_space_;
  int steps_ = 0;
};

// Steps 0..last_step (all when last_step < 0 or past the end) of a session, one StepMaps per step.
[[nodiscard]] std::vector<StepMaps> map_session(const session::Session& session,
                                                const MappingParams& params = {}, int last_step = -1);

}  // namespace haptoscope::mapping
