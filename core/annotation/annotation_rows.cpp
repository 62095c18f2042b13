#include "core/annotation/annotation_rows.hpp"
#include "core/annotation/utf8.hpp"

#include "core/session/blob_codec.hpp"
#include "core/storage/sqlite_handle.hpp"

namespace haptoscope::annotation::detail {
namespace {

using storage::Statement;

const char* type_name(int type) {
  switch (type) {
    case SQLITE_INTEGER:
      return "INTEGER";
    case SQLITE_FLOAT:
      return "REAL";
    case SQLITE_TEXT:
      return "TEXT";
    case SQLITE_BLOB:
      return "BLOB";
    default:
      return "NULL";
  }
}

// Reads the rows of one table: `row(s, where)` gets each row and the text naming it ("row N").
class TableReader {
 public:
  TableReader(sqlite3* db, const std::string& path) : db_(db), path_(path) {}

  template <class RowFn>
  Status each(const char* table, const char* sql, RowFn row) {
    Statement s(db_, sql);
    if (!s.valid()) return make_error(path_, table, "cannot read: " + s.error());
    int rc = 0;
    std::int64_t n = 0;
    while ((rc = s.step()) == SQLITE_ROW) {
      if (++n > kMaxRowsPerTable)
        return make_error(path_, table, "more than " + std::to_string(kMaxRowsPerTable) + " rows");
      if (Status st = row(s, std::string(table) + ", row " + std::to_string(n)); !st) return st;
    }
    if (rc != SQLITE_DONE)
      return make_error(path_, table, "damaged table (SQLite: " + storage::last_error(db_) + ")");
    return ok_status();
  }

  // The column's type must be `type`; the error names the row and the field.
  Status expect(const Statement& s, int column, int type, const std::string& where, const char* field) const {
    const int got = s.column_type(column);
    if (got == type) return ok_status();
    return make_error(path_, where,
                      std::string(field) + ": expected " + type_name(type) + ", got " + type_name(got));
  }

  Status bad(const std::string& where, const char* field, const std::string& what) const {
    return make_error(path_, where, std::string(field) + ": " + what);
  }

 private:
  sqlite3* db_;
  const std::string& path_;
};

Result<int> small_int(const TableReader& r, const Statement& s, int column, const std::string& where,
                      const char* field, std::int64_t lo, std::int64_t hi) {
  if (Status st = r.expect(s, column, SQLITE_INTEGER, where, field); !st) return st.error();
  const std::int64_t v = s.column_int(column);
  if (v < lo || v > hi)
    return r
        .bad(where, field,
             std::to_string(v) + " outside " + std::to_string(lo) + " ... " + std::to_string(hi))
        .error();
  return static_cast<int>(v);
}

Result<std::string> text(const TableReader& r, const Statement& s, int column, const std::string& where,
                         const char* field, std::size_t max_bytes) {
  if (Status st = r.expect(s, column, SQLITE_TEXT, where, field); !st) return st.error();
  std::string t = s.column_text(column);
  if (t.size() > max_bytes)
    return r.bad(where, field, "longer than " + std::to_string(max_bytes) + " bytes").error();
  if (auto at = invalid_utf8_at(t))  // exported as JSON, which must be UTF-8
    return r.bad(where, field, "not valid UTF-8 (byte " + std::to_string(*at) + ")").error();
  return t;
}

constexpr std::int64_t kMaxStep = 100000;
constexpr std::int64_t kMaxSensorId = 1 << 30;

Status read_tables(sqlite3* db, const std::string& path, Annotations& a) {
  TableReader r(db, path);
  a.labels.clear();
  Status s = r.each("annotation_labels", "SELECT kind, label, builtin, description FROM annotation_labels",
                    [&](const Statement& q, const std::string& where) -> Status {
                      auto kind = text(r, q, 0, where, "kind", 16);
                      if (!kind) return kind.error();
                      if (*kind != "step" && *kind != "image")
                        return r.bad(where, "kind", "expected \"step\" or \"image\", got \"" + *kind + "\"");
                      auto label = text(r, q, 1, where, "label", kMaxLabelChars);
                      if (!label) return label.error();
                      auto builtin = small_int(r, q, 2, where, "builtin", 0, 1);
                      if (!builtin) return builtin.error();
                      auto description = text(r, q, 3, where, "description", kMaxNoteBytes);
                      if (!description) return description.error();
                      a.labels[{*kind == "step" ? LabelKind::step : LabelKind::image, *label}] = {
                          *description, *builtin == 1};
                      return ok_status();
                    });
  if (!s) return s;
  s = r.each("annotation_ground_truth_object", "SELECT id, object FROM annotation_ground_truth_object",
             [&](const Statement& q, const std::string& where) -> Status {
               auto id = small_int(r, q, 0, where, "id", 1, 1);
               if (!id) return id.error();
               auto object = text(r, q, 1, where, "object", kMaxNameBytes);
               if (!object) return object.error();
               a.ground_truth_object = *object;
               return ok_status();
             });
  if (!s) return s;
  s = r.each("annotation_ground_truth_poses",
             "SELECT step, T_world_object FROM annotation_ground_truth_poses",
             [&](const Statement& q, const std::string& where) -> Status {
               auto step = small_int(r, q, 0, where, "step", 0, kMaxStep);
               if (!step) return step.error();
               const std::string w = "annotation_ground_truth_poses, step " + std::to_string(*step);
               if (Status st = r.expect(q, 1, SQLITE_BLOB, w, "T_world_object"); !st) return st;
               const auto bytes = q.column_blob(1);
               if (bytes.size() != session::detail::kPoseBytes)
                 return r.bad(w, "T_world_object",
                              std::to_string(bytes.size()) + " bytes, expected 128 (16 float64)");
               Eigen::Matrix4d m;
               const auto v = session::detail::decode_pose_values(bytes);
               for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = v[static_cast<std::size_t>(i)];
               if (!geometry::is_valid_rigid(m)) return r.bad(w, "T_world_object", "not a rigid transform");
               a.ground_truth_poses[*step] = geometry::from_row_major(v);
               return ok_status();
             });
  if (!s) return s;
  s = r.each("annotation_step_labels", "SELECT step, label FROM annotation_step_labels",
             [&](const Statement& q, const std::string& where) -> Status {
               auto step = small_int(r, q, 0, where, "step", 0, kMaxStep);
               if (!step) return step.error();
               auto label = text(r, q, 1, "annotation_step_labels, step " + std::to_string(*step), "label",
                                 kMaxLabelChars);
               if (!label) return label.error();
               a.step_labels[*step] = *label;
               return ok_status();
             });
  if (!s) return s;
  s = r.each("annotation_image_labels", "SELECT step, sensor_id, label FROM annotation_image_labels",
             [&](const Statement& q, const std::string& where) -> Status {
               auto step = small_int(r, q, 0, where, "step", 0, kMaxStep);
               if (!step) return step.error();
               auto sensor = small_int(r, q, 1, where, "sensor_id", 0, kMaxSensorId);
               if (!sensor) return sensor.error();
               auto label = text(r, q, 2, where, "label", kMaxLabelChars);
               if (!label) return label.error();
               a.image_labels[{*step, *sensor}] = *label;
               return ok_status();
             });
  if (!s) return s;
  s = r.each("annotation_sensel_masks", "SELECT sensor_id, masked FROM annotation_sensel_masks",
             [&](const Statement& q, const std::string& where) -> Status {
               auto sensor = small_int(r, q, 0, where, "sensor_id", 0, kMaxSensorId);
               if (!sensor) return sensor.error();
               const std::string w = "annotation_sensel_masks, sensor " + std::to_string(*sensor);
               if (Status st = r.expect(q, 1, SQLITE_BLOB, w, "masked"); !st) return st;
               const auto bytes = q.column_blob(1);
               if (bytes.size() > 4096)
                 return r.bad(w, "masked", std::to_string(bytes.size()) + " bytes, at most 4096");
               std::vector<int> sensels;
               for (std::size_t j = 0; j < bytes.size(); ++j) {
                 if (bytes[j] > 1) return r.bad(w, "masked", "byte " + std::to_string(j) + " is not 0 or 1");
                 if (bytes[j] == 1) sensels.push_back(static_cast<int>(j));
               }
               a.sensel_masks[*sensor] = sensels;
               return ok_status();
             });
  if (!s) return s;
  s = r.each("annotation_notes", "SELECT step, text FROM annotation_notes",
             [&](const Statement& q, const std::string& where) -> Status {
               auto step = small_int(r, q, 0, where, "step", -1, kMaxStep);
               if (!step) return step.error();
               auto t =
                   text(r, q, 1, "annotation_notes, step " + std::to_string(*step), "text", kMaxNoteBytes);
               if (!t) return t.error();
               a.notes[*step] = *t;
               return ok_status();
             });
  if (!s) return s;
  return r.each("annotation_bookmarks", "SELECT step, name FROM annotation_bookmarks",
                [&](const Statement& q, const std::string& where) -> Status {
                  auto step = small_int(r, q, 0, where, "step", 0, kMaxStep);
                  if (!step) return step.error();
                  auto name = text(r, q, 1, "annotation_bookmarks, step " + std::to_string(*step), "name",
                                   kMaxNameBytes);
                  if (!name) return name.error();
                  a.bookmarks[*step] = *name;
                  return ok_status();
                });
}

Status read_history(sqlite3* db, const std::string& path, std::vector<HistoryEntry>& history) {
  TableReader r(db, path);
  bool seen_undone = false;
  return r.each(
      "annotation_history",
      "SELECT seq, description, undone, created_utc FROM annotation_history ORDER BY seq",
      [&](const Statement& q, const std::string& where) -> Status {
        if (static_cast<std::int64_t>(history.size()) >= kMaxHistoryRows)
          return r.bad("annotation_history", "seq", "more than " + std::to_string(kMaxHistoryRows) + " rows");
        if (Status st = r.expect(q, 0, SQLITE_INTEGER, where, "seq"); !st) return st;
        HistoryEntry h;
        h.seq = q.column_int(0);
        const std::string w = "annotation_history, seq " + std::to_string(h.seq);
        auto d = text(r, q, 1, w, "description", kMaxNoteBytes);
        if (!d) return d.error();
        auto undone = small_int(r, q, 2, w, "undone", 0, 1);
        if (!undone) return undone.error();
        auto created = text(r, q, 3, w, "created_utc", 64);
        if (!created) return created.error();
        h.description = *d;
        h.undone = *undone == 1;
        h.created_utc = *created;
        // Undone entries (the redo stack) all come after the applied ones.
        if (seen_undone && !h.undone)
          return r.bad(w, "undone", "an applied edit after an undone one (the history is out of order)");
        seen_undone = seen_undone || h.undone;
        history.push_back(std::move(h));
        return ok_status();
      });
}

}  // namespace

Result<LoadedAnnotations> load_annotations(sqlite3* db, const std::string& path, int format_version,
                                           const SessionShape& shape) {
  LoadedAnnotations out;
  out.annotations = default_annotations();
  if (format_version < 2) return out;
  if (std::string err = storage::exec(db, "BEGIN"); !err.empty())
    return make_error(path, "annotations", "cannot read: " + err);
  Status s = read_tables(db, path, out.annotations);
  if (s) s = read_history(db, path, out.history);
  storage::exec(db, "COMMIT");
  if (!s) return s.error();
  if (std::optional<Problem> p = check_annotations(out.annotations, shape))
    return make_error(path, "", p->message);
  return out;
}

std::string write_row(sqlite3* db, const Key& key, const std::optional<Value>& value) {
  Statement s;
  const auto run = [&]() -> std::string {
    if (!s.valid()) return s.error();
    if (s.step() != SQLITE_DONE) return storage::last_error(db);
    return {};
  };
  const char* kind = to_string(key.kind);
  switch (key.table) {
    case Table::label:
      if (!value) {
        s = Statement(db, "DELETE FROM annotation_labels WHERE kind = ?1 AND label = ?2");
      } else {
        s = Statement(
            db,
            "INSERT OR REPLACE INTO annotation_labels(kind, label, builtin, description) VALUES (?1, ?2, "
            "?3, ?4)");
        const Annotations defaults = default_annotations();
        s.bind_int64(3, defaults.labels.count({key.kind, key.label}) ? 1 : 0);
        s.bind_text(4, value->text);
      }
      s.bind_text(1, kind);
      s.bind_text(2, key.label);
      return run();
    case Table::ground_truth_object:
      s = value ? Statement(
                      db, "INSERT OR REPLACE INTO annotation_ground_truth_object(id, object) VALUES (1, ?1)")
                : Statement(db, "DELETE FROM annotation_ground_truth_object");
      if (value) s.bind_text(1, value->text);
      return run();
    case Table::ground_truth_pose: {
      s = value
              ? Statement(db,
                          "INSERT OR REPLACE INTO annotation_ground_truth_poses(step, T_world_object) VALUES "
                          "(?1, ?2)")
              : Statement(db, "DELETE FROM annotation_ground_truth_poses WHERE step = ?1");
      s.bind_int64(1, key.step);
      session::detail::Bytes blob;
      if (value) {
        blob = session::detail::encode_pose(value->pose);
        s.bind_blob(2, blob);
      }
      return run();
    }
    case Table::step_label:
      s = value ? Statement(db, "INSERT OR REPLACE INTO annotation_step_labels(step, label) VALUES (?1, ?2)")
                : Statement(db, "DELETE FROM annotation_step_labels WHERE step = ?1");
      s.bind_int64(1, key.step);
      if (value) s.bind_text(2, value->text);
      return run();
    case Table::image_label:
      s = value ? Statement(db,
                            "INSERT OR REPLACE INTO annotation_image_labels(step, sensor_id, label) VALUES "
                            "(?1, ?2, ?3)")
                : Statement(db, "DELETE FROM annotation_image_labels WHERE step = ?1 AND sensor_id = ?2");
      s.bind_int64(1, key.step);
      s.bind_int64(2, key.sensor);
      if (value) s.bind_text(3, value->text);
      return run();
    case Table::sensel_mask: {
      s = value ? Statement(
                      db, "INSERT OR REPLACE INTO annotation_sensel_masks(sensor_id, masked) VALUES (?1, ?2)")
                : Statement(db, "DELETE FROM annotation_sensel_masks WHERE sensor_id = ?1");
      s.bind_int64(1, key.sensor);
      std::vector<std::uint8_t> bytes;
      if (value) {
        const int n = value->sensels.empty() ? 0 : value->sensels.back() + 1;
        bytes.assign(static_cast<std::size_t>(n), 0);
        for (int j : value->sensels) bytes[static_cast<std::size_t>(j)] = 1;
        s.bind_blob(2, bytes);
      }
      return run();
    }
    case Table::note:
      s = value ? Statement(db, "INSERT OR REPLACE INTO annotation_notes(step, text) VALUES (?1, ?2)")
                : Statement(db, "DELETE FROM annotation_notes WHERE step = ?1");
      s.bind_int64(1, key.step);
      if (value) s.bind_text(2, value->text);
      return run();
    case Table::bookmark:
      s = value ? Statement(db, "INSERT OR REPLACE INTO annotation_bookmarks(step, name) VALUES (?1, ?2)")
                : Statement(db, "DELETE FROM annotation_bookmarks WHERE step = ?1");
      s.bind_int64(1, key.step);
      if (value) s.bind_text(2, value->text);
      return run();
  }
  return "unknown table";
}

}  // namespace haptoscope::annotation::detail
