// load_database / read_database_info: the untrusted reader of .hdb files.

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/database/blob_codec.hpp"
#include "core/database/database.hpp"
#include "core/database/db_sqlite.hpp"

namespace haptoscope::database {
namespace {

using detail::Stmt;

constexpr int kInfoColumns = 30;  // object_columns()[0 .. 29]: metadata and the distance-field header

Result<std::string> meta_value(sqlite3* db, const std::string& path, const char* key) {
  Stmt s(db, "SELECT value FROM meta WHERE key = ?1");
  if (!s.valid()) return make_error(path, "meta", "cannot read: " + s.error());
  s.bind(1, std::string_view(key));
  const int rc = s.step();
  if (rc == SQLITE_DONE) return make_error(path, std::string("meta.") + key, "missing");
  if (rc != SQLITE_ROW)
    return make_error(path, "meta", "damaged database (SQLite: " + detail::last_error(db) + ")");
  if (s.column_type(0) != SQLITE_TEXT) return make_error(path, std::string("meta.") + key, "expected text");
  return s.column_text(0);
}

StageTimes parse_times(const std::string& text) {
  StageTimes t;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return t;
  const auto get = [&](const char* k) {
    return j.contains(k) && j[k].is_number() ? j[k].get<double>() : 0.0;
  };
  t.load = get("load");
  t.scan = get("scan");
  t.merge = get("merge");
  t.normals = get("normals");
  t.features = get("features");
  t.distance_field = get("distance_field");
  t.write = get("write");
  return t;
}

std::vector<std::string> parse_tags(const std::string& text) {
  std::vector<std::string> tags;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_array()) return tags;
  for (const auto& t : j)
    if (t.is_string() && tags.size() < 64) tags.push_back(t.get<std::string>());
  return tags;
}

// Reads the metadata columns of the current row; `where` is the error prefix.
Result<ObjectInfo> read_info_row(const Stmt& s, const std::string& path) {
  ObjectInfo o;
  o.name = s.column_text(0);
  const std::string where = "object \"" + o.name + "\"";
  if (o.name.empty() || o.name.size() > 256)
    return make_error(path, "objects.name", "empty or longer than 256");
  const int text_columns[] = {1, 2, 3, 4, 6, 7, 8, 20};
  for (int c : text_columns)
    if (s.column_type(c) != SQLITE_TEXT)
      return make_error(path, where,
                        detail::object_columns()[static_cast<std::size_t>(c)] + ": expected text");
  o.source = s.column_text(1);
  o.licence = s.column_text(2);
  o.mesh_path = s.column_text(3);
  o.units = s.column_text(4);
  o.fit_max_length = s.column_double(5);
  o.tags = parse_tags(s.column_text(6));
  o.input_hash = s.column_text(7);
  o.model_hash = s.column_text(8);
  o.extent = {s.column_double(9), s.column_double(10), s.column_double(11)};
  o.surface_area = s.column_double(12);
  const auto count = [&](int c, std::int64_t max, std::size_t& out) -> Status {
    const std::int64_t v = s.column_int(c);
    if (s.column_type(c) != SQLITE_INTEGER || v < 0 || v > max)
      return make_error(path, where,
                        detail::object_columns()[static_cast<std::size_t>(c)] +
                            ": expected an integer in 0.." + std::to_string(max));
    out = static_cast<std::size_t>(v);
    return ok_status();
  };
  if (Status st = count(13, 1LL << 40, o.triangles); !st) return st.error();
  o.coverage = s.column_double(14);
  o.scan_iterations = static_cast<int>(std::clamp<std::int64_t>(s.column_int(15), 0, 1 << 30));
  o.scan_hits = static_cast<int>(std::clamp<std::int64_t>(s.column_int(16), 0, 1LL << 30));
  if (Status st = count(17, detail::kMaxFinePoints, o.fine_count); !st) return st.error();
  if (Status st = count(18, detail::kMaxCoarsePoints, o.coarse_count); !st) return st.error();
  if (Status st = count(19, detail::kMaxCoarsePoints, o.feature_count); !st) return st.error();
  if (o.feature_count != o.coarse_count)
    return make_error(path, where,
                      "feature_count " + std::to_string(o.feature_count) + " != coarse_count " +
                          std::to_string(o.coarse_count));
  o.times = parse_times(s.column_text(20));
  if (!o.extent.allFinite() || !std::isfinite(o.coverage) || o.coverage < 0.0 || o.coverage > 1.0)
    return make_error(path, where, "extent or coverage out of range");
  return o;
}

// The content hash in meta must match the objects' model hashes (an edited or mixed-up file).
Status check_content_hash(const DatabaseInfo& info, const std::string& path) {
  const std::string h = content_hash(info.objects);
  if (h != info.content_hash)
    return make_error(path, "meta.content_hash",
                      "content hash mismatch (stored " + info.content_hash.substr(0, 16) +
                          "..., objects give " + h.substr(0, 16) +
                          "...): the file was edited or damaged; rebuild it");
  return ok_status();
}

Result<DatabaseInfo> read_info(sqlite3* db, const std::string& path, bool with_objects) {
  DatabaseInfo info;
  info.path = path;
  info.format_version = detail::kFormatVersion;
  auto pj = meta_value(db, path, "params_json");
  if (!pj) return pj.error();
  info.params_json = *pj;
  if (info.params_json.size() > 65536 || !parse_params_json(info.params_json, info.params))
    return make_error(path, "meta.params_json", "malformed build parameters");
  for (auto [key, out] :
       {std::pair{"params_hash", &info.params_hash}, std::pair{"tool_version", &info.tool_version},
        std::pair{"content_hash", &info.content_hash}}) {
    auto v = meta_value(db, path, key);
    if (!v) return v.error();
    *out = *v;
  }
  if (!with_objects) return info;
  Stmt count(db, "SELECT count(*) FROM objects");
  if (!count.valid() || count.step() != SQLITE_ROW)
    return make_error(path, "objects", "damaged database (SQLite: " + detail::last_error(db) + ")");
  if (count.column_int(0) > detail::kMaxObjects)
    return make_error(path, "objects", "more than " + std::to_string(detail::kMaxObjects) + " objects");
  std::vector<std::string> cols(detail::object_columns().begin(),
                                detail::object_columns().begin() + kInfoColumns);
  Stmt s(db, "SELECT " + detail::columns_csv(cols) + " FROM objects ORDER BY name");
  if (!s.valid()) return make_error(path, "objects", "cannot read: " + s.error());
  int rc = 0;
  while ((rc = s.step()) == SQLITE_ROW) {
    auto o = read_info_row(s, path);
    if (!o) return o.error();
    info.objects.push_back(std::move(*o));
  }
  if (rc != SQLITE_DONE)
    return make_error(path, "objects", "damaged database (SQLite: " + detail::last_error(db) + ")");
  if (Status st = check_content_hash(info, path); !st) return st.error();
  return info;
}

Status read_model(const Stmt& s, const std::string& path, const ObjectInfo& info, ObjectModel& m) {
  const std::string where = "object \"" + info.name + "\"";
  const auto blob_error = [&](const char* field, const std::string& what) {
    return make_error(path, where, std::string(field) + ": " + what);
  };
  const auto points = [&](int c, std::size_t n, const char* field, geometry::Cloud& out) -> Status {
    if (s.column_type(c) != SQLITE_BLOB && n > 0) return blob_error(field, "expected a blob");
    auto v = decode_points(s.column_blob(c), n);
    if (!v)
      return blob_error(field, std::to_string(s.column_blob(c).size()) + " bytes, expected " +
                                   std::to_string(n * 24) + " (" + std::to_string(n) +
                                   " x 3 float64), all finite");
    out = std::move(*v);
    return ok_status();
  };
  if (Status st = points(30, info.fine_count, "fine_points", m.fine_points); !st) return st;
  if (Status st = points(31, info.fine_count, "fine_normals", m.fine_normals); !st) return st;
  if (Status st = points(32, info.coarse_count, "coarse_points", m.coarse_points); !st) return st;
  if (Status st = points(33, info.coarse_count, "coarse_normals", m.coarse_normals); !st) return st;
  auto f = decode_features(s.column_blob(34), info.feature_count);
  if (!f)
    return blob_error("features", std::to_string(s.column_blob(34).size()) + " bytes, expected " +
                                      std::to_string(info.feature_count * 132) +
                                      " (N x 33 float32), all finite");
  m.features = std::move(*f);

  geometry::DistanceFieldParams dp;
  dp.resolution = s.column_double(21);
  dp.margin = s.column_double(22);
  dp.max_distance = s.column_double(23);
  const Eigen::Vector3d origin(s.column_double(24), s.column_double(25), s.column_double(26));
  const std::int64_t nx = s.column_int(27), ny = s.column_int(28), nz = s.column_int(29);
  if (nx < 0 || ny < 0 || nz < 0 || nx > 65536 || ny > 65536 || nz > 65536 ||
      nx * ny * nz > detail::kMaxFieldCells || !(dp.resolution > 0.0) || !(dp.max_distance > 0.0) ||
      !origin.allFinite())
    return blob_error("df_nx/df_ny/df_nz", "distance-field header out of range");
  auto values = decode_u16(s.column_blob(35), static_cast<std::size_t>(nx * ny * nz));
  if (!values)
    return blob_error("df_values", std::to_string(s.column_blob(35).size()) + " bytes, expected " +
                                       std::to_string(nx * ny * nz * 2) + " (nx*ny*nz uint16)");
  if (!m.distance_field.assign(
          dp, origin, Eigen::Vector3i(static_cast<int>(nx), static_cast<int>(ny), static_cast<int>(nz)),
          std::move(*values)))
    return blob_error("df_values", "inconsistent distance field");
  m.coverage = info.coverage;
  m.scan_iterations = info.scan_iterations;
  m.scan_hits = info.scan_hits;
  m.extent = info.extent;
  m.surface_area = info.surface_area;
  m.triangles = info.triangles;
  m.times = info.times;
  return ok_status();
}

}  // namespace

std::optional<std::size_t> Database::find(const std::string& name) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].info.name == name) return i;
  return std::nullopt;
}

Result<DatabaseInfo> read_database_info(const std::string& path) {
  auto db = detail::open_untrusted(path);
  if (!db) return db.error();
  return read_info(db->get(), path, true);
}

Result<Database> load_database(const std::string& path) {
  auto db = detail::open_untrusted(path);
  if (!db) return db.error();
  auto info = read_info(db->get(), path, false);
  if (!info) return info.error();
  Database out;
  out.info = std::move(*info);
  Stmt s(db->get(),
         "SELECT " + detail::columns_csv(detail::object_columns()) + " FROM objects ORDER BY name");
  if (!s.valid()) return make_error(path, "objects", "cannot read: " + s.error());
  std::vector<features::Fpfh> all_features;
  std::vector<features::FeatureRef> refs;
  int rc = 0;
  while ((rc = s.step()) == SQLITE_ROW) {
    if (out.objects.size() >= static_cast<std::size_t>(detail::kMaxObjects))
      return make_error(path, "objects", "more than " + std::to_string(detail::kMaxObjects) + " objects");
    auto oi = read_info_row(s, path);
    if (!oi) return oi.error();
    DatabaseObject obj;
    obj.info = std::move(*oi);
    if (Status st = read_model(s, path, obj.info, obj.model); !st) return st.error();
    const int index = static_cast<int>(out.objects.size());
    for (std::size_t i = 0; i < obj.model.features.size(); ++i) {
      all_features.push_back(obj.model.features[i]);
      refs.push_back({index, static_cast<int>(i)});
    }
    out.info.objects.push_back(obj.info);
    out.objects.push_back(std::move(obj));
  }
  if (rc != SQLITE_DONE)
    return make_error(path, "objects", "damaged database (SQLite: " + detail::last_error(db->get()) + ")");
  if (Status st = check_content_hash(out.info, path); !st) return st.error();
  // k-d trees (not stored: rebuilding is cheaper than validating a stored tree).
  for (auto& o : out.objects) o.fine_tree = geometry::KdTree(o.model.fine_points);
  out.feature_index = features::FeatureIndex(std::move(all_features), std::move(refs));
  return out;
}

}  // namespace haptoscope::database
