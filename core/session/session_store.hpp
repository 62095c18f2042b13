#pragma once
// Reading and writing .hsession files (SQLite). Writers append one step per transaction (WAL), so a
// writer killed at any moment leaves a readable file with every completed step. Readers treat the
// file as untrusted input: defensive mode, bounded blobs and counts, errors as values.
// The file format is documented in sessions/FORMAT.md.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::session {

inline constexpr int kFormatVersion = 3;  // PRAGMA user_version (2: annotation tables, 3: recording_params)
inline constexpr int kApplicationId = 0x48415054;  // PRAGMA application_id, "HAPT"

class SessionWriter {
 public:
  // Creates a new session file and writes metadata, sensors and (when gt_object or gt_mesh_path is
  // non-empty) the ground-truth object in one transaction. Fails if the file exists unless
  // overwrite is true (then the file and its -wal/-shm/-journal are replaced).
  [[nodiscard]] static Result<std::unique_ptr<SessionWriter>> create(
      const std::string& path, const SessionMetadata& metadata, const std::vector<SensorLayout>& sensors,
      const std::string& gt_object, const std::string& gt_mesh_path, bool overwrite);
  SessionWriter() = default;
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;
  virtual ~SessionWriter() = default;

  // Appends one step (measurements and its ground-truth pose) in a single transaction.
  // step.index must equal the number of steps appended before (0, 1, 2, ...). The step is checked
  // against the limits and sensors first, so everything written can be read back.
  // Sessions created without ground truth must use the overload without a pose.
  [[nodiscard]] virtual Status append_step(const Step& step, const GroundTruthStep& truth) = 0;
  // Ground truth with the true wrist pose taken to be the believed one (no EEF error known).
  [[nodiscard]] virtual Status append_step(const Step& step, const geometry::Pose& T_world_object_true) = 0;
  [[nodiscard]] virtual Status append_step(const Step& step) = 0;

  // Number of steps committed so far.
  [[nodiscard]] virtual std::size_t steps_written() const = 0;

  // Checkpoints the WAL, leaves a single self-contained file (journal_mode=DELETE) and closes it.
  [[nodiscard]] virtual Status close() = 0;
};

// The true pose of an image's sensor (from the ground-truth wrist pose): T_world_eef_true *
// T_world_eef_believed^-1 * T_world_sensor_believed. Requires session.has_ground_truth.
[[nodiscard]] geometry::Pose true_sensor_pose(const Session& session, std::size_t step_index,
                                              const TactileImage& image);

// Reads a whole session. Every error message names the file, and where relevant the step and field.
[[nodiscard]] Result<Session> read_session(const std::string& path);

// What a session holds, without decoding images or free space (file browsers, `haptoscope info`).
// Runs the same header, version and schema checks as read_session.
struct SessionSummary {
  std::string path;
  int format_version = 0;
  SessionMetadata metadata;
  std::size_t steps = 0;
  std::size_t valid_steps = 0;
  std::size_t sensors = 0;
  bool has_ground_truth = false;
  std::string gt_object;
};
[[nodiscard]] Result<SessionSummary> read_session_summary(const std::string& path);

}  // namespace haptoscope::session
