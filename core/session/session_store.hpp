#pragma once
// Reading and writing .hsession files (SQLite). Writers append one step per transaction (WAL), so a
// writer killed at any moment leaves a readable file with every completed step. Readers treat the
// file as untrusted input: defensive mode, bounded blobs and counts, errors as values.

#include <memory>
#include <string>

#include "core/common/result.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::session {

inline constexpr int kFormatVersion = 1;
inline constexpr int kApplicationId = 0x48415054;  // "HAPT"

class SessionWriter {
 public:
  // Creates a new session file. Fails if the file exists unless overwrite is true.
  [[nodiscard]] static Result<std::unique_ptr<SessionWriter>> create(const std::string& path,
                                                                     const SessionMetadata& metadata,
                                                                     const std::vector<SensorLayout>& sensors,
                                                                     const std::string& gt_object,
                                                                     const std::string& gt_mesh_path,
                                                                     bool overwrite);
  virtual ~SessionWriter() = default;
  // Appends one step (measurements and its ground-truth pose) in a single transaction.
  [[nodiscard]] virtual Status append_step(const Step& step, const geometry::Pose& T_world_object_true) = 0;
  // Checkpoints the WAL and closes the file.
  [[nodiscard]] virtual Status close() = 0;
};

// Reads a whole session. Every error message names the file, and where relevant the step and field.
[[nodiscard]] Result<Session> read_session(const std::string& path);

}  // namespace haptoscope::session
