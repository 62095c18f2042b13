// read_session / read_session_summary: decode an untrusted .hsession file into plain values.

#include <bit>
#include <limits>
#include <optional>
#include <span>

#include "core/session/blob_codec.hpp"
#include "core/session/session_checks.hpp"
#include "core/session/session_limits.hpp"
#include "core/session/session_store.hpp"
#include "core/session/untrusted_open.hpp"

namespace haptoscope::session {
namespace {

using storage::Statement;
using Blob = std::span<const std::uint8_t>;

// One result row with typed, bounded column access. Every getter names table.column on failure.
class Row {
 public:
  Row(sqlite3_stmt* stmt, std::string table) : stmt_(stmt), table_(std::move(table)) {}

  std::optional<std::int64_t> integer(int col) const {
    if (sqlite3_column_type(stmt_, col) != SQLITE_INTEGER) return std::nullopt;
    return static_cast<std::int64_t>(sqlite3_column_int64(stmt_, col));
  }
  std::optional<int> small_int(int col) const {
    auto v = integer(col);
    if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
      return std::nullopt;
    return static_cast<int>(*v);
  }
  std::optional<double> real(int col) const {
    const int type = sqlite3_column_type(stmt_, col);
    if (type != SQLITE_FLOAT && type != SQLITE_INTEGER) return std::nullopt;
    return sqlite3_column_double(stmt_, col);
  }
  std::optional<std::string> text(int col) const {
    if (sqlite3_column_type(stmt_, col) != SQLITE_TEXT) return std::nullopt;
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    const int n = sqlite3_column_bytes(stmt_, col);
    if (n < 0 || static_cast<std::size_t>(n) > detail::kMaxTextBytes) return std::nullopt;
    if (p == nullptr) return std::string();
    return std::string(p, static_cast<std::size_t>(n));
  }
  std::optional<Blob> blob(int col) const {
    if (sqlite3_column_type(stmt_, col) != SQLITE_BLOB) return std::nullopt;
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, col));
    const int n = sqlite3_column_bytes(stmt_, col);
    if (n <= 0 || p == nullptr) return Blob{};
    return Blob(p, static_cast<std::size_t>(n));
  }
  std::string field(const char* column) const { return table_ + "." + column; }

 private:
  sqlite3_stmt* stmt_;
  std::string table_;
};

class Reader {
 public:
  Reader(std::string path, sqlite3* db) : path_(std::move(path)), db_(db) {}

  Error error(const std::string& where, const std::string& what) const {
    return make_error(path_, where, what);
  }
  Error type_error(const std::string& where, const char* expected) const {
    return error(where, std::string("missing or not ") + expected);
  }
  Error problem(const detail::Problem& p) const { return error(p.where, p.what); }

  Result<Statement> prepare(const char* sql, const char* table) const {
    Statement s(db_, sql);
    if (!s.valid()) return error(table, "cannot query: " + s.error());
    return s;
  }
  // SQLITE_ROW -> true, SQLITE_DONE -> false, anything else (corruption, I/O) -> Error.
  Result<bool> next(Statement& s, const char* table) const {
    const int rc = s.step();
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    return error(table, "cannot read: " + storage::last_error(db_));
  }

  Result<geometry::Pose> pose(const Row& row, int col, const std::string& where) const {
    auto b = row.blob(col);
    if (!b) return type_error(where, "a BLOB");
    if (b->size() != detail::kPoseBytes)
      return error(where, std::to_string(b->size()) + " bytes, expected 128 (16 float64, row-major)");
    const geometry::Pose T = geometry::from_row_major(detail::decode_pose_values(*b));
    if (auto p = detail::check_pose(T, where)) return problem(*p);
    return T;
  }

  // A blob of n elements of `size` bytes with n <= max_count, checked before anything is allocated.
  Result<Blob> sized_blob(const Row& row, int col, const std::string& where, std::size_t size,
                          std::size_t max_count, const char* unit) const {
    auto b = row.blob(col);
    if (!b) return type_error(where, "a BLOB");
    auto n = detail::element_count(b->size(), size);
    if (!n) return error(where, std::to_string(b->size()) + " bytes, not a whole number of " + unit);
    if (*n > max_count)
      return error(where, std::to_string(*n) + " values, at most " + std::to_string(max_count) + " allowed");
    return *b;
  }

  Result<SessionMetadata> metadata() const {
    auto s = prepare(
        "SELECT created_utc, tool_version, seed, preset, strategy, object, sensor_kind, movable, notes FROM "
        "metadata",
        "metadata");
    if (!s) return s.error();
    auto has = next(*s, "metadata");
    if (!has) return has.error();
    if (!*has) return error("metadata", "no row (expected exactly one)");
    Row row(s->get(), "metadata");
    SessionMetadata m;
    const std::pair<std::string*, const char*> texts[] = {
        {&m.created_utc, "created_utc"}, {&m.tool_version, "tool_version"},
        {&m.preset, "preset"},           {&m.strategy, "strategy"},
        {&m.object, "object"},           {&m.sensor_kind, "sensor_kind"}};
    int col = 0;
    for (auto [target, name] : texts) {
      if (col == 2) ++col;  // seed
      auto t = row.text(col++);
      if (!t) return type_error(row.field(name), "TEXT");
      *target = std::move(*t);
    }
    auto seed = row.integer(2);
    if (!seed) return type_error(row.field("seed"), "INTEGER");
    m.seed = std::bit_cast<std::uint64_t>(*seed);
    auto movable = row.integer(7);
    if (!movable || (*movable != 0 && *movable != 1)) return type_error(row.field("movable"), "0 or 1");
    m.movable = *movable == 1;
    auto notes = row.text(8);
    if (!notes) return type_error(row.field("notes"), "TEXT");
    m.notes = std::move(*notes);
    has = next(*s, "metadata");
    if (!has) return has.error();
    if (*has) return error("metadata", "more than one row (expected exactly one)");
    return m;
  }

  // Format 3: the recorder-side settings (FORMAT.md "recording_params"), ordered by name.
  Result<std::vector<RecordingParam>> recording_params() const {
    auto s = prepare("SELECT name, value FROM recording_params ORDER BY name", "recording_params");
    if (!s) return s.error();
    std::vector<RecordingParam> out;
    for (;;) {
      auto has = next(*s, "recording_params");
      if (!has) return has.error();
      if (!*has) break;
      if (out.size() >= detail::kMaxRecordingParams)
        return error("recording_params",
                     "more than " + std::to_string(detail::kMaxRecordingParams) + " rows");
      Row row(s->get(), "recording_params");
      auto name = row.text(0);
      if (!name) return type_error(row.field("name"), "TEXT");
      auto value = row.real(1);
      if (!value) return type_error(row.field("value") + " (" + name->substr(0, 64) + ")", "REAL");
      out.push_back({std::move(*name), *value});
    }
    return out;
  }

  // metadata() plus, from format 3 on, recording_params() (checked as the writer checks them).
  Result<SessionMetadata> metadata_of_format(int format_version) const {
    auto m = metadata();
    if (!m) return m.error();
    if (format_version >= 3) {
      auto params = recording_params();
      if (!params) return params.error();
      m->recording_params = std::move(*params);
      if (auto p = detail::check_metadata(*m)) return problem(*p);
    }
    return m;
  }

  Result<std::vector<SensorLayout>> sensors() const {
    auto s = prepare(
        "SELECT id, name, \"rows\", cols, pitch_row, pitch_col, foam_thickness, e_max, sensel_xy, gain, "
        "curve_compression, curve_signal, finger, link, used_for_contact FROM sensors ORDER BY id",
        "sensors");
    if (!s) return s.error();
    std::vector<SensorLayout> out;
    for (;;) {
      auto has = next(*s, "sensors");
      if (!has) return has.error();
      if (!*has) break;
      if (out.size() >= detail::kMaxSensors)
        return error("sensors", "more than " + std::to_string(detail::kMaxSensors) + " sensors");
      Row row(s->get(), "sensors");
      SensorLayout l;
      auto id = row.small_int(0);
      if (!id) return type_error(row.field("id"), "INTEGER");
      l.id = *id;
      const std::string tag = " (sensor " + std::to_string(l.id) + ")";
      auto f = [&](const char* c) { return row.field(c) + tag; };
      auto name = row.text(1);
      if (!name) return type_error(f("name"), "TEXT");
      l.name = std::move(*name);
      auto r = row.small_int(2);
      auto c = row.small_int(3);
      if (!r) return type_error(f("rows"), "INTEGER");
      if (!c) return type_error(f("cols"), "INTEGER");
      l.rows = *r;
      l.cols = *c;
      double* reals[] = {&l.pitch_row, &l.pitch_col, &l.foam_thickness, &l.e_max};
      const char* real_names[] = {"pitch_row", "pitch_col", "foam_thickness", "e_max"};
      for (int i = 0; i < 4; ++i) {
        auto v = row.real(4 + i);
        if (!v) return type_error(f(real_names[i]), "REAL");
        *reals[i] = *v;
      }
      auto xy = sized_blob(row, 8, f("sensel_xy"), 16, detail::kMaxSensels, "(x, y) float64 pairs");
      if (!xy) return xy.error();
      auto gain = sized_blob(row, 9, f("gain"), 8, detail::kMaxSensels, "float64");
      if (!gain) return gain.error();
      auto comp = sized_blob(row, 10, f("curve_compression"), 8, detail::kMaxCurveSamples, "float64");
      if (!comp) return comp.error();
      auto sig = sized_blob(row, 11, f("curve_signal"), 8, detail::kMaxCurveSamples, "float64");
      if (!sig) return sig.error();
      l.sensel_xy = detail::decode_vec2d(*xy);
      l.gain = detail::decode_f64(*gain);
      l.curve.compression = detail::decode_f64(*comp);
      l.curve.signal = detail::decode_f64(*sig);
      auto finger = row.small_int(12);
      if (!finger) return type_error(f("finger"), "INTEGER");
      auto link = row.small_int(13);
      if (!link) return type_error(f("link"), "INTEGER");
      auto used = row.integer(14);
      if (!used || (*used != 0 && *used != 1)) return type_error(f("used_for_contact"), "0 or 1");
      l.finger = *finger;
      l.link = *link;
      l.used_for_contact = *used == 1;
      if (auto p = detail::check_sensor(l)) return problem(*p);
      out.push_back(std::move(l));
    }
    return out;
  }

  // Steps with contiguous indices 0 ... n-1 (images and free space filled in later).
  Result<std::vector<Step>> steps() const {
    auto s = prepare("SELECT step, valid, action, T_world_eef FROM steps ORDER BY step", "steps");
    if (!s) return s.error();
    std::vector<Step> out;
    for (;;) {
      auto has = next(*s, "steps");
      if (!has) return has.error();
      if (!*has) break;
      if (out.size() >= detail::kMaxSteps)
        return error("steps", "more than " + std::to_string(detail::kMaxSteps) + " steps");
      Row row(s->get(), "steps");
      const int expected = static_cast<int>(out.size());
      auto index = row.integer(0);
      if (!index) return type_error(detail::step_where(expected, "steps.step"), "INTEGER");
      if (*index != expected)
        return error("steps.step", "found step " + std::to_string(*index) + " where step " +
                                       std::to_string(expected) + " was expected (steps are 0, 1, 2, ...)");
      Step step;
      step.index = expected;
      auto valid = row.integer(1);
      if (!valid || (*valid != 0 && *valid != 1))
        return type_error(detail::step_where(expected, "steps.valid"), "0 or 1");
      step.valid = *valid == 1;
      auto action = row.text(2);
      if (!action) return type_error(detail::step_where(expected, "steps.action"), "TEXT");
      step.action = std::move(*action);
      auto T = pose(row, 3, detail::step_where(expected, "steps.T_world_eef"));
      if (!T) return T.error();
      step.T_world_eef = *T;
      out.push_back(std::move(step));
    }
    return out;
  }

  // Row step index checked against the steps read: returns the step or an Error naming the table.
  Result<Step*> owner(const Row& row, std::vector<Step>& steps, const char* table) const {
    auto index = row.integer(0);
    if (!index) return type_error(std::string(table) + ".step", "INTEGER");
    if (*index < 0 || static_cast<std::size_t>(*index) >= steps.size())
      return error(std::string(table) + ".step", "row for step " + std::to_string(*index) +
                                                     ", which is not in steps (" +
                                                     std::to_string(steps.size()) + " steps)");
    return &steps[static_cast<std::size_t>(*index)];
  }

  Status images(std::vector<Step>& steps, const detail::SensorIndex& sensors) const {
    auto s = prepare(
        "SELECT step, slot, sensor_id, signals, T_world_sensor, joint_angles FROM tactile_images ORDER BY "
        "step, slot",
        "tactile_images");
    if (!s) return s.error();
    for (;;) {
      auto has = next(*s, "tactile_images");
      if (!has) return has.error();
      if (!*has) break;
      Row row(s->get(), "tactile_images");
      auto step = owner(row, steps, "tactile_images");
      if (!step) return step.error();
      Step& st = **step;
      const int k = st.index;
      if (st.images.size() >= detail::kMaxImagesPerStep)
        return error(detail::step_where(k, "tactile_images"),
                     "more than " + std::to_string(detail::kMaxImagesPerStep) + " images");
      auto slot = row.integer(1);
      if (!slot || *slot != static_cast<std::int64_t>(st.images.size()))
        return error(
            detail::step_where(k, "tactile_images.slot"),
            "expected slot " + std::to_string(st.images.size()) + " (slots are 0, 1, 2, ... per step)");
      auto sensor_id = row.small_int(2);
      if (!sensor_id) return type_error(detail::step_where(k, "tactile_images.sensor_id"), "INTEGER");
      const auto it = sensors.find(*sensor_id);
      if (it == sensors.end())
        return error(detail::step_where(k, "tactile_images.sensor_id"),
                     "unknown sensor id " + std::to_string(*sensor_id));
      const SensorLayout& layout = *it->second;
      const std::string tag = " (sensor " + std::to_string(*sensor_id) + ")";
      const std::size_t n = static_cast<std::size_t>(layout.rows) * static_cast<std::size_t>(layout.cols);
      const std::string signals_where = detail::step_where(k, "tactile_images.signals" + tag);
      auto sig = sized_blob(row, 3, signals_where, 4, detail::kMaxSensels, "float32");
      if (!sig) return sig.error();
      if (sig->size() / 4 != n)
        return error(signals_where, std::to_string(sig->size() / 4) + " values, expected " +
                                        std::to_string(n) + " (" + std::to_string(layout.rows) + " x " +
                                        std::to_string(layout.cols) + ")");
      TactileImage image;
      image.sensor_id = *sensor_id;
      image.signals = detail::decode_f32(*sig);
      auto T = pose(row, 4, detail::step_where(k, "tactile_images.T_world_sensor" + tag));
      if (!T) return T.error();
      image.T_world_sensor = *T;
      auto joints = sized_blob(row, 5, detail::step_where(k, "tactile_images.joint_angles" + tag), 8,
                               detail::kMaxJointAngles, "float64");
      if (!joints) return joints.error();
      image.joint_angles = detail::decode_f64(*joints);
      st.images.push_back(std::move(image));
    }
    return ok_status();
  }

  Status free_space(std::vector<Step>& steps) const {
    auto s =
        prepare("SELECT step, points, ray_origins, ray_ends FROM free_space ORDER BY step", "free_space");
    if (!s) return s.error();
    std::size_t rows = 0;
    for (;;) {
      auto has = next(*s, "free_space");
      if (!has) return has.error();
      if (!*has) break;
      Row row(s->get(), "free_space");
      auto step = owner(row, steps, "free_space");
      if (!step) return step.error();
      Step& st = **step;
      if (static_cast<std::size_t>(st.index) != rows)
        return error(detail::step_where(static_cast<int>(rows), "free_space"),
                     "row missing (one per step expected)");
      ++rows;
      const int k = st.index;
      auto points = sized_blob(row, 1, detail::step_where(k, "free_space.points"), 12, detail::kMaxFreePoints,
                               "float32 (x, y, z) triples");
      if (!points) return points.error();
      auto origins = sized_blob(row, 2, detail::step_where(k, "free_space.ray_origins"), 12,
                                detail::kMaxFreeRays, "float32 (x, y, z) triples");
      if (!origins) return origins.error();
      auto ends = sized_blob(row, 3, detail::step_where(k, "free_space.ray_ends"), 12, detail::kMaxFreeRays,
                             "float32 (x, y, z) triples");
      if (!ends) return ends.error();
      st.free_space.points = detail::decode_vec3f(*points);
      st.free_space.ray_origins = detail::decode_vec3f(*origins);
      st.free_space.ray_ends = detail::decode_vec3f(*ends);
    }
    if (rows != steps.size())
      return error(detail::step_where(static_cast<int>(rows), "free_space"),
                   "row missing (one per step expected)");
    return ok_status();
  }

  // Returns false in has_gt for a session recorded without ground truth (hardware).
  Status ground_truth(const std::vector<Step>& steps, GroundTruth& gt, bool& has_gt) const {
    auto s = prepare("SELECT object, mesh_path FROM ground_truth_object", "ground_truth_object");
    if (!s) return s.error();
    auto has = next(*s, "ground_truth_object");
    if (!has) return has.error();
    has_gt = *has;
    if (has_gt) {
      Row row(s->get(), "ground_truth_object");
      auto object = row.text(0);
      if (!object) return type_error(row.field("object"), "TEXT");
      auto mesh = row.text(1);
      if (!mesh) return type_error(row.field("mesh_path"), "TEXT");
      gt.object = std::move(*object);
      gt.mesh_path = std::move(*mesh);
      has = next(*s, "ground_truth_object");
      if (!has) return has.error();
      if (*has) return error("ground_truth_object", "more than one row (expected at most one)");
    }

    auto p = prepare("SELECT step, T_world_object, T_world_eef FROM ground_truth_poses ORDER BY step",
                     "ground_truth_poses");
    if (!p) return p.error();
    for (;;) {
      auto row_has = next(*p, "ground_truth_poses");
      if (!row_has) return row_has.error();
      if (!*row_has) break;
      if (!has_gt) return error("ground_truth_poses", "poses without a ground_truth_object row");
      Row row(p->get(), "ground_truth_poses");
      const int expected = static_cast<int>(gt.T_world_object.size());
      auto index = row.integer(0);
      if (!index) return type_error("ground_truth_poses.step", "INTEGER");
      if (*index != expected)
        return error("ground_truth_poses.step", "found step " + std::to_string(*index) + " where step " +
                                                    std::to_string(expected) +
                                                    " was expected (one pose per step)");
      if (gt.T_world_object.size() >= steps.size())
        return error("ground_truth_poses", "more poses than steps (" + std::to_string(steps.size()) + ")");
      auto T = pose(row, 1, detail::step_where(expected, "ground_truth_poses.T_world_object"));
      if (!T) return T.error();
      auto T_eef = pose(row, 2, detail::step_where(expected, "ground_truth_poses.T_world_eef"));
      if (!T_eef) return T_eef.error();
      gt.T_world_object.push_back(*T);
      gt.T_world_eef.push_back(*T_eef);
    }
    if (has_gt && gt.T_world_object.size() != steps.size())
      return error("ground_truth_poses", std::to_string(gt.T_world_object.size()) + " poses for " +
                                             std::to_string(steps.size()) + " steps (one per step expected)");
    return ok_status();
  }

 private:
  std::string path_;
  sqlite3* db_;
};

}  // namespace

Result<Session> read_session(const std::string& path) {
  auto opened = detail::open_untrusted(path);
  if (!opened) return opened.error();
  sqlite3* db = opened->db.get();
  // One read transaction: a live writer's later commits do not mix into this snapshot.
  if (std::string err = storage::exec(db, "BEGIN"); !err.empty())
    return make_error(path, "", "cannot read: " + err);
  const Reader reader(path, db);

  Session session;
  session.path = path;
  session.format_version = opened->format_version;
  auto metadata = reader.metadata_of_format(opened->format_version);
  if (!metadata) return metadata.error();
  session.metadata = std::move(*metadata);
  auto sensors = reader.sensors();
  if (!sensors) return sensors.error();
  session.sensors = std::move(*sensors);
  detail::SensorIndex index;
  if (auto p = detail::index_sensors(session.sensors, index)) return reader.problem(*p);
  auto steps = reader.steps();
  if (!steps) return steps.error();
  session.steps = std::move(*steps);
  if (Status s = reader.images(session.steps, index); !s) return s.error();
  if (Status s = reader.free_space(session.steps); !s) return s.error();
  for (const Step& step : session.steps)
    if (auto p = detail::check_step(step, index)) return reader.problem(*p);
  if (Status s = reader.ground_truth(session.steps, session.ground_truth, session.has_ground_truth); !s)
    return s.error();
  storage::exec(db, "COMMIT");
  return session;
}

Result<SessionSummary> read_session_summary(const std::string& path) {
  auto opened = detail::open_untrusted(path);
  if (!opened) return opened.error();
  sqlite3* db = opened->db.get();
  if (std::string err = storage::exec(db, "BEGIN"); !err.empty())
    return make_error(path, "", "cannot read: " + err);
  const Reader reader(path, db);
  SessionSummary summary;
  summary.path = path;
  summary.format_version = opened->format_version;
  auto metadata = reader.metadata_of_format(opened->format_version);
  if (!metadata) return metadata.error();
  summary.metadata = std::move(*metadata);
  auto sensors = reader.sensors();
  if (!sensors) return sensors.error();
  summary.sensors = sensors->size();
  auto steps = reader.steps();  // small rows: index, flag, action, one pose
  if (!steps) return steps.error();
  summary.steps = steps->size();
  for (const Step& step : *steps) summary.valid_steps += step.valid ? 1 : 0;
  GroundTruth gt;
  if (Status s = reader.ground_truth(*steps, gt, summary.has_ground_truth); !s) return s.error();
  summary.gt_object = gt.object;
  storage::exec(db, "COMMIT");
  return summary;
}

}  // namespace haptoscope::session
