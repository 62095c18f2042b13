#pragma once
// The annotations of one session as plain values (sessions/FORMAT.md "Annotations"). They live in
// their own tables beside the measurements, which are never modified. Units: metres, radians.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::annotation {

enum class LabelKind { step, image };
[[nodiscard]] const char* to_string(LabelKind kind);

// One entry of the session's label set. Built-in labels (valid, invalid, slip, poor_contact; edge,
// no_edge, saturated) are in every annotated session and cannot be removed; users add their own.
struct LabelDefinition {
  std::string description;
  bool builtin = false;
};

// The step labels with a meaning for the engine (FORMAT.md): "invalid" skips the step, "valid"
// makes a step the recorder marked invalid count again. Other labels are for people and tools.
inline constexpr const char* kLabelValid = "valid";
inline constexpr const char* kLabelInvalid = "invalid";

struct Annotations {
  // (kind, label) -> definition: the per-session label set.
  std::map<std::pair<LabelKind, std::string>, LabelDefinition> labels;
  // The ground-truth object (database name) and per-step object poses in the believed world frame.
  // When set they replace the recorded ground truth for metrics (steps without an annotated pose
  // keep the recorded one).
  std::optional<std::string> ground_truth_object;
  std::map<int, geometry::Pose> ground_truth_poses;
  std::map<int, std::string> step_labels;                   // step -> label
  std::map<std::pair<int, int>, std::string> image_labels;  // (step, sensor id) -> label
  std::map<int, std::vector<int>> sensel_masks;             // sensor id -> dead sensels (sorted j)
  std::map<int, std::string> notes;                         // step (-1: the session) -> text
  std::map<int, std::string> bookmarks;                     // step -> name
};

// The built-in label set (what a session without annotation tables shows).
[[nodiscard]] Annotations default_annotations();

// What annotations are checked against: the session's steps, sensors and images.
struct SessionShape {
  int steps = 0;
  std::map<int, int> sensels;                   // sensor id -> rows * cols
  std::vector<std::vector<int>> image_sensors;  // per step: sensor ids with a Tactile Image
};

// Bounds (FORMAT.md): label names 1..64 characters of [A-Za-z0-9_.-]; object names and bookmark names
// 1..256 bytes; notes and label descriptions at most 64 KiB.
inline constexpr std::size_t kMaxLabelChars = 64;
inline constexpr std::size_t kMaxNameBytes = 256;
inline constexpr std::size_t kMaxNoteBytes = 64 * 1024;

}  // namespace haptoscope::annotation
