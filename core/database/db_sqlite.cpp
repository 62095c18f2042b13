#include "core/database/db_sqlite.hpp"

#include <cstdio>
#include <cstdlib>

#include "core/storage/untrusted_file.hpp"

namespace haptoscope::database::detail {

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

using storage::hex32;
using storage::pragma_int;

Status check_header(const std::string& path) {
  Result<storage::SqliteHeader> h = storage::read_sqlite_header(path, "database");
  if (!h) return h.error();
  if (h->application_id != static_cast<std::uint32_t>(kApplicationId))
    return make_error(path, "",
                      "not a Haptoscope database (foreign SQLite file, application_id " +
                          hex32(h->application_id) + ", expected " +
                          hex32(static_cast<std::uint32_t>(kApplicationId)) + ")");
  // A page count in the header larger than the file: the file was cut short. The in-header page
  // count is only valid when "version-valid-for" equals the change counter; files from very old
  // SQLite versions may carry a stale count.
  const std::uint64_t promised = static_cast<std::uint64_t>(h->page_count) * h->page_size;
  if (h->page_count_valid && h->page_size > 0 && h->page_count > 0 && promised > h->file_bytes)
    return make_error(path, "",
                      "truncated file (" + std::to_string(h->file_bytes) + " bytes, the header promises " +
                          std::to_string(promised) + ")");
  return ok_status();
}

// Limits for a database from someone else (docs/database.md).
void harden(sqlite3* db) {
  storage::HardeningLimits limits;
  limits.max_length = kMaxBlobBytes;
  limits.sql_length = 8192;
  storage::harden(db, limits);
}

Status check_table(sqlite3* db, const std::string& path, const char* table,
                   const std::vector<std::string>& cols) {
  Stmt s(db, "SELECT name FROM pragma_table_info(?1)");
  if (!s.valid()) return make_error(path, "schema", "cannot read the schema: " + s.error());
  s.bind_text(1, table);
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
  Result<storage::SqliteHeader> h = storage::read_sqlite_header(path, "database");
  // PRAGMA user_version is the big-endian 4-byte integer at offset 60 of the header.
  return h && h->user_version >= 1 && h->user_version < static_cast<std::uint32_t>(kFormatVersion);
}

Result<DbHandle> open_untrusted(const std::string& path) {
  if (Status s = check_header(path); !s) return s.error();
  sqlite3* raw = nullptr;
  const std::string uri = storage::file_uri(path, "?immutable=1");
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
