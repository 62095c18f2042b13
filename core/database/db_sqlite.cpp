#include "core/database/db_sqlite.hpp"

#include <array>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace haptoscope::database::detail {
namespace fs = std::filesystem;

Stmt::Stmt(sqlite3* db, std::string_view sql) {
  sqlite3_stmt* raw = nullptr;
  const int rc = sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()), 0, &raw, nullptr);
  if (rc != SQLITE_OK || raw == nullptr) {
    error_ = last_error(db);
    sqlite3_finalize(raw);
    return;
  }
  stmt_.reset(raw);
}

bool Stmt::bind(int index, std::int64_t v) { return sqlite3_bind_int64(get(), index, v) == SQLITE_OK; }
bool Stmt::bind(int index, double v) { return sqlite3_bind_double(get(), index, v) == SQLITE_OK; }
bool Stmt::bind(int index, std::string_view text) {
  return sqlite3_bind_text(get(), index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT) ==
         SQLITE_OK;
}
bool Stmt::bind_blob(int index, std::span<const std::uint8_t> bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) return false;
  if (bytes.empty()) return sqlite3_bind_zeroblob(get(), index, 0) == SQLITE_OK;
  return sqlite3_bind_blob(get(), index, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT) ==
         SQLITE_OK;
}
int Stmt::step() { return sqlite3_step(get()); }
void Stmt::reset() {
  sqlite3_reset(get());
  sqlite3_clear_bindings(get());
}
std::int64_t Stmt::column_int(int i) const { return sqlite3_column_int64(get(), i); }
double Stmt::column_double(int i) const { return sqlite3_column_double(get(), i); }
std::string Stmt::column_text(int i) const {
  const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(get(), i));
  return t ? std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(get(), i))) : std::string();
}
std::span<const std::uint8_t> Stmt::column_blob(int i) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(get(), i));
  const int n = sqlite3_column_bytes(get(), i);
  return p && n > 0 ? std::span<const std::uint8_t>(p, static_cast<std::size_t>(n))
                    : std::span<const std::uint8_t>();
}
int Stmt::column_type(int i) const { return sqlite3_column_type(get(), i); }

std::string exec(sqlite3* db, const char* sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &message);
  if (rc == SQLITE_OK) return {};
  std::string text = message != nullptr ? message : sqlite3_errstr(rc);
  sqlite3_free(message);
  return text;
}

std::string last_error(sqlite3* db) { return db == nullptr ? "out of memory" : sqlite3_errmsg(db); }

const std::vector<std::string>& object_columns() {
  static const std::vector<std::string> c = {
      "name", "source", "licence", "mesh_path", "units", "fit_max_length", "tags", "input_hash", "model_hash",
      "extent_x", "extent_y", "extent_z", "surface_area", "triangles", "coverage", "reachable",
      "coverage_of_reachable", "scan_iterations", "scan_hits", "fine_count", "coarse_count", "feature_count",
      "timings",
      // distance field header
      "df_resolution", "df_margin", "df_max_distance", "df_origin_x", "df_origin_y", "df_origin_z", "df_nx",
      "df_ny", "df_nz",
      // blobs
      "fine_points", "fine_normals", "coarse_points", "coarse_normals", "features", "df_values"};
  return c;
}

int object_column(std::string_view name) {
  const auto& c = object_columns();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] == name) return static_cast<int>(i);
  std::fprintf(stderr, "internal error: no objects column %.*s\n", static_cast<int>(name.size()),
               name.data());
  std::abort();
}

const std::vector<std::string>& part_columns() {
  static const std::vector<std::string> c = {"object_name", "part_index",   "kind",          "T_object_part",
                                             "edge_points", "dense_points", "sparse_points", "features"};
  return c;
}

std::string columns_csv(const std::vector<std::string>& columns) {
  std::string s;
  for (const auto& c : columns) s += (s.empty() ? "" : ", ") + c;
  return s;
}

const char* schema_sql() {
  return R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE objects (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE, source TEXT NOT NULL, licence TEXT NOT NULL, mesh_path TEXT NOT NULL,
  units TEXT NOT NULL, fit_max_length REAL NOT NULL, tags TEXT NOT NULL,
  input_hash TEXT NOT NULL, model_hash TEXT NOT NULL,
  extent_x REAL NOT NULL, extent_y REAL NOT NULL, extent_z REAL NOT NULL, surface_area REAL NOT NULL,
  triangles INTEGER NOT NULL, coverage REAL NOT NULL, reachable REAL NOT NULL,
  coverage_of_reachable REAL NOT NULL, scan_iterations INTEGER NOT NULL,
  scan_hits INTEGER NOT NULL, fine_count INTEGER NOT NULL, coarse_count INTEGER NOT NULL,
  feature_count INTEGER NOT NULL, timings TEXT NOT NULL,
  df_resolution REAL NOT NULL, df_margin REAL NOT NULL, df_max_distance REAL NOT NULL,
  df_origin_x REAL NOT NULL, df_origin_y REAL NOT NULL, df_origin_z REAL NOT NULL,
  df_nx INTEGER NOT NULL, df_ny INTEGER NOT NULL, df_nz INTEGER NOT NULL,
  fine_points BLOB NOT NULL, fine_normals BLOB NOT NULL, coarse_points BLOB NOT NULL,
  coarse_normals BLOB NOT NULL, features BLOB NOT NULL, df_values BLOB NOT NULL);
CREATE TABLE parts (
  object_name TEXT NOT NULL, part_index INTEGER NOT NULL, kind TEXT NOT NULL,
  T_object_part BLOB NOT NULL, edge_points BLOB NOT NULL, dense_points BLOB NOT NULL,
  sparse_points BLOB NOT NULL, features BLOB NOT NULL, PRIMARY KEY (object_name, part_index));
)sql";
}

namespace {

std::string hex32(std::uint32_t v) {
  std::array<char, 16> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%08X", v);
  return buf.data();
}

std::string file_uri(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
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
  return uri + "?immutable=1";
}

Status check_header(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return make_error(path, "", "no such file");
  if (!fs::is_regular_file(path, ec)) return make_error(path, "", "not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec || size == 0) return make_error(path, "", "empty file (0 bytes), not a Haptoscope database");
  std::array<unsigned char, 100> h{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
  static constexpr char kMagic[] = "SQLite format 3";
  if (in.gcount() < 100 || std::memcmp(h.data(), kMagic, sizeof(kMagic)) != 0)
    return make_error(path, "", "not an SQLite file (bad header), not a Haptoscope database");
  const std::uint32_t app = (std::uint32_t{h[68]} << 24) | (std::uint32_t{h[69]} << 16) |
                            (std::uint32_t{h[70]} << 8) | std::uint32_t{h[71]};
  if (app != static_cast<std::uint32_t>(kApplicationId))
    return make_error(path, "",
                      "not a Haptoscope database (foreign SQLite file, application_id " + hex32(app) +
                          ", expected " + hex32(static_cast<std::uint32_t>(kApplicationId)) + ")");
  // A page count in the header larger than the file: the file was cut short.
  const std::uint32_t page_size_raw = (std::uint32_t{h[16]} << 8) | std::uint32_t{h[17]};
  const std::uint64_t page_size = page_size_raw == 1 ? 65536 : page_size_raw;
  const std::uint32_t pages = (std::uint32_t{h[28]} << 24) | (std::uint32_t{h[29]} << 16) |
                              (std::uint32_t{h[30]} << 8) | std::uint32_t{h[31]};
  // The in-header page count is only valid when "version-valid-for" (offset 92) equals the change
  // counter (offset 24); files from very old SQLite versions may carry a stale count.
  const bool count_valid = std::memcmp(h.data() + 24, h.data() + 92, 4) == 0;
  if (count_valid && page_size > 0 && pages > 0 && static_cast<std::uint64_t>(pages) * page_size > size)
    return make_error(path, "",
                      "truncated file (" + std::to_string(size) + " bytes, the header promises " +
                          std::to_string(static_cast<std::uint64_t>(pages) * page_size) + ")");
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
  sqlite3_limit(db, SQLITE_LIMIT_LENGTH, kMaxBlobBytes);
  sqlite3_limit(db, SQLITE_LIMIT_SQL_LENGTH, 8192);
  sqlite3_limit(db, SQLITE_LIMIT_COLUMN, 64);
  sqlite3_limit(db, SQLITE_LIMIT_EXPR_DEPTH, 32);
  sqlite3_limit(db, SQLITE_LIMIT_COMPOUND_SELECT, 4);
  sqlite3_limit(db, SQLITE_LIMIT_ATTACHED, 0);
  sqlite3_limit(db, SQLITE_LIMIT_VARIABLE_NUMBER, 16);
  sqlite3_limit(db, SQLITE_LIMIT_TRIGGER_DEPTH, 1);
  sqlite3_limit(db, SQLITE_LIMIT_WORKER_THREADS, 0);
}

Result<std::int64_t> pragma_int(sqlite3* db, const std::string& path, const char* sql) {
  Stmt s(db, sql);
  if (!s.valid() || s.step() != SQLITE_ROW)
    return make_error(path, "", "damaged or not an SQLite database (SQLite: " + last_error(db) + ")");
  return s.column_int(0);
}

Status check_table(sqlite3* db, const std::string& path, const char* table,
                   const std::vector<std::string>& cols) {
  Stmt s(db, "SELECT name FROM pragma_table_info(?1)");
  if (!s.valid()) return make_error(path, "schema", "cannot read the schema: " + s.error());
  s.bind(1, std::string_view(table));
  std::vector<std::string> present;
  int rc = 0;
  while ((rc = s.step()) == SQLITE_ROW && present.size() < 256) present.push_back(s.column_text(0));
  if (rc != SQLITE_DONE && rc != SQLITE_ROW)
    return make_error(path, "schema", "damaged database (SQLite: " + last_error(db) + ")");
  if (present.empty()) return make_error(path, "schema", std::string("missing table ") + table);
  for (const auto& c : cols) {
    bool found = false;
    for (const auto& p : present) found = found || p == c;
    if (!found) return make_error(path, "schema", std::string("missing column ") + table + "." + c);
  }
  return ok_status();
}

}  // namespace

bool is_older_format(const std::string& path) {
  if (!check_header(path)) return false;
  std::array<unsigned char, 100> h{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
  if (in.gcount() < 100) return false;
  // PRAGMA user_version is the big-endian 4-byte integer at offset 60 of the header.
  const std::uint32_t v = (std::uint32_t{h[60]} << 24) | (std::uint32_t{h[61]} << 16) |
                          (std::uint32_t{h[62]} << 8) | std::uint32_t{h[63]};
  return v >= 1 && v < static_cast<std::uint32_t>(kFormatVersion);
}

Result<DbHandle> open_untrusted(const std::string& path) {
  if (Status s = check_header(path); !s) return s.error();
  sqlite3* raw = nullptr;
  const std::string uri = file_uri(path);
  const int rc = sqlite3_open_v2(uri.c_str(), &raw,
                                 SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOFOLLOW, nullptr);
  DbHandle db(raw);
  if (rc != SQLITE_OK) return make_error(path, "", "cannot open: " + last_error(db.get()));
  harden(db.get());
  if (std::string err = exec(db.get(), "PRAGMA query_only=ON"); !err.empty())
    return make_error(path, "", "cannot open: " + err);
  auto app = pragma_int(db.get(), path, "PRAGMA application_id");
  if (!app) return app.error();
  if (*app != kApplicationId)
    return make_error(
        path, "",
        "not a Haptoscope database (application_id " + hex32(static_cast<std::uint32_t>(*app)) + ")");
  auto version = pragma_int(db.get(), path, "PRAGMA user_version");
  if (!version) return version.error();
  if (*version > kFormatVersion)
    return make_error(path, "",
                      "written by a newer Haptoscope (database format " + std::to_string(*version) + " > " +
                          std::to_string(kFormatVersion) + "); update Haptoscope or rebuild the database");
  if (*version < 1)
    return make_error(path, "",
                      "database format " + std::to_string(*version) + " is not a Haptoscope format");
  if (*version < kFormatVersion)
    return make_error(path, "",
                      "written by an older Haptoscope (database format " + std::to_string(*version) + " < " +
                          std::to_string(kFormatVersion) +
                          ": format 2 adds the reachable surface and its coverage); rebuild it with "
                          "haptoscope db build ... --out " +
                          path + " (the old file is replaced)");
  if (Status s = check_table(db.get(), path, "meta", {"key", "value"}); !s) return s.error();
  if (Status s = check_table(db.get(), path, "objects", object_columns()); !s) return s.error();
  if (Status s = check_table(db.get(), path, "parts", part_columns()); !s) return s.error();
  return db;
}

}  // namespace haptoscope::database::detail
