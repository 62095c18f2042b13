#include "core/database/db_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/common/version.hpp"
#include "core/database/blob_codec.hpp"

namespace haptoscope::database::detail {
namespace {

std::string placeholders(std::size_t n) {
  std::string s;
  for (std::size_t i = 1; i <= n; ++i) s += (i > 1 ? ", ?" : "?") + std::to_string(i);
  return s;
}

std::string times_json(const StageTimes& t) {
  nlohmann::ordered_json j = {{"load", t.load},
                              {"reach", t.reach},
                              {"scan", t.scan},
                              {"merge", t.merge},
                              {"normals", t.normals},
                              {"features", t.features},
                              {"distance_field", t.distance_field},
                              {"write", t.write}};
  return j.dump();
}

std::string tags_json(const std::vector<std::string>& tags) { return nlohmann::json(tags).dump(); }

}  // namespace

Result<DbWriter> DbWriter::create(const std::string& path, const DatabaseParams& params) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return make_error(path, "", "temporary file already exists");
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOFOLLOW, nullptr);
  DbHandle db(raw);
  if (rc != SQLITE_OK) return make_error(path, "", "cannot create: " + last_error(db.get()));
  sqlite3_extended_result_codes(db.get(), 1);
  const std::string pragmas = "PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF; PRAGMA application_id=" +
                              std::to_string(kApplicationId) +
                              "; PRAGMA user_version=" + std::to_string(kFormatVersion) + ";";
  if (std::string e = exec(db.get(), pragmas.c_str()); !e.empty())
    return make_error(path, "", "cannot set up: " + e);
  if (std::string e = exec(db.get(), schema_sql()); !e.empty()) return make_error(path, "schema", e);
  if (std::string e = exec(db.get(), "BEGIN"); !e.empty()) return make_error(path, "", e);
  DbWriter w(std::move(db), path);
  w.params_ = params;
  return w;
}

Status DbWriter::add(const ObjectInfo& o, const ObjectModel& m) {
  const auto& cols = object_columns();
  Stmt s(db_.get(),
         "INSERT INTO objects (" + columns_csv(cols) + ") VALUES (" + placeholders(cols.size()) + ")");
  if (!s.valid()) return make_error(path_, "objects", s.error());
  const geometry::DistanceField& df = m.distance_field;
  int i = 0;
  bool ok = true;
  const auto text = [&](const std::string& v) { ok = s.bind_text(++i, v) && ok; };
  const auto real = [&](double v) { ok = s.bind_double(++i, v) && ok; };
  const auto integer = [&](std::int64_t v) { ok = s.bind_int64(++i, v) && ok; };
  const auto blob = [&](const std::vector<std::uint8_t>& b) { ok = s.bind_blob(++i, b) && ok; };
  text(o.name);
  text(o.source);
  text(o.licence);
  text(o.mesh_path);
  text(o.units);
  real(o.fit_max_length);
  text(tags_json(o.tags));
  text(o.input_hash);
  text(o.model_hash);
  real(m.extent.x());
  real(m.extent.y());
  real(m.extent.z());
  real(m.surface_area);
  integer(static_cast<std::int64_t>(m.triangles));
  real(m.coverage);
  real(m.reachable);
  real(m.coverage_of_reachable);
  integer(m.scan_iterations);
  integer(m.scan_hits);
  integer(static_cast<std::int64_t>(m.fine_points.size()));
  integer(static_cast<std::int64_t>(m.coarse_points.size()));
  integer(static_cast<std::int64_t>(m.features.size()));
  text(times_json(m.times));
  real(df.params().resolution);
  real(df.params().margin);
  real(df.params().max_distance);
  for (int k = 0; k < 3; ++k) real(df.origin()[k]);
  for (int k = 0; k < 3; ++k) integer(df.dims()[k]);
  blob(encode_points(m.fine_points));
  blob(encode_points(m.fine_normals));
  blob(encode_points(m.coarse_points));
  blob(encode_points(m.coarse_normals));
  blob(encode_features(m.features));
  blob(encode_u16(df.values()));
  if (!ok)
    return make_error(path_, "object \"" + o.name + "\"", "cannot bind values: " + last_error(db_.get()));
  if (s.step() != SQLITE_DONE)
    return make_error(path_, "object \"" + o.name + "\"", "cannot write: " + last_error(db_.get()));
  return ok_status();
}

Status DbWriter::copy(sqlite3* old_db, const std::string& old_path, const ObjectInfo& current) {
  const auto& cols = object_columns();
  Stmt in(old_db, "SELECT " + columns_csv(cols) + " FROM objects WHERE name = ?1");
  if (!in.valid()) return make_error(old_path, "objects", in.error());
  in.bind_text(1, current.name);
  if (in.step() != SQLITE_ROW)
    return make_error(old_path, "object \"" + current.name + "\"", "cannot read: " + last_error(old_db));
  Stmt out(db_.get(),
           "INSERT INTO objects (" + columns_csv(cols) + ") VALUES (" + placeholders(cols.size()) + ")");
  if (!out.valid()) return make_error(path_, "objects", out.error());
  for (int c = 0; c < static_cast<int>(cols.size()); ++c)
    if (sqlite3_bind_value(out.get(), c + 1, sqlite3_column_value(in.get(), c)) != SQLITE_OK)
      return make_error(path_, "object \"" + current.name + "\"", "cannot copy: " + last_error(db_.get()));
  if (out.step() != SQLITE_DONE)
    return make_error(path_, "object \"" + current.name + "\"", "cannot write: " + last_error(db_.get()));
  Stmt upd(db_.get(),
           "UPDATE objects SET source = ?1, licence = ?2, mesh_path = ?3, units = ?4, fit_max_length = ?5, "
           "tags = ?6 WHERE name = ?7");
  if (!upd.valid()) return make_error(path_, "objects", upd.error());
  upd.bind_text(1, current.source);
  upd.bind_text(2, current.licence);
  upd.bind_text(3, current.mesh_path);
  upd.bind_text(4, current.units);
  upd.bind_double(5, current.fit_max_length);
  const std::string tags = tags_json(current.tags);
  upd.bind_text(6, tags);
  upd.bind_text(7, current.name);
  if (upd.step() != SQLITE_DONE)
    return make_error(path_, "object \"" + current.name + "\"", last_error(db_.get()));
  return ok_status();
}

Status DbWriter::finish(const std::string& content_hash) {
  Stmt s(db_.get(), "INSERT INTO meta (key, value) VALUES (?1, ?2)");
  if (!s.valid()) return make_error(path_, "meta", s.error());
  const std::pair<const char*, std::string> rows[] = {{"format", kFormatName},
                                                      {"params_json", params_json(params_)},
                                                      {"params_hash", params_hash(params_)},
                                                      {"tool_version", kToolVersion},
                                                      {"content_hash", content_hash}};
  for (const auto& [k, v] : rows) {
    s.reset();
    s.bind_text(1, k);
    s.bind_text(2, v);
    if (s.step() != SQLITE_DONE) return make_error(path_, std::string("meta.") + k, last_error(db_.get()));
  }
  if (std::string e = exec(db_.get(), "COMMIT"); !e.empty())
    return make_error(path_, "", "cannot commit: " + e);
  db_.reset();
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    return make_error(path_, "", "cannot sync to disk");
  }
  ::close(fd);
  return ok_status();
}

}  // namespace haptoscope::database::detail
