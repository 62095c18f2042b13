#pragma once
// The annotation layer of an open session (issue 7): the plain C++ API the viewer and
// `haptoscope annotate` use. Reads annotations, applies edits, undoes and redoes them.
//
// - Every apply/undo/redo is ONE SQLite transaction (WAL, synchronous=FULL) holding the changed rows
//   and the history row, so a process killed at any moment loses at most the edit in flight.
// - The undo/redo stack is the session's annotation_history table: it survives closing the file, so
//   `haptoscope annotate --undo` undoes the viewer's last edit and vice versa. A new edit drops the
//   redo entries (as every editor does).
// - One editor at a time (AnnotationLock): a second open finds the lock taken and opens read-only,
//   read_only_reason() says why. Files that cannot be written (read-only file or directory) open
//   read-only too. A read-only store shows the annotations and refuses edits.
// - Format 1 sessions (no annotation tables) show the built-in label set; the first edit creates
//   the tables and sets user_version 2 in the same transaction.
// - Corrupt annotation rows are an error naming the table, the row and the field; the measurements
//   stay readable with read_session (which never reads annotation tables).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/annotation/annotation_edit.hpp"
#include "core/common/result.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::annotation {

struct HistoryEntry {
  std::int64_t seq = 0;
  std::string description;
  bool undone = false;  // true: on the redo stack
  std::string created_utc;
};

// The steps, sensors and images of a session (what annotations are checked against).
[[nodiscard]] SessionShape shape_of(const session::Session& session);

// The annotations of a session file, opened read-only as untrusted input (no lock taken).
// `session` is the session read from that file (read_session), checked against.
[[nodiscard]] Result<Annotations> read_annotations(const session::Session& session);
[[nodiscard]] Result<Annotations> read_annotations(const std::string& session_path);

struct OpenOptions {
  bool read_only = false;  // never edit (no lock, no write access needed)
};

class AnnotationStore {
 public:
  // Opens `session.path` for annotation. `session` is the session read from that path (its shape
  // checks the edits); use open_file when it has not been read yet.
  [[nodiscard]] static Result<std::unique_ptr<AnnotationStore>> open(const session::Session& session,
                                                                     const OpenOptions& options = {});
  [[nodiscard]] static Result<std::unique_ptr<AnnotationStore>> open_file(const std::string& path,
                                                                          const OpenOptions& options = {});
  ~AnnotationStore();  // checkpoints (one self-contained file again when no one else has it open)
  AnnotationStore(const AnnotationStore&) = delete;
  AnnotationStore& operator=(const AnnotationStore&) = delete;

  [[nodiscard]] const std::string& path() const;
  [[nodiscard]] bool read_only() const;
  // Why the store is read-only, e.g. "run.hsession is being annotated by pid 4711 on lab-pc: opened
  // read-only"; empty when editable.
  [[nodiscard]] const std::string& read_only_reason() const;
  [[nodiscard]] const Annotations& annotations() const;
  [[nodiscard]] const SessionShape& shape() const;

  // Applies an edit (the `before` of each change is taken from the current state; changes that
  // change nothing are dropped; an edit that changes nothing is not recorded). The new state is
  // checked first (check_annotations): a problem is returned and nothing is written.
  [[nodiscard]] Status apply(Edit edit);
  [[nodiscard]] Status undo();  // the last applied edit
  [[nodiscard]] Status redo();  // the last undone edit
  [[nodiscard]] bool can_undo() const;
  [[nodiscard]] bool can_redo() const;
  [[nodiscard]] std::optional<std::string> undo_description() const;
  [[nodiscard]] std::optional<std::string> redo_description() const;
  [[nodiscard]] const std::vector<HistoryEntry>& history() const;  // oldest first

  // Re-reads annotations and history from the file (a read-only viewer following another editor).
  [[nodiscard]] Status reload();

  struct Impl;

 private:
  explicit AnnotationStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptoscope::annotation
