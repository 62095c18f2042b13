#include "core/session/untrusted_open.hpp"

#include "core/session/session_limits.hpp"
#include "core/session/session_schema.hpp"
#include "core/session/session_store.hpp"
#include "core/storage/untrusted_file.hpp"

namespace haptoscope::session::detail {

using storage::DbHandle;
using storage::exec;
using storage::last_error;
using storage::pragma_int;
using storage::Statement;

namespace {

// File-level checks that need no SQLite: existence, size, header magic, application_id.
Status check_file(const std::string& path, bool has_sidecar) {
  Result<storage::SqliteHeader> header = storage::read_sqlite_header(path, "session");
  if (!header) return header.error();
  // With a leftover -wal the current page 1 may live in the log; PRAGMA application_id decides then.
  const std::uint32_t app = header->application_id;
  if (!has_sidecar && app != static_cast<std::uint32_t>(kApplicationId))
    return make_error(path, "",
                      "not a Haptoscope session (foreign SQLite database, application_id " +
                          storage::hex32(app) + ", expected " +
                          storage::hex32(static_cast<std::uint32_t>(kApplicationId)) + ")");
  return ok_status();
}

// Limits for a session from someone else (FORMAT.md "Reading").
void harden(sqlite3* db) {
  storage::HardeningLimits limits;
  limits.max_length = kMaxBlobBytes;
  limits.sql_length = 4096;
  limits.vdbe_ops = 10000;
  limits.function_args = 8;
  limits.like_pattern_length = 64;
  limits.busy_timeout_ms = 2000;         // a live recorder may be committing
  limits.no_checkpoint_on_close = true;  // reading never rewrites the file
  storage::harden(db, limits);
}

Status check_schema(sqlite3* db, const std::string& path, int format_version) {
  Statement type(db, "SELECT type FROM sqlite_schema WHERE name = ?1");
  Statement cols(db, "SELECT name FROM pragma_table_info(?1)");
  if (!type.valid() || !cols.valid())
    return make_error(path, "schema",
                      "cannot read the schema: " + (type.valid() ? cols.error() : type.error()));
  for (const TableSpec& table : schema_tables(format_version)) {
    type.reset();
    type.bind_text(1, table.name);
    const int rc = type.step();
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
      return make_error(path, "schema", "cannot read the schema: " + last_error(db));
    const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(type.get(), 0));
    if (rc == SQLITE_DONE || t == nullptr || std::string_view(t) != "table")
      return make_error(path, "schema", "missing table " + std::string(table.name));

    cols.reset();
    cols.bind_text(1, table.name);
    std::vector<std::string> present;
    int crc = 0;
    while ((crc = cols.step()) == SQLITE_ROW) {
      const auto* n = reinterpret_cast<const char*>(sqlite3_column_text(cols.get(), 0));
      if (n != nullptr) present.emplace_back(n);
      if (present.size() > 256) break;
    }
    if (crc != SQLITE_DONE && crc != SQLITE_ROW)
      return make_error(path, "schema",
                        "cannot read columns of " + std::string(table.name) + ": " + last_error(db));
    for (std::string_view column : table.columns) {
      bool found = false;
      for (const std::string& p : present) found = found || p == column;
      if (!found)
        return make_error(path, "schema",
                          "missing column " + std::string(table.name) + "." + std::string(column));
    }
  }
  return ok_status();
}

}  // namespace

namespace {
// The checks after opening (both modes): application_id, format version, schema. Returns the version.
Result<int> check_opened(sqlite3* db, const std::string& path);
}  // namespace

Result<OpenedFile> open_untrusted_writable(const std::string& path) {
  const bool has_sidecar =
      storage::exists_nonempty(path + "-wal") || storage::exists_nonempty(path + "-journal");
  if (Status s = check_file(path, has_sidecar); !s) return s.error();
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOFOLLOW, nullptr);
  DbHandle db(raw);
  if (rc != SQLITE_OK) return make_error(path, "", "cannot open for writing: " + last_error(db.get()));
  harden(db.get());
  // Writing results is the only change made through this connection: checkpoint when closing so a
  // finished session stays one file. Triggers stay off (only results rows are touched).
  sqlite3_db_config(db.get(), SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 0, nullptr);
  if (sqlite3_db_readonly(db.get(), "main") == 1)
    return make_error(path, "", "read-only file or directory: results cannot be stored");
  Result<int> version = check_opened(db.get(), path);
  if (!version) return version.error();
  return OpenedFile{std::move(db), *version};
}

Result<OpenedFile> open_untrusted(const std::string& path, bool live) {
  // A crashed or live writer leaves -wal (or, during creation, -journal): its committed steps are
  // only in that log, so the file is opened read-write (never created) for SQLite to use the log,
  // with query_only set and no checkpoint on close. Otherwise the file is opened immutable.
  const bool has_sidecar =
      storage::exists_nonempty(path + "-wal") || storage::exists_nonempty(path + "-journal");
  if (Status s = check_file(path, has_sidecar); !s) return s.error();

  sqlite3* raw = nullptr;
  int rc = SQLITE_OK;
  if (has_sidecar || live) {
    rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOFOLLOW, nullptr);
    if (rc != SQLITE_OK) {  // e.g. a read-only directory: SQLite can still read a WAL with an -shm
      sqlite3_close_v2(raw);
      raw = nullptr;
      rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOFOLLOW, nullptr);
    }
  } else {
    const std::string uri = storage::file_uri(path, "?immutable=1");
    rc = sqlite3_open_v2(uri.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOFOLLOW,
                         nullptr);
  }
  DbHandle db(raw);
  if (rc != SQLITE_OK) return make_error(path, "", "cannot open: " + last_error(db.get()));
  harden(db.get());
  if (std::string err = exec(db.get(), "PRAGMA query_only=ON"); !err.empty())
    return make_error(path, "", "cannot open: " + err);
  Result<int> version = check_opened(db.get(), path);
  if (!version) return version.error();
  return OpenedFile{std::move(db), *version};
}

namespace {

Result<int> check_opened(sqlite3* db, const std::string& path) {
  Result<std::int64_t> app = pragma_int(db, path, "PRAGMA application_id");
  if (!app) return app.error();
  if (*app != kApplicationId)
    return make_error(path, "",
                      "not a Haptoscope session (foreign SQLite database, application_id " +
                          storage::hex32(static_cast<std::uint32_t>(*app)) + ", expected " +
                          storage::hex32(static_cast<std::uint32_t>(kApplicationId)) + ")");
  Result<std::int64_t> version = pragma_int(db, path, "PRAGMA user_version");
  if (!version) return version.error();
  if (*version > kFormatVersion)
    return make_error(path, "",
                      "written by a newer Haptoscope (format " + std::to_string(*version) + " > " +
                          std::to_string(kFormatVersion) + "); update Haptoscope to read it");
  if (*version < 1)
    return make_error(path, "",
                      "format version " + std::to_string(*version) +
                          " is not a Haptoscope session format (expected 1 ... " +
                          std::to_string(kFormatVersion) + ")");
  // Migration policy (FORMAT.md): format 2 only adds the annotation tables, so a format 1 file is
  // read as it is (no annotations); core/annotation adds the tables on the first annotation write.
  // Format 3 only adds recording_params: a format 1/2 file is read as it is (none stored, the
  // readers' defaults apply); nothing adds the table to an old file (it describes the recording).
  static_assert(kFormatVersion == 3, "a new format needs its migration rule here");
  const int v = static_cast<int>(*version);
  if (Status s = check_schema(db, path, v); !s) return s.error();
  return v;
}

}  // namespace

}  // namespace haptoscope::session::detail
