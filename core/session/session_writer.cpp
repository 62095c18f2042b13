// SessionWriter: one SQLite file per session, one transaction per step, WAL while recording.

#include <fcntl.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/session/blob_codec.hpp"
#include "core/session/session_checks.hpp"
#include "core/session/session_limits.hpp"
#include "core/session/session_schema.hpp"
#include "core/session/session_store.hpp"
#include "core/storage/sqlite_handle.hpp"

namespace haptoscope::session {
namespace {

using detail::Bytes;
using storage::DbHandle;
using storage::Statement;

Error problem_error(const std::string& path, const detail::Problem& p) {
  return make_error(path, p.where, p.what);
}

// Creates the file exclusively, so an existing session is never overwritten by accident or by a race.
Status create_empty_file(const std::string& path, bool overwrite) {
  std::error_code ec;
  if (overwrite) {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::filesystem::remove(path + suffix, ec);
      if (ec) return make_error(path + suffix, "", "cannot remove for overwrite: " + ec.message());
    }
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err == EEXIST) return make_error(path, "", "already exists (pass overwrite to replace it)");
    return make_error(path, "", std::string("cannot create: ") + std::strerror(err));
  }
  ::close(fd);
  return ok_status();
}

class SqliteSessionWriter final : public SessionWriter {
 public:
  SqliteSessionWriter(std::string path, DbHandle db, std::vector<SensorLayout> sensors, bool has_gt)
      : path_(std::move(path)), db_(std::move(db)), sensors_(std::move(sensors)), has_gt_(has_gt) {}

  ~SqliteSessionWriter() override {
    // Without close() the last committed step is still safe (WAL); statements must go before the db.
    finalize_statements();
  }

  Status prepare() {
    if (auto p = detail::index_sensors(sensors_, index_)) return problem_error(path_, *p);
    insert_step_ =
        Statement(db_.get(), "INSERT INTO steps(step, valid, action, T_world_eef) VALUES (?1, ?2, ?3, ?4)");
    insert_image_ = Statement(db_.get(),
                              "INSERT INTO tactile_images(step, slot, sensor_id, signals, T_world_sensor, "
                              "joint_angles) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    insert_free_ = Statement(
        db_.get(), "INSERT INTO free_space(step, points, ray_origins, ray_ends) VALUES (?1, ?2, ?3, ?4)");
    insert_gt_ = Statement(
        db_.get(), "INSERT INTO ground_truth_poses(step, T_world_object, T_world_eef) VALUES (?1, ?2, ?3)");
    for (const Statement* s : {&insert_step_, &insert_image_, &insert_free_, &insert_gt_})
      if (!s->valid()) return make_error(path_, "", "cannot prepare insert: " + s->error());
    return ok_status();
  }

  Status append_step(const Step& step, const GroundTruthStep& truth) override {
    if (!has_gt_)
      return make_error(path_, detail::step_where(step.index, "ground_truth_poses"),
                        "session was created without ground truth; use append_step(step)");
    return append(step, &truth);
  }

  Status append_step(const Step& step, const geometry::Pose& T_world_object_true) override {
    return append_step(step, GroundTruthStep{T_world_object_true, step.T_world_eef});
  }

  Status append_step(const Step& step) override {
    if (has_gt_)
      return make_error(path_, detail::step_where(step.index, "ground_truth_poses"),
                        "session has a ground-truth object; every step needs T_world_object");
    return append(step, nullptr);
  }

  std::size_t steps_written() const override { return steps_written_; }

  Status close() override {
    if (!db_) return make_error(path_, "", "session writer already closed");
    finalize_statements();
    std::string err = storage::exec(db_.get(), "PRAGMA wal_checkpoint(TRUNCATE)");
    if (err.empty()) err = storage::exec(db_.get(), "PRAGMA journal_mode=DELETE");
    const int rc = sqlite3_close(db_.release());
    if (!err.empty()) return make_error(path_, "", "cannot finish the file: " + err);
    if (rc != SQLITE_OK) return make_error(path_, "", std::string("cannot close: ") + sqlite3_errstr(rc));
    return ok_status();
  }

 private:
  void finalize_statements() {
    insert_step_ = Statement();
    insert_image_ = Statement();
    insert_free_ = Statement();
    insert_gt_ = Statement();
  }

  Status fail(const Step& step, const std::string& what) {
    storage::exec(db_.get(), "ROLLBACK");
    return make_error(path_, detail::step_where(step.index, "append"),
                      what + ": " + storage::last_error(db_.get()));
  }

  static bool done(Statement& s) {
    const int rc = s.step();
    s.reset();
    return rc == SQLITE_DONE;
  }

  Status append(const Step& step, const GroundTruthStep* truth) {
    if (!db_) return make_error(path_, "", "session writer already closed");
    if (step.index < 0 || static_cast<std::size_t>(step.index) != steps_written_)
      return make_error(path_, detail::step_where(step.index, "steps.step"),
                        "expected step index " + std::to_string(steps_written_) +
                            " (steps are numbered 0, 1, 2, ... in the order they are appended)");
    if (steps_written_ >= detail::kMaxSteps)
      return make_error(path_, "steps",
                        "at most " + std::to_string(detail::kMaxSteps) + " steps per session");
    if (auto p = detail::check_step(step, index_)) return problem_error(path_, *p);
    if (truth != nullptr) {
      if (auto p = detail::check_pose(truth->T_world_object,
                                      detail::step_where(step.index, "ground_truth_poses.T_world_object")))
        return problem_error(path_, *p);
      if (auto p = detail::check_pose(truth->T_world_eef,
                                      detail::step_where(step.index, "ground_truth_poses.T_world_eef")))
        return problem_error(path_, *p);
    }

    if (std::string err = storage::exec(db_.get(), "BEGIN IMMEDIATE"); !err.empty())
      return make_error(path_, detail::step_where(step.index, "append"), "cannot begin transaction: " + err);

    const Bytes eef = detail::encode_pose(step.T_world_eef);
    insert_step_.bind_int64(1, step.index);
    insert_step_.bind_int64(2, step.valid ? 1 : 0);
    insert_step_.bind_text(3, step.action);
    insert_step_.bind_blob(4, eef);
    if (!done(insert_step_)) return fail(step, "cannot insert into steps");

    for (std::size_t slot = 0; slot < step.images.size(); ++slot) {
      const TactileImage& image = step.images[slot];
      const Bytes signals = detail::encode_f32(image.signals);
      const Bytes pose = detail::encode_pose(image.T_world_sensor);
      const Bytes joints = detail::encode_f64(image.joint_angles);
      insert_image_.bind_int64(1, step.index);
      insert_image_.bind_int64(2, static_cast<std::int64_t>(slot));
      insert_image_.bind_int64(3, image.sensor_id);
      insert_image_.bind_blob(4, signals);
      insert_image_.bind_blob(5, pose);
      insert_image_.bind_blob(6, joints);
      if (!done(insert_image_)) return fail(step, "cannot insert into tactile_images");
    }

    const Bytes points = detail::encode_vec3f(step.free_space.points);
    const Bytes origins = detail::encode_vec3f(step.free_space.ray_origins);
    const Bytes ends = detail::encode_vec3f(step.free_space.ray_ends);
    insert_free_.bind_int64(1, step.index);
    insert_free_.bind_blob(2, points);
    insert_free_.bind_blob(3, origins);
    insert_free_.bind_blob(4, ends);
    if (!done(insert_free_)) return fail(step, "cannot insert into free_space");

    if (truth != nullptr) {
      const Bytes gt = detail::encode_pose(truth->T_world_object);
      const Bytes gt_eef = detail::encode_pose(truth->T_world_eef);
      insert_gt_.bind_int64(1, step.index);
      insert_gt_.bind_blob(2, gt);
      insert_gt_.bind_blob(3, gt_eef);
      if (!done(insert_gt_)) return fail(step, "cannot insert into ground_truth_poses");
    }

    if (std::string err = storage::exec(db_.get(), "COMMIT"); !err.empty()) {
      storage::exec(db_.get(), "ROLLBACK");
      return make_error(path_, detail::step_where(step.index, "append"), "cannot commit: " + err);
    }
    ++steps_written_;
    return ok_status();
  }

  std::string path_;
  DbHandle db_;  // declared before the statements: destroyed after them
  std::vector<SensorLayout> sensors_;
  detail::SensorIndex index_;
  bool has_gt_ = false;
  std::size_t steps_written_ = 0;
  Statement insert_step_;
  Statement insert_image_;
  Statement insert_free_;
  Statement insert_gt_;
};

// Schema, header pragmas, metadata, sensors and the ground-truth object: all or nothing.
Status write_header(sqlite3* db, const std::string& path, const SessionMetadata& m,
                    const std::vector<SensorLayout>& sensors, const std::string& gt_object,
                    const std::string& gt_mesh_path, bool has_gt) {
  auto fail = [&](const std::string& what) {
    storage::exec(db, "ROLLBACK");
    return make_error(path, "create", what + ": " + storage::last_error(db));
  };
  if (std::string err = storage::exec(db, "BEGIN IMMEDIATE"); !err.empty())
    return make_error(path, "create", "cannot begin transaction: " + err);
  const std::string pragmas = "PRAGMA application_id=" + std::to_string(kApplicationId) +
                              "; PRAGMA user_version=" + std::to_string(kFormatVersion) + ";";
  if (std::string err = storage::exec(db, pragmas.c_str()); !err.empty()) return fail("cannot write header");
  if (std::string err = storage::exec(db, detail::schema_sql()); !err.empty())
    return fail("cannot create schema");

  Statement meta(
      db,
      "INSERT INTO metadata(id, created_utc, tool_version, seed, preset, strategy, object, sensor_kind, "
      "movable, notes) VALUES (1, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  if (!meta.valid()) return fail("cannot prepare metadata insert");
  meta.bind_text(1, m.created_utc);
  meta.bind_text(2, m.tool_version);
  meta.bind_int64(3, std::bit_cast<std::int64_t>(m.seed));  // FORMAT.md: seed is the uint64's bits
  meta.bind_text(4, m.preset);
  meta.bind_text(5, m.strategy);
  meta.bind_text(6, m.object);
  meta.bind_text(7, m.sensor_kind);
  meta.bind_int64(8, m.movable ? 1 : 0);
  meta.bind_text(9, m.notes);
  if (meta.step() != SQLITE_DONE) return fail("cannot insert metadata");

  Statement param(db, "INSERT INTO recording_params(name, value) VALUES (?1, ?2)");
  if (!param.valid()) return fail("cannot prepare recording_params insert");
  for (const RecordingParam& p : m.recording_params) {
    param.bind_text(1, p.name);
    param.bind_double(2, p.value);
    if (param.step() != SQLITE_DONE) return fail("cannot insert recording_params " + p.name);
    param.reset();
  }

  Statement sensor(
      db,
      "INSERT INTO sensors(id, name, \"rows\", cols, pitch_row, pitch_col, foam_thickness, e_max, "
      "sensel_xy, gain, curve_compression, curve_signal, finger, link, used_for_contact) VALUES "
      "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)");
  if (!sensor.valid()) return fail("cannot prepare sensors insert");
  for (const SensorLayout& s : sensors) {
    const Bytes xy = detail::encode_vec2d(s.sensel_xy);
    const Bytes gain = detail::encode_f64(s.gain);
    const Bytes comp = detail::encode_f64(s.curve.compression);
    const Bytes sig = detail::encode_f64(s.curve.signal);
    sensor.bind_int64(1, s.id);
    sensor.bind_text(2, s.name);
    sensor.bind_int64(3, s.rows);
    sensor.bind_int64(4, s.cols);
    sensor.bind_double(5, s.pitch_row);
    sensor.bind_double(6, s.pitch_col);
    sensor.bind_double(7, s.foam_thickness);
    sensor.bind_double(8, s.e_max);
    sensor.bind_blob(9, xy);
    sensor.bind_blob(10, gain);
    sensor.bind_blob(11, comp);
    sensor.bind_blob(12, sig);
    sensor.bind_int64(13, s.finger);
    sensor.bind_int64(14, s.link);
    sensor.bind_int64(15, s.used_for_contact ? 1 : 0);
    if (sensor.step() != SQLITE_DONE) return fail("cannot insert sensor " + std::to_string(s.id));
    sensor.reset();
  }

  if (has_gt) {
    Statement gt(db, "INSERT INTO ground_truth_object(id, object, mesh_path) VALUES (1, ?1, ?2)");
    if (!gt.valid()) return fail("cannot prepare ground_truth_object insert");
    gt.bind_text(1, gt_object);
    gt.bind_text(2, gt_mesh_path);
    if (gt.step() != SQLITE_DONE) return fail("cannot insert ground_truth_object");
  }
  if (std::string err = storage::exec(db, "COMMIT"); !err.empty()) return fail("cannot commit: " + err);
  return ok_status();
}

}  // namespace

Result<std::unique_ptr<SessionWriter>> SessionWriter::create(
    const std::string& path, const SessionMetadata& metadata, const std::vector<SensorLayout>& sensors,
    const std::string& gt_object, const std::string& gt_mesh_path, bool overwrite) {
  if (auto p = detail::check_metadata(metadata)) return problem_error(path, *p);
  detail::SensorIndex index;
  if (auto p = detail::index_sensors(sensors, index)) return problem_error(path, *p);
  if (gt_object.size() > detail::kMaxTextBytes || gt_mesh_path.size() > detail::kMaxTextBytes)
    return make_error(path, "ground_truth_object", "name or mesh path too long");
  const bool has_gt = !gt_object.empty() || !gt_mesh_path.empty();

  if (Status s = create_empty_file(path, overwrite); !s) return s.error();

  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOFOLLOW, nullptr);
  DbHandle db(raw);
  if (rc != SQLITE_OK)
    return make_error(path, "", "cannot open for writing: " + storage::last_error(db.get()));
  sqlite3_extended_result_codes(db.get(), 1);
  sqlite3_db_config(db.get(), SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  sqlite3_db_config(db.get(), SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  if (std::string err = storage::exec(db.get(), "PRAGMA foreign_keys=ON"); !err.empty())
    return make_error(path, "create", err);

  if (Status s = write_header(db.get(), path, metadata, sensors, gt_object, gt_mesh_path, has_gt); !s)
    return s.error();
  // FULL: a commit is on disk when append_step returns (power loss included); WAL keeps the
  // committed prefix readable when the process dies mid-transaction.
  for (const char* pragma : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL"}) {
    if (std::string err = storage::exec(db.get(), pragma); !err.empty())
      return make_error(path, "create", std::string(pragma) + ": " + err);
  }

  auto writer = std::make_unique<SqliteSessionWriter>(path, std::move(db), sensors, has_gt);
  if (Status s = writer->prepare(); !s) return s.error();
  return std::unique_ptr<SessionWriter>(std::move(writer));
}

}  // namespace haptoscope::session
