#pragma once
// The contents of one exploration session (.hsession), as plain values. The SQLite layout that
// stores them is documented in sessions/FORMAT.md. Units: metres, radians.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_types.hpp"

namespace haptoscope::session {

// A recorder-side setting that shaped the measurements (format 3, table `recording_params`), e.g. the
// edge follower's contact-periphery threshold `edge_max_rise` (docs/parts.md): what a later replay of
// the session needs to see the data as the recorder saw it. Name: 1-64 of [a-z0-9_], unique; value finite.
struct RecordingParam {
  std::string name;
  double value = 0.0;
};

struct SessionMetadata {
  std::string created_utc;   // ISO 8601, e.g. 2026-12-13T04:41:07Z
  std::string tool_version;  // Haptoscope version that wrote the file
  std::uint64_t seed = 0;    // simulator seed (0 for hardware recordings)
  std::string preset;        // ground | underwater | deep-sea | movable | corroded | hardware
  std::string strategy;      // random-grasps | wuc | edge-following | manual
  std::string object;        // object name as the recorder knew it (may be empty for blind runs)
  std::string sensor_kind;   // standard | hi-res
  bool movable = false;      // the object may move between steps (METHOD.md §7)
  std::string notes;         // free text (the command line that recorded it, for simulations)
  std::vector<RecordingParam> recording_params;  // format 3; empty in format 1/2 files (none stored)
};

// The value of recording parameter `name`, if the session stores it.
[[nodiscard]] inline std::optional<double> recording_param(const SessionMetadata& m, std::string_view name) {
  for (const RecordingParam& p : m.recording_params)
    if (p.name == name) return p.value;
  return std::nullopt;
}

using sensor::SensorLayout;
using sensor::SignalCurve;
using sensor::TactileImage;

// Space known to be empty at this step, in the believed world frame (§3.5, §8.6).
struct FreeSpace {
  std::vector<Eigen::Vector3f> points;       // samples of the swept finger-link volume
  std::vector<Eigen::Vector3f> ray_origins;  // rays: every point from origin to end is free
  std::vector<Eigen::Vector3f> ray_ends;
};

struct Step {
  int index = 0;
  bool valid = true;   // recorder's verdict (movable: > 40 contact points)
  std::string action;  // what the explorer did, e.g. "wuc-approach", "rotate-and-touch"
  geometry::Pose T_world_eef = geometry::Pose::Identity();  // believed wrist pose
  std::vector<TactileImage> images;
  FreeSpace free_space;
};

// Ground truth, kept apart from the measurements: per step because movable objects move.
struct GroundTruth {
  std::string object;                          // object name
  std::string mesh_path;                       // mesh the simulator used (as given on the command line)
  std::vector<geometry::Pose> T_world_object;  // one per step, same order as Session::steps
  std::vector<geometry::Pose> T_world_eef;  // true wrist pose per step (the believed one has the EEF error)
};

// What the writer stores as ground truth for one step.
struct GroundTruthStep {
  geometry::Pose T_world_object = geometry::Pose::Identity();
  geometry::Pose T_world_eef = geometry::Pose::Identity();
};

struct Session {
  std::string path;  // file it was read from
  int format_version = 0;
  SessionMetadata metadata;
  std::vector<SensorLayout> sensors;
  std::vector<Step> steps;
  GroundTruth ground_truth;
  bool has_ground_truth = false;
};

}  // namespace haptoscope::session
