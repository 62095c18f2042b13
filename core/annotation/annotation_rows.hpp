#pragma once
// Private to the annotation module: the annotation tables <-> Annotations (FORMAT.md "Annotations").
// Reading treats the file as untrusted: every value's type, size and range is checked, and errors
// name the file, the table, the row and the field.

#include <sqlite3.h>

#include <optional>
#include <string>
#include <vector>

#include "core/annotation/annotation_edit.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/common/result.hpp"

namespace haptoscope::annotation::detail {

struct LoadedAnnotations {
  Annotations annotations;
  std::vector<HistoryEntry> history;
};

// The annotation tables of an open session in one read transaction; format 1: the built-in labels.
[[nodiscard]] Result<LoadedAnnotations> load_annotations(sqlite3* db, const std::string& path,
                                                         int format_version, const SessionShape& shape);

// Inserts/replaces (value) or deletes (nullopt) one row; "" on success, else SQLite's message.
[[nodiscard]] std::string write_row(sqlite3* db, const Key& key, const std::optional<Value>& value);

// Bounds on what a file may hold (FORMAT.md).
inline constexpr std::int64_t kMaxRowsPerTable = 200000;
inline constexpr std::int64_t kMaxHistoryRows = 100000;

}  // namespace haptoscope::annotation::detail
