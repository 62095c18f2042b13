#include "core/session/untrusted_open.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/session/session_limits.hpp"
#include "core/session/session_schema.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::session::detail {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kHeaderBytes = 100;  // SQLite database header

std::string hex32(std::uint32_t v) {
  std::array<char, 16> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%08X", v);
  return buf.data();
}

std::uint32_t big_endian_u32(const std::array<unsigned char, kHeaderBytes>& h, std::size_t at) {
  return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) | (std::uint32_t{h[at + 2]} << 8) |
         std::uint32_t{h[at + 3]};
}

bool exists_nonempty(const std::string& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && fs::file_size(p, ec) > 0 && !ec;
}

// "file:" URI with every byte outside the unreserved set percent-encoded (paths may hold ? # %).
std::string file_uri(const std::string& path, const char* query) {
  std::error_code ec;
  fs::path abs = fs::absolute(path, ec);
  const std::string p = ec ? path : abs.string();
  std::string uri = "file:";
  for (unsigned char c : p) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '/' || c == '-' || c == '_' || c == '.' || c == '~';
    if (plain) {
      uri += static_cast<char>(c);
    } else {
      std::array<char, 4> buf{};
      std::snprintf(buf.data(), buf.size(), "%%%02X", c);
      uri += buf.data();
    }
  }
  return uri + query;
}

// File-level checks that need no SQLite: existence, size, header magic, application_id.
Status check_file(const std::string& path, bool has_sidecar) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return make_error(path, "", "no such file");
  if (!fs::is_regular_file(st)) return make_error(path, "", "not a regular file, not a Haptoscope session");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return make_error(path, "", "cannot read size: " + ec.message());
  if (size == 0) return make_error(path, "", "empty file (0 bytes), not a Haptoscope session");

  std::array<unsigned char, kHeaderBytes> header{};
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(path, "", "cannot open for reading");
  in.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(header.size()));
  const auto got = static_cast<std::size_t>(in.gcount());
  static constexpr char kMagic[] = "SQLite format 3";  // 16 bytes with the terminating NUL
  if (got < kHeaderBytes || std::memcmp(header.data(), kMagic, sizeof(kMagic)) != 0)
    return make_error(path, "", "not an SQLite file (bad header), not a Haptoscope session");
  // With a leftover -wal the current page 1 may live in the log; PRAGMA application_id decides then.
  const std::uint32_t app = big_endian_u32(header, 68);
  if (!has_sidecar && app != static_cast<std::uint32_t>(kApplicationId))
    return make_error(path, "",
                      "not a Haptoscope session (foreign SQLite database, application_id " + hex32(app) +
                          ", expected " + hex32(static_cast<std::uint32_t>(kApplicationId)) + ")");
  return ok_status();
}

void harden(sqlite3* db) {
  sqlite3_extended_result_codes(db, 1);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_TRIGGER, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_VIEW, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DQS_DDL, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DQS_DML, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);  // reading never rewrites the file
  sqlite3_limit(db, SQLITE_LIMIT_LENGTH, kMaxBlobBytes);
  sqlite3_limit(db, SQLITE_LIMIT_SQL_LENGTH, 4096);
  sqlite3_limit(db, SQLITE_LIMIT_COLUMN, 64);
  sqlite3_limit(db, SQLITE_LIMIT_EXPR_DEPTH, 32);
  sqlite3_limit(db, SQLITE_LIMIT_COMPOUND_SELECT, 4);
  sqlite3_limit(db, SQLITE_LIMIT_VDBE_OP, 10000);
  sqlite3_limit(db, SQLITE_LIMIT_FUNCTION_ARG, 8);
  sqlite3_limit(db, SQLITE_LIMIT_ATTACHED, 0);
  sqlite3_limit(db, SQLITE_LIMIT_LIKE_PATTERN_LENGTH, 64);
  sqlite3_limit(db, SQLITE_LIMIT_VARIABLE_NUMBER, 16);
  sqlite3_limit(db, SQLITE_LIMIT_TRIGGER_DEPTH, 1);
  sqlite3_limit(db, SQLITE_LIMIT_WORKER_THREADS, 0);
  sqlite3_busy_timeout(db, 2000);  // a live recorder may be committing
}

Result<std::int64_t> pragma_int(sqlite3* db, const std::string& path, const char* sql) {
  Statement s(db, sql);
  if (!s.valid())
    return make_error(path, "", "damaged or not an SQLite database (SQLite: " + s.error() + ")");
  const int rc = s.step();
  if ((rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED)
    return make_error(path, "", "the session is locked by another process (still busy after 2 s)");
  if (rc != SQLITE_ROW)
    return make_error(path, "", "damaged or not an SQLite database (SQLite: " + last_error(db) + ")");
  return static_cast<std::int64_t>(sqlite3_column_int64(s.get(), 0));
}

Status check_schema(sqlite3* db, const std::string& path) {
  Statement type(db, "SELECT type FROM sqlite_schema WHERE name = ?1");
  Statement cols(db, "SELECT name FROM pragma_table_info(?1)");
  if (!type.valid() || !cols.valid())
    return make_error(path, "schema",
                      "cannot read the schema: " + (type.valid() ? cols.error() : type.error()));
  for (const TableSpec& table : schema_tables()) {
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
// The checks after opening (both modes): application_id, format version, schema.
Status check_opened(sqlite3* db, const std::string& path);
}  // namespace

Result<OpenedFile> open_untrusted_writable(const std::string& path) {
  const bool has_sidecar = exists_nonempty(path + "-wal") || exists_nonempty(path + "-journal");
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
  if (Status s = check_opened(db.get(), path); !s) return s.error();
  return OpenedFile{std::move(db), kFormatVersion};
}

Result<OpenedFile> open_untrusted(const std::string& path) {
  // A crashed or live writer leaves -wal (or, during creation, -journal): its committed steps are
  // only in that log, so the file is opened read-write (never created) for SQLite to use the log,
  // with query_only set and no checkpoint on close. Otherwise the file is opened immutable.
  const bool has_sidecar = exists_nonempty(path + "-wal") || exists_nonempty(path + "-journal");
  if (Status s = check_file(path, has_sidecar); !s) return s.error();

  sqlite3* raw = nullptr;
  int rc = SQLITE_OK;
  if (has_sidecar) {
    rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOFOLLOW, nullptr);
    if (rc != SQLITE_OK) {  // e.g. a read-only directory: SQLite can still read a WAL with an -shm
      sqlite3_close_v2(raw);
      raw = nullptr;
      rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOFOLLOW, nullptr);
    }
  } else {
    const std::string uri = file_uri(path, "?immutable=1");
    rc = sqlite3_open_v2(uri.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOFOLLOW,
                         nullptr);
  }
  DbHandle db(raw);
  if (rc != SQLITE_OK) return make_error(path, "", "cannot open: " + last_error(db.get()));
  harden(db.get());
  if (std::string err = exec(db.get(), "PRAGMA query_only=ON"); !err.empty())
    return make_error(path, "", "cannot open: " + err);
  if (Status s = check_opened(db.get(), path); !s) return s.error();
  return OpenedFile{std::move(db), kFormatVersion};
}

namespace {

Status check_opened(sqlite3* db, const std::string& path) {
  Result<std::int64_t> app = pragma_int(db, path, "PRAGMA application_id");
  if (!app) return app.error();
  if (*app != kApplicationId)
    return make_error(path, "",
                      "not a Haptoscope session (foreign SQLite database, application_id " +
                          hex32(static_cast<std::uint32_t>(*app)) + ", expected " +
                          hex32(static_cast<std::uint32_t>(kApplicationId)) + ")");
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
  // Migration policy (FORMAT.md): older formats are migrated in memory here, never on disk. Format 1
  // is the first, so no migration step exists yet and anything older is refused.
  if (*version < kFormatVersion)
    return make_error(path, "",
                      "format " + std::to_string(*version) + " is older than " +
                          std::to_string(kFormatVersion) + " and cannot be migrated");
  return check_schema(db, path);
}

}  // namespace

}  // namespace haptoscope::session::detail
