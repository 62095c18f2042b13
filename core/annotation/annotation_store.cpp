#include "core/annotation/annotation_store.hpp"

#include <chrono>
#include <ctime>

#include "core/annotation/annotation_json.hpp"
#include "core/annotation/annotation_lock.hpp"
#include "core/annotation/annotation_rows.hpp"
#include "core/session/session_schema.hpp"
#include "core/session/session_store.hpp"
#include "core/session/untrusted_open.hpp"
#include "core/storage/sqlite_handle.hpp"

namespace haptoscope::annotation {
namespace {

using storage::Statement;

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

SessionShape shape_of(const session::Session& session) {
  SessionShape shape;
  shape.steps = static_cast<int>(session.steps.size());
  for (const session::SensorLayout& s : session.sensors) shape.sensels[s.id] = s.rows * s.cols;
  for (const session::Step& step : session.steps) {
    std::vector<int> ids;
    for (const session::TactileImage& image : step.images) ids.push_back(image.sensor_id);
    shape.image_sensors.push_back(std::move(ids));
  }
  return shape;
}

struct AnnotationStore::Impl {
  std::string path;
  SessionShape shape;
  storage::DbHandle db;
  int format_version = 0;
  std::unique_ptr<AnnotationLock> lock;
  bool read_only = true;
  std::string reason;
  Annotations state;
  std::vector<HistoryEntry> history;

  Status load() {
    Result<detail::LoadedAnnotations> loaded =
        detail::load_annotations(db.get(), path, format_version, shape);
    if (!loaded) return loaded.error();
    state = std::move(loaded->annotations);
    history = std::move(loaded->history);
    return ok_status();
  }

  Status refuse_read_only() const { return make_error(path, "", "annotations are read-only: " + reason); }

  // Runs `body` in one write transaction (creating the annotation tables of a format 1 file first).
  template <class Body>
  Status transaction(const char* what, Body body) {
    if (std::string err = storage::exec(db.get(), "BEGIN IMMEDIATE"); !err.empty())
      return make_error(path, "", std::string("cannot ") + what + ": " + err);
    const auto fail = [&](const std::string& message) {
      storage::exec(db.get(), "ROLLBACK");
      return make_error(path, "", std::string("cannot ") + what + ": " + message);
    };
    if (format_version < 2) {
      if (std::string err = storage::exec(db.get(), session::detail::annotation_schema_sql()); !err.empty())
        return fail("creating the annotation tables: " + err);
      if (std::string err = storage::exec(db.get(), "PRAGMA user_version = 2"); !err.empty())
        return fail("setting format version 2: " + err);
    }
    if (std::string err = body(); !err.empty()) return fail(err);
    if (std::string err = storage::exec(db.get(), "COMMIT"); !err.empty()) return fail(err);
    format_version = 2;
    return ok_status();
  }
};

AnnotationStore::AnnotationStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

AnnotationStore::~AnnotationStore() {
  if (impl_ && impl_->db && !impl_->read_only) {
    // Back to one self-contained file; fails harmlessly while a reader still has it open.
    storage::exec(impl_->db.get(), "PRAGMA wal_checkpoint(TRUNCATE)");
    storage::exec(impl_->db.get(), "PRAGMA journal_mode=DELETE");
  }
  if (impl_) impl_->db.reset();  // close before the lock is released
}

Result<std::unique_ptr<AnnotationStore>> AnnotationStore::open_file(const std::string& path,
                                                                    const OpenOptions& options) {
  Result<session::Session> s = session::read_session(path);
  if (!s) return s.error();
  return open(*s, options);
}

Result<std::unique_ptr<AnnotationStore>> AnnotationStore::open(const session::Session& session,
                                                               const OpenOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->path = session.path;
  impl->shape = shape_of(session);
  if (options.read_only) impl->reason = "opened read-only on request";

  if (!options.read_only) {
    std::string holder;
    Result<std::unique_ptr<AnnotationLock>> lock = AnnotationLock::try_acquire(session.path, holder);
    if (!lock)
      impl->reason = lock.error().message + ": opened read-only";
    else if (!*lock)
      impl->reason = session.path + " is being annotated by " + holder + ": opened read-only";
    else
      impl->lock = std::move(*lock);
  }
  if (impl->lock) {
    Result<session::detail::OpenedFile> opened = session::detail::open_untrusted_writable(session.path);
    if (opened) {
      impl->db = std::move(opened->db);
      impl->format_version = opened->format_version;
      impl->read_only = false;
      // WAL: readers of the file (immutable opens) see the log and take locks while it exists.
      if (std::string err = storage::exec(impl->db.get(), "PRAGMA journal_mode=WAL"); !err.empty())
        return make_error(session.path, "", "cannot switch to WAL for editing: " + err);
      if (std::string err = storage::exec(impl->db.get(), "PRAGMA synchronous=FULL"); !err.empty())
        return make_error(session.path, "", "cannot set synchronous=FULL: " + err);
    } else {
      impl->reason = opened.error().message + ": opened read-only";
      impl->lock.reset();
    }
  }
  if (impl->read_only) {
    // Not immutable: another process may be editing it (reload() then sees its committed edits).
    Result<session::detail::OpenedFile> opened = session::detail::open_untrusted(session.path, true);
    if (!opened) return opened.error();
    impl->db = std::move(opened->db);
    impl->format_version = opened->format_version;
  }
  if (Status s = impl->load(); !s) return s.error();
  return std::unique_ptr<AnnotationStore>(new AnnotationStore(std::move(impl)));
}

const std::string& AnnotationStore::path() const { return impl_->path; }
bool AnnotationStore::read_only() const { return impl_->read_only; }
const std::string& AnnotationStore::read_only_reason() const { return impl_->reason; }
const Annotations& AnnotationStore::annotations() const { return impl_->state; }
const SessionShape& AnnotationStore::shape() const { return impl_->shape; }
const std::vector<HistoryEntry>& AnnotationStore::history() const { return impl_->history; }

Status AnnotationStore::reload() { return impl_->load(); }

bool AnnotationStore::can_undo() const { return undo_description().has_value(); }
bool AnnotationStore::can_redo() const { return redo_description().has_value(); }

std::optional<std::string> AnnotationStore::undo_description() const {
  for (auto it = impl_->history.rbegin(); it != impl_->history.rend(); ++it)
    if (!it->undone) return it->description;
  return std::nullopt;
}

std::optional<std::string> AnnotationStore::redo_description() const {
  for (const HistoryEntry& h : impl_->history)
    if (h.undone) return h.description;
  return std::nullopt;
}

Status AnnotationStore::apply(Edit edit) {
  Impl& m = *impl_;
  if (m.read_only) return m.refuse_read_only();
  Annotations next = m.state;
  Edit recorded{edit.description, {}};
  for (Change& c : edit.changes) {
    c.before = value_of(next, c.key);
    if (c.before == c.after) continue;
    set_value(next, c.key, c.after);
    recorded.changes.push_back(std::move(c));
  }
  if (recorded.changes.empty()) return ok_status();
  if (std::optional<Problem> p = check_annotations(next, m.shape)) return make_error(m.path, "", p->message);
  const std::string created = utc_now();
  const std::string changes_json = edit_to_json(recorded);
  std::int64_t seq = 0;
  Status s = m.transaction("store the edit", [&]() -> std::string {
    for (const Change& c : recorded.changes)
      if (std::string err = detail::write_row(m.db.get(), c.key, c.after); !err.empty()) return err;
    if (std::string err = storage::exec(m.db.get(), "DELETE FROM annotation_history WHERE undone = 1");
        !err.empty())
      return err;
    Statement ins(
        m.db.get(),
        "INSERT INTO annotation_history(description, changes, undone, created_utc) VALUES (?1, ?2, 0, ?3)");
    if (!ins.valid()) return ins.error();
    ins.bind_text(1, recorded.description);
    ins.bind_text(2, changes_json);
    ins.bind_text(3, created);
    if (ins.step() != SQLITE_DONE) return storage::last_error(m.db.get());
    seq = sqlite3_last_insert_rowid(m.db.get());
    return {};
  });
  if (!s) return s;
  m.state = std::move(next);
  std::erase_if(m.history, [](const HistoryEntry& h) { return h.undone; });
  m.history.push_back({seq, recorded.description, false, created});
  return ok_status();
}

namespace {

// Undo (forward = false) or redo (forward = true) the history entry `entry`.
Status step_history(AnnotationStore::Impl& m, HistoryEntry& entry, bool forward) {
  Statement q(m.db.get(), "SELECT changes FROM annotation_history WHERE seq = ?1");
  if (!q.valid()) return make_error(m.path, "annotation_history", q.error());
  q.bind_int64(1, entry.seq);
  if (q.step() != SQLITE_ROW || q.column_type(0) != SQLITE_TEXT)
    return make_error(m.path, "annotation_history, seq " + std::to_string(entry.seq),
                      "changes: missing or not TEXT");
  Result<Edit> edit = edit_from_json(q.column_text(0));
  q.reset();
  if (!edit)
    return make_error(m.path, "annotation_history, seq " + std::to_string(entry.seq), edit.error().message);
  const Edit step = forward ? *edit : inverse(*edit);
  Annotations next = m.state;
  for (const Change& c : step.changes) {
    if (value_of(next, c.key) != c.before)
      return make_error(m.path, "annotation_history, seq " + std::to_string(entry.seq),
                        std::string("the annotations no longer match this edit (") + table_name(c.key.table) +
                            "): cannot " + (forward ? "redo" : "undo") + " it");
    set_value(next, c.key, c.after);
  }
  if (std::optional<Problem> p = check_annotations(next, m.shape)) return make_error(m.path, "", p->message);
  Status s = m.transaction(forward ? "redo" : "undo", [&]() -> std::string {
    for (const Change& c : step.changes)
      if (std::string err = detail::write_row(m.db.get(), c.key, c.after); !err.empty()) return err;
    Statement upd(m.db.get(), "UPDATE annotation_history SET undone = ?1 WHERE seq = ?2");
    if (!upd.valid()) return upd.error();
    upd.bind_int64(1, forward ? 0 : 1);
    upd.bind_int64(2, entry.seq);
    if (upd.step() != SQLITE_DONE) return storage::last_error(m.db.get());
    return {};
  });
  if (!s) return s;
  m.state = std::move(next);
  entry.undone = !forward;
  return ok_status();
}

}  // namespace

Status AnnotationStore::undo() {
  Impl& m = *impl_;
  if (m.read_only) return m.refuse_read_only();
  for (auto it = m.history.rbegin(); it != m.history.rend(); ++it)
    if (!it->undone) return step_history(m, *it, false);
  return make_error(m.path, "", "nothing to undo");
}

Status AnnotationStore::redo() {
  Impl& m = *impl_;
  if (m.read_only) return m.refuse_read_only();
  for (HistoryEntry& h : m.history)
    if (h.undone) return step_history(m, h, true);
  return make_error(m.path, "", "nothing to redo");
}

Result<Annotations> read_annotations(const session::Session& session) {
  Result<std::unique_ptr<AnnotationStore>> store = AnnotationStore::open(session, OpenOptions{true});
  if (!store) return store.error();
  return (*store)->annotations();
}

Result<Annotations> read_annotations(const std::string& session_path) {
  Result<session::Session> s = session::read_session(session_path);
  if (!s) return s.error();
  return read_annotations(*s);
}

}  // namespace haptoscope::annotation
