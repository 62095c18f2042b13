#pragma once
// Opens a session file as untrusted input: header magic, application_id and format version are
// checked before any table is read; SQLite runs in defensive mode with tight limits, without
// triggers, views or extensions; the schema is checked against session_schema.

#include <string>

#include "core/common/result.hpp"
#include "core/storage/sqlite_handle.hpp"

namespace haptoscope::session::detail {

struct OpenedFile {
  storage::DbHandle db;
  int format_version = 0;
};

// live = true: never `immutable=1`, even without a -wal: for following a file another connection
// is editing (the annotation layer's read-only view of a session being annotated).
[[nodiscard]] Result<OpenedFile> open_untrusted(const std::string& path, bool live = false);

// The same checks and defensive configuration, but read-write (never created, triggers and views
// off, checkpoint on close) for rewriting derived data (the results table). A read-only file or
// directory is an error that says so.
[[nodiscard]] Result<OpenedFile> open_untrusted_writable(const std::string& path);

}  // namespace haptoscope::session::detail
