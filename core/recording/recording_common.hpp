#pragma once
// Pieces shared by the recorder's strategies (recorder.cpp: gripper strategies,
// edge_following_recorder.cpp: the single-sensor edge follower). Internal to core/recording.

#include <cstdint>
#include <string>

#include "core/common/rng.hpp"
#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_types.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::recording {

// Purposes of the derived random streams (core/common/rng.hpp): one stream per concern and step, so
// that changing one concern (e.g. the strategy) does not change the draws of another.
enum Purpose : std::uint64_t {
  kObjectPose = 1,
  kStrategy = 2,
  kSensel = 3,
  kEefError = 4,
  kObjectMotion = 5,
  kGains = 6,
  kCorrosion = 7,
  kPadPress = 8,
};

[[nodiscard]] sim::Mesh transform_mesh(const sim::Mesh& mesh, const geometry::Pose& T);

[[nodiscard]] geometry::Vec3 random_unit_vector(Rng& rng);

// Uniformly distributed rotation (Shoemake 1992) and a position within 2 cm of the origin per axis.
[[nodiscard]] geometry::Pose random_object_pose(Rng& rng);

[[nodiscard]] std::string utc_now();  // ISO 8601, seconds, Z

// Sensels whose calibrated signal exceeds threshold * e_max.
[[nodiscard]] int count_contacts(const sensor::TactileImage& image, const sensor::SensorLayout& layout,
                                 double threshold);

}  // namespace haptoscope::recording
