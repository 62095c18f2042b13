#pragma once
// Private to the database module: the schema and the defensive open used for files users exchange
// (the SQLite handles and hardening are core/storage). SQLite never appears in a public header.

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.hpp"
#include "core/storage/sqlite_handle.hpp"

namespace haptoscope::database::detail {

inline constexpr int kApplicationId = 0x48444231;  // PRAGMA application_id, "HDB1"
// PRAGMA user_version. Format 2 added objects.reachable and objects.coverage_of_reachable; format 1
// files are refused with a request to rebuild, and `db build --out` replaces them.
inline constexpr int kFormatVersion = 2;
inline constexpr const char* kFormatName = "haptoscope-database/2";

// Bounds for untrusted files (a database is a file users exchange).
inline constexpr int kMaxBlobBytes = 512 * 1024 * 1024;
inline constexpr std::int64_t kMaxObjects = 10000;
inline constexpr std::int64_t kMaxFinePoints = 4000000;
inline constexpr std::int64_t kMaxCoarsePoints = 1000000;
inline constexpr std::int64_t kMaxFieldCells = 128LL * 1024 * 1024;

using DbHandle = storage::DbHandle;
using Stmt = storage::Statement;
using storage::exec;
using storage::last_error;

// Columns of `objects` in storage order (metadata first, blobs last so that info queries never
// touch the blob overflow pages). The writer, the copier and the reader share this list.
[[nodiscard]] const std::vector<std::string>& object_columns();
// The index of `name` in object_columns() (a programming error when absent: aborts).
[[nodiscard]] int object_column(std::string_view name);
[[nodiscard]] const std::vector<std::string>& part_columns();
[[nodiscard]] std::string columns_csv(const std::vector<std::string>& columns);
[[nodiscard]] const char* schema_sql();

// Opens `path` read-only as untrusted input: header magic and application_id checked before SQLite
// reads anything, defensive mode, trusted_schema off, no triggers/views/extensions, bounded
// lengths, format version and schema checked.
[[nodiscard]] Result<DbHandle> open_untrusted(const std::string& path);

// True when `path` is a Haptoscope database of an older format (header magic, application_id and
// user_version read from the file header, without SQLite): such a file may be replaced by a build.
[[nodiscard]] bool is_older_format(const std::string& path);

}  // namespace haptoscope::database::detail
