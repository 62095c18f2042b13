// write_parts / read_parts / read_parts_summary: the parts table of a database file.

#include "core/database/part_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "core/database/blob_codec.hpp"
#include "core/database/db_sqlite.hpp"

namespace haptoscope::database {
namespace {

using detail::Stmt;

constexpr std::size_t kPointBytes = 24;
constexpr std::size_t kFeatureBytes = features::kFpfhSize * 4;
constexpr std::int64_t kMaxParts = 100000;
constexpr std::size_t kMaxPartPoints = 4000000;
constexpr std::int64_t kMaxPartFieldCells = 64LL * 1024 * 1024;

// The part_fields table (parts format 2). Created by write_parts in files of database format 2
// that predate it (the objects table is untouched).
constexpr const char* kPartFieldsSql =
    "CREATE TABLE IF NOT EXISTS part_fields (object_name TEXT NOT NULL, part_index INTEGER NOT NULL, "
    "df_resolution REAL NOT NULL, df_margin REAL NOT NULL, df_max_distance REAL NOT NULL, "
    "df_origin_x REAL NOT NULL, df_origin_y REAL NOT NULL, df_origin_z REAL NOT NULL, "
    "df_nx INTEGER NOT NULL, df_ny INTEGER NOT NULL, df_nz INTEGER NOT NULL, df_values BLOB NOT NULL, "
    "PRIMARY KEY (object_name, part_index))";
constexpr const char* kPartFieldColumns =
    "df_resolution, df_margin, df_max_distance, df_origin_x, df_origin_y, df_origin_z, df_nx, df_ny, "
    "df_nz, df_values";

std::vector<std::uint8_t> encode_pose(const geometry::Pose& T) {
  const std::array<double, 16> m = geometry::to_row_major(T);
  std::vector<std::uint8_t> out(16 * 8);
  std::memcpy(out.data(), m.data(), out.size());  // little-endian hosts only (as blob_codec)
  return out;
}

std::optional<geometry::Pose> decode_pose(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != 16 * 8) return std::nullopt;
  std::array<double, 16> m{};
  std::memcpy(m.data(), bytes.data(), bytes.size());
  for (double v : m)
    if (!std::isfinite(v)) return std::nullopt;
  const geometry::Pose T = geometry::from_row_major(m);
  // A rigid transform: orthonormal rotation with determinant +1, last row (0 0 0 1).
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0.0)
    return std::nullopt;
  if (std::abs(m[12]) + std::abs(m[13]) + std::abs(m[14]) > 0.0 || m[15] != 1.0) return std::nullopt;
  return T;
}

Result<detail::DbHandle> open_for_write(const std::string& path) {
  // The same checks as every reader first (header, application id, format, schema).
  if (auto ro = detail::open_untrusted(path); !ro) return ro.error();
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOFOLLOW, nullptr);
  detail::DbHandle db(raw);
  if (rc != SQLITE_OK)
    return make_error(path, "", "cannot open for writing: " + detail::last_error(db.get()));
  return db;
}

std::string where_of(const std::string& object, std::int64_t index) {
  return "part " + object + "#" + std::to_string(index);
}

// meta.parts_format: 0 without the key.
Result<int> parts_format_of(sqlite3* db, const std::string& path) {
  Stmt s(db, "SELECT value FROM meta WHERE key = 'parts_format'");
  if (!s.valid()) return make_error(path, "meta", s.error());
  const int rc = s.step();
  if (rc == SQLITE_DONE) return 0;
  if (rc != SQLITE_ROW || s.column_type(0) != SQLITE_TEXT)
    return make_error(path, "meta.parts_format", "expected text");
  const std::string v = s.column_text(0);
  if (v.empty() || v.size() > 6 || v.find_first_not_of("0123456789") != std::string::npos)
    return make_error(path, "meta.parts_format", "expected a positive integer, got \"" + v + "\"");
  return std::stoi(v);
}

// The distance field of the current part_fields row (columns in kPartFieldColumns order).
Result<geometry::DistanceField> read_field_row(const Stmt& s, const std::string& path,
                                               const std::string& where) {
  geometry::DistanceFieldParams dp;
  dp.resolution = s.column_double(0);
  dp.margin = s.column_double(1);
  dp.max_distance = s.column_double(2);
  const Eigen::Vector3d origin(s.column_double(3), s.column_double(4), s.column_double(5));
  const std::int64_t nx = s.column_int(6), ny = s.column_int(7), nz = s.column_int(8);
  if (nx < 2 || ny < 2 || nz < 2 || nx > 65536 || ny > 65536 || nz > 65536 ||
      nx * ny * nz > kMaxPartFieldCells || !(dp.resolution > 0.0) || !(dp.max_distance > 0.0) ||
      !(dp.margin >= 0.0) || !origin.allFinite())
    return make_error(path, where + " distance field",
                      "header out of range (df_nx/df_ny/df_nz 2..65536, at most " +
                          std::to_string(kMaxPartFieldCells) +
                          " cells, positive resolution and max_distance, finite origin)");
  const auto bytes = s.column_blob(9);
  const auto cells = static_cast<std::size_t>(nx * ny * nz);
  auto values = decode_u16(bytes, cells);
  if (!values)
    return make_error(path, where + " df_values",
                      std::to_string(bytes.size()) + " bytes, expected " + std::to_string(cells * 2) +
                          " (nx*ny*nz uint16)");
  geometry::DistanceField field;
  if (!field.assign(dp, origin,
                    Eigen::Vector3i(static_cast<int>(nx), static_cast<int>(ny), static_cast<int>(nz)),
                    std::move(*values)))
    return make_error(path, where + " df_values", "inconsistent distance field");
  return field;
}

}  // namespace

Status write_parts(const std::string& path, const std::vector<PartRecord>& parts,
                   const std::string& params_json) {
  auto db = open_for_write(path);
  if (!db) return db.error();
  std::set<std::string> objects;
  {
    Stmt s(db->get(), "SELECT name FROM objects");
    if (!s.valid()) return make_error(path, "objects", s.error());
    while (s.step() == SQLITE_ROW) objects.insert(s.column_text(0));
  }
  for (const PartRecord& p : parts) {
    if (!objects.contains(p.object_name))
      return make_error(path, where_of(p.object_name, p.part_index), "no such object in the database");
    if (p.features.size() != p.sparse_points.size())
      return make_error(path, where_of(p.object_name, p.part_index),
                        "features: " + std::to_string(p.features.size()) +
                            ", expected one per sparse point (" + std::to_string(p.sparse_points.size()) +
                            ")");
    if (p.distance_field.empty())
      return make_error(path, where_of(p.object_name, p.part_index),
                        "distance_field: empty (parts format " + std::to_string(kPartsFormat) +
                            " stores one per part, over its dense cloud)");
  }
  if (std::string e = detail::exec(db->get(), "BEGIN IMMEDIATE"); !e.empty())
    return make_error(path, "", "cannot write: " + e);
  const auto fail = [&](const std::string& where, const std::string& what) -> Status {
    (void)detail::exec(db->get(), "ROLLBACK");
    return make_error(path, where, what);
  };
  if (std::string e = detail::exec(db->get(), "DELETE FROM parts"); !e.empty()) return fail("parts", e);
  if (std::string e = detail::exec(db->get(), kPartFieldsSql); !e.empty()) return fail("part_fields", e);
  if (std::string e = detail::exec(db->get(), "DELETE FROM part_fields"); !e.empty())
    return fail("part_fields", e);
  Stmt ins_field(db->get(), std::string("INSERT INTO part_fields (object_name, part_index, ") +
                                kPartFieldColumns +
                                ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
  if (!ins_field.valid()) return fail("part_fields", ins_field.error());
  Stmt ins(db->get(), "INSERT INTO parts (" + detail::columns_csv(detail::part_columns()) +
                          ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  if (!ins.valid()) return fail("parts", ins.error());
  for (const PartRecord& p : parts) {
    ins.reset();
    ins.bind_text(1, p.object_name);
    ins.bind_int64(2, p.part_index);
    ins.bind_text(3, p.kind);
    const auto pose = encode_pose(p.T_object_part);
    const auto edge = encode_points(p.edge_points);
    const auto dense = encode_points(p.dense_points);
    const auto sparse = encode_points(p.sparse_points);
    const auto feats = encode_features(p.features);
    ins.bind_blob(4, pose);
    ins.bind_blob(5, edge);
    ins.bind_blob(6, dense);
    ins.bind_blob(7, sparse);
    ins.bind_blob(8, feats);
    if (ins.step() != SQLITE_DONE)
      return fail(where_of(p.object_name, p.part_index), detail::last_error(db->get()));
    const geometry::DistanceField& f = p.distance_field;
    ins_field.reset();
    ins_field.bind_text(1, p.object_name);
    ins_field.bind_int64(2, p.part_index);
    ins_field.bind_double(3, f.params().resolution);
    ins_field.bind_double(4, f.params().margin);
    ins_field.bind_double(5, f.params().max_distance);
    for (int k = 0; k < 3; ++k) ins_field.bind_double(6 + k, f.origin()[k]);
    for (int k = 0; k < 3; ++k) ins_field.bind_int64(9 + k, f.dims()[k]);
    const auto values = encode_u16(f.values());
    ins_field.bind_blob(12, values);
    if (ins_field.step() != SQLITE_DONE)
      return fail(where_of(p.object_name, p.part_index) + " distance field", detail::last_error(db->get()));
  }
  Stmt meta(db->get(),
            "INSERT OR REPLACE INTO meta (key, value) VALUES ('parts_params', ?1), "
            "('parts_format', ?2)");
  if (!meta.valid()) return fail("meta", meta.error());
  meta.bind_text(1, params_json);
  meta.bind_text(2, std::to_string(kPartsFormat));
  if (meta.step() != SQLITE_DONE) return fail("meta.parts_params", detail::last_error(db->get()));
  if (std::string e = detail::exec(db->get(), "COMMIT"); !e.empty()) return fail("", "cannot commit: " + e);
  return ok_status();
}

namespace {

Result<std::string> parts_params(sqlite3* db, const std::string& path) {
  Stmt s(db, "SELECT value FROM meta WHERE key = 'parts_params'");
  if (!s.valid()) return make_error(path, "meta", s.error());
  const int rc = s.step();
  if (rc == SQLITE_DONE) return std::string();
  if (rc != SQLITE_ROW || s.column_type(0) != SQLITE_TEXT)
    return make_error(path, "meta.parts_params", "expected text");
  return s.column_text(0);
}

}  // namespace

Result<std::vector<PartRecord>> read_parts(const std::string& path) {
  auto db = detail::open_untrusted(path);
  if (!db) return db.error();
  std::set<std::string> objects;
  {
    Stmt s(db->get(), "SELECT name FROM objects");
    if (!s.valid()) return make_error(path, "objects", s.error());
    while (s.step() == SQLITE_ROW) objects.insert(s.column_text(0));
  }
  Stmt s(db->get(), "SELECT " + detail::columns_csv(detail::part_columns()) +
                        " FROM parts ORDER BY object_name, part_index");
  if (!s.valid()) return make_error(path, "parts", "cannot read: " + s.error());
  std::vector<PartRecord> out;
  int rc = 0;
  while ((rc = s.step()) == SQLITE_ROW) {
    if (static_cast<std::int64_t>(out.size()) >= kMaxParts)
      return make_error(path, "parts", "more than " + std::to_string(kMaxParts) + " parts");
    PartRecord p;
    p.object_name = s.column_text(0);
    p.part_index = static_cast<int>(s.column_int(1));
    const std::string where = where_of(p.object_name, s.column_int(1));
    if (!objects.contains(p.object_name)) return make_error(path, where, "its object is not in the database");
    if (s.column_int(1) < 0 || s.column_int(1) > 100000)
      return make_error(path, where, "part_index: expected 0..100000");
    p.kind = s.column_text(2);
    if (p.kind != "edge") return make_error(path, where, "kind \"" + p.kind + "\": expected \"edge\"");
    auto pose = decode_pose(s.column_blob(3));
    if (!pose)
      return make_error(path, where + " T_object_part", "expected 16 finite float64 of a rigid transform");
    p.T_object_part = *pose;
    const auto cloud = [&](int c, const char* field, geometry::Cloud& dst) -> Status {
      const auto bytes = s.column_blob(c);
      if (bytes.size() % kPointBytes != 0 || bytes.size() / kPointBytes > kMaxPartPoints)
        return make_error(path, where + " " + field,
                          std::to_string(bytes.size()) +
                              " bytes: expected a multiple of 24 (x, y, z float64), at most " +
                              std::to_string(kMaxPartPoints) + " points");
      auto v = decode_points(bytes, bytes.size() / kPointBytes);
      if (!v) return make_error(path, where + " " + field, "non-finite coordinate");
      dst = std::move(*v);
      return ok_status();
    };
    if (Status st = cloud(4, "edge_points", p.edge_points); !st) return st.error();
    if (Status st = cloud(5, "dense_points", p.dense_points); !st) return st.error();
    if (Status st = cloud(6, "sparse_points", p.sparse_points); !st) return st.error();
    const auto fb = s.column_blob(7);
    if (fb.size() != p.sparse_points.size() * kFeatureBytes)
      return make_error(path, where + " features",
                        std::to_string(fb.size()) + " bytes, expected " +
                            std::to_string(p.sparse_points.size() * kFeatureBytes) +
                            " (one FPFH per sparse point)");
    auto f = decode_features(fb, p.sparse_points.size());
    if (!f) return make_error(path, where + " features", "non-finite value");
    p.features = std::move(*f);
    out.push_back(std::move(p));
  }
  if (rc != SQLITE_DONE)
    return make_error(path, "parts", "damaged database (SQLite: " + detail::last_error(db->get()) + ")");
  if (out.empty()) return out;
  auto format = parts_format_of(db->get(), path);
  if (!format) return format.error();
  if (*format > kPartsFormat)
    return make_error(path, "meta.parts_format",
                      "parts written by a newer Haptoscope (parts format " + std::to_string(*format) + " > " +
                          std::to_string(kPartsFormat) +
                          "); update Haptoscope or rebuild them with "
                          "haptoscope db build ... --out " +
                          path + " --parts");
  if (*format < kPartsFormat)
    return make_error(path, "meta.parts_format",
                      "parts written by an older Haptoscope (parts format " +
                          std::to_string(std::max(*format, 1)) + " < " + std::to_string(kPartsFormat) +
                          ": format 2 stores the parts' distance fields); "
                          "rebuild them with haptoscope db build ... --out " +
                          path + " --parts");
  Stmt f(db->get(), std::string("SELECT ") + kPartFieldColumns +
                        " FROM part_fields WHERE object_name = ?1 AND part_index = ?2");
  if (!f.valid()) return make_error(path, "part_fields", "cannot read: " + f.error());
  for (PartRecord& p : out) {
    const std::string where = where_of(p.object_name, p.part_index);
    f.reset();
    f.bind_text(1, p.object_name);
    f.bind_int64(2, p.part_index);
    const int frc = f.step();
    if (frc == SQLITE_DONE) return make_error(path, where + " distance field", "missing from part_fields");
    if (frc != SQLITE_ROW)
      return make_error(path, "part_fields",
                        "damaged database (SQLite: " + detail::last_error(db->get()) + ")");
    auto field = read_field_row(f, path, where);
    if (!field) return field.error();
    p.distance_field = std::move(*field);
  }
  return out;
}

Result<PartsSummary> read_parts_summary(const std::string& path) {
  auto db = detail::open_untrusted(path);
  if (!db) return db.error();
  PartsSummary out;
  auto params = parts_params(db->get(), path);
  if (!params) return params.error();
  out.params_json = *params;
  auto format = parts_format_of(db->get(), path);
  if (!format) return format.error();
  out.parts_format = *format;
  Stmt s(db->get(),
         "SELECT object_name, part_index, kind, length(edge_points), length(dense_points), "
         "length(sparse_points) FROM parts ORDER BY object_name, part_index");
  if (!s.valid()) return make_error(path, "parts", "cannot read: " + s.error());
  int rc = 0;
  while ((rc = s.step()) == SQLITE_ROW && static_cast<std::int64_t>(out.rows.size()) < kMaxParts) {
    PartsSummary::Row r;
    r.object_name = s.column_text(0);
    r.part_index = static_cast<int>(s.column_int(1));
    r.kind = s.column_text(2);
    r.edge_points = static_cast<std::size_t>(std::max<std::int64_t>(0, s.column_int(3))) / kPointBytes;
    r.dense_points = static_cast<std::size_t>(std::max<std::int64_t>(0, s.column_int(4))) / kPointBytes;
    r.sparse_points = static_cast<std::size_t>(std::max<std::int64_t>(0, s.column_int(5))) / kPointBytes;
    out.rows.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE && rc != SQLITE_ROW)
    return make_error(path, "parts", "damaged database (SQLite: " + detail::last_error(db->get()) + ")");
  if (!out.rows.empty() && out.parts_format == 0) out.parts_format = 1;
  return out;
}

}  // namespace haptoscope::database
