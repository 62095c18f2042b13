// load_database / read_database_info: the untrusted reader of .hdb files.

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/database/blob_codec.hpp"
#include "core/database/database.hpp"
#include "core/database/db_sqlite.hpp"

namespace haptoscope::database {
namespace {

using detail::Stmt;

// Column indices by name (object_columns() order): the metadata and distance-field header come
// first, the blobs from fine_points on.
int col(std::string_view name) { return detail::object_column(name); }

Result<std::string> meta_value(sqlite3* db, const std::string& path, const char* key) {
  Stmt s(db, "SELECT value FROM meta WHERE key = ?1");
  if (!s.valid()) return make_error(path, "meta", "cannot read: " + s.error());
  s.bind_text(1, key);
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
  t.reach = get("reach");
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
  o.name = s.column_text(col("name"));
  const std::string where = "object \"" + o.name + "\"";
  if (o.name.empty() || o.name.size() > 256)
    return make_error(path, "objects.name", "empty or longer than 256");
  for (const char* c :
       {"source", "licence", "mesh_path", "units", "tags", "input_hash", "model_hash", "timings"})
    if (s.column_type(col(c)) != SQLITE_TEXT)
      return make_error(path, where, std::string(c) + ": expected text");
  o.source = s.column_text(col("source"));
  o.licence = s.column_text(col("licence"));
  o.mesh_path = s.column_text(col("mesh_path"));
  o.units = s.column_text(col("units"));
  o.fit_max_length = s.column_double(col("fit_max_length"));
  o.tags = parse_tags(s.column_text(col("tags")));
  o.input_hash = s.column_text(col("input_hash"));
  o.model_hash = s.column_text(col("model_hash"));
  o.extent = {s.column_double(col("extent_x")), s.column_double(col("extent_y")),
              s.column_double(col("extent_z"))};
  o.surface_area = s.column_double(col("surface_area"));
  const auto count = [&](const char* name, std::int64_t max, std::size_t& out) -> Status {
    const int c = col(name);
    const std::int64_t v = s.column_int(c);
    if (s.column_type(c) != SQLITE_INTEGER || v < 0 || v > max)
      return make_error(path, where,
                        std::string(name) + ": expected an integer in 0.." + std::to_string(max));
    out = static_cast<std::size_t>(v);
    return ok_status();
  };
  if (Status st = count("triangles", 1LL << 40, o.triangles); !st) return st.error();
  o.coverage = s.column_double(col("coverage"));
  o.reachable = s.column_double(col("reachable"));
  o.coverage_of_reachable = s.column_double(col("coverage_of_reachable"));
  o.scan_iterations =
      static_cast<int>(std::clamp<std::int64_t>(s.column_int(col("scan_iterations")), 0, 1 << 30));
  o.scan_hits = static_cast<int>(std::clamp<std::int64_t>(s.column_int(col("scan_hits")), 0, 1LL << 30));
  if (Status st = count("fine_count", detail::kMaxFinePoints, o.fine_count); !st) return st.error();
  if (Status st = count("coarse_count", detail::kMaxCoarsePoints, o.coarse_count); !st) return st.error();
  if (Status st = count("feature_count", detail::kMaxCoarsePoints, o.feature_count); !st) return st.error();
  if (o.feature_count != o.coarse_count)
    return make_error(path, where,
                      "feature_count " + std::to_string(o.feature_count) + " != coarse_count " +
                          std::to_string(o.coarse_count));
  o.times = parse_times(s.column_text(col("timings")));
  const auto share = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; };
  if (!o.extent.allFinite() || !share(o.coverage) || !share(o.reachable) || !share(o.coverage_of_reachable))
    return make_error(path, where, "extent, coverage, reachable or coverage_of_reachable out of range");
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
                                detail::object_columns().begin() + col("fine_points"));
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
  if (Status st = points(col("fine_points"), info.fine_count, "fine_points", m.fine_points); !st) return st;
  if (Status st = points(col("fine_normals"), info.fine_count, "fine_normals", m.fine_normals); !st)
    return st;
  if (Status st = points(col("coarse_points"), info.coarse_count, "coarse_points", m.coarse_points); !st)
    return st;
  if (Status st = points(col("coarse_normals"), info.coarse_count, "coarse_normals", m.coarse_normals); !st)
    return st;
  const int features_col = col("features");
  auto f = decode_features(s.column_blob(features_col), info.feature_count);
  if (!f)
    return blob_error("features", std::to_string(s.column_blob(features_col).size()) + " bytes, expected " +
                                      std::to_string(info.feature_count * 132) +
                                      " (N x 33 float32), all finite");
  m.features = std::move(*f);

  geometry::DistanceFieldParams dp;
  dp.resolution = s.column_double(col("df_resolution"));
  dp.margin = s.column_double(col("df_margin"));
  dp.max_distance = s.column_double(col("df_max_distance"));
  const Eigen::Vector3d origin(s.column_double(col("df_origin_x")), s.column_double(col("df_origin_y")),
                               s.column_double(col("df_origin_z")));
  const std::int64_t nx = s.column_int(col("df_nx")), ny = s.column_int(col("df_ny")),
                     nz = s.column_int(col("df_nz"));
  if (nx < 0 || ny < 0 || nz < 0 || nx > 65536 || ny > 65536 || nz > 65536 ||
      nx * ny * nz > detail::kMaxFieldCells || !(dp.resolution > 0.0) || !(dp.max_distance > 0.0) ||
      !origin.allFinite())
    return blob_error("df_nx/df_ny/df_nz", "distance-field header out of range");
  const int values_col = col("df_values");
  auto values = decode_u16(s.column_blob(values_col), static_cast<std::size_t>(nx * ny * nz));
  if (!values)
    return blob_error("df_values", std::to_string(s.column_blob(values_col).size()) + " bytes, expected " +
                                       std::to_string(nx * ny * nz * 2) + " (nx*ny*nz uint16)");
  if (!m.distance_field.assign(
          dp, origin, Eigen::Vector3i(static_cast<int>(nx), static_cast<int>(ny), static_cast<int>(nz)),
          std::move(*values)))
    return blob_error("df_values", "inconsistent distance field");
  m.coverage = info.coverage;
  m.reachable = info.reachable;
  m.coverage_of_reachable = info.coverage_of_reachable;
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
