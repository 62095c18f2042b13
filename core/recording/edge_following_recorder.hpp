#pragma once
// The edge-following recorder (thesis §8.4-8.6, METHOD.md §8): one free-flying tactile sensor (hi-res
// by default) explores the object with exploration::EdgeFollower; every step records one Tactile
// Image, the sensor pose as the robot believed it (the sensor link is the end effector: T_world_eef =
// T_world_sensor), and single-sensor free-space rays (§8.6). Requests from RecordOptions::request_source
// steer the follower and are written into the step's action text. Called by record_session.

#include "core/recording/recorder.hpp"

namespace haptoscope::recording {

inline constexpr const char* kEdgeFollowingSensorName = "edge_sensor";

[[nodiscard]] Result<RecordSummary> record_edge_following(const RecordOptions& options,
                                                          const ProgressFn& progress);

}  // namespace haptoscope::recording
