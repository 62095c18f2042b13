#pragma once
// Fixtures for the annotation tests: small written sessions (format 2), copies of a committed
// format 1 session, raw SQLite access, every annotation kind.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/annotation/annotation_edit.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/session/session_store.hpp"
#include "tests/session/session_test_util.hpp"

namespace haptoscope::annotation::test {

namespace fs = std::filesystem;

// A per-test directory, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("haptoscope_annotation_" + std::to_string(::getpid()) + "_" +
                                         info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// A format-2 session of `steps` steps with 4 pads of 6 x 4 sensels and ground truth.
inline std::string write_session(const std::string& path, int steps = 6) {
  const auto sensors = session::test::make_layouts(4, 6, 4);
  auto w =
      session::SessionWriter::create(path, session::test::make_metadata(), sensors, "mug", "mug.stl", true);
  EXPECT_TRUE(w.ok()) << w.error().message;
  for (int k = 0; k < steps; ++k) {
    Status s =
        (*w)->append_step(session::test::make_step(k, sensors, 20), session::test::make_object_pose(k));
    EXPECT_TRUE(s.ok()) << s.error().message;
  }
  EXPECT_TRUE((*w)->close().ok());
  return path;
}

// A copy of a committed session recorded before annotations existed (format 1).
inline std::string copy_format1_session(const std::string& path) {
  fs::copy_file(std::string(HAPTOSCOPE_SOURCE_DIR) + "/sessions/hex_nut_ground_wuc.hsession", path,
                fs::copy_options::overwrite_existing);
  return path;
}

inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs SQL on the file directly (triggers off like every Haptoscope connection); "" or the message.
inline std::string raw_exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_TRIGGER, 0, nullptr);
  char* msg = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg);
  std::string out = rc == SQLITE_OK ? "" : (msg ? msg : "error");
  sqlite3_free(msg);
  sqlite3_close(db);
  return out;
}

// The first column of the first row of a query, or -1.
inline long long raw_int(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  long long v = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
    v = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

// The first column of the first row of a query as text, or "".
inline std::string raw_text(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  std::string v;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
    if (const unsigned char* t = sqlite3_column_text(st, 0)) v = reinterpret_cast<const char*>(t);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

inline std::unique_ptr<AnnotationStore> open_store(const std::string& path, bool read_only = false) {
  auto s = AnnotationStore::open_file(path, OpenOptions{read_only});
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s.ok() ? std::move(*s) : nullptr;
}

inline void expect_ok(const Status& s) { EXPECT_TRUE(s.ok()) << s.error().message; }

// One edit of every annotation kind (valid for write_session's shape: steps 0-5, sensors 0-3).
inline std::vector<Edit> every_kind_edits(int steps) {
  return {
      define_label(LabelKind::step, "occluded", "the camera could not see the object"),
      define_label(LabelKind::image, "blurry", ""),
      set_ground_truth(std::string("cup"), 1, geometry::pose_from_xyz_rpy(0.01, -0.02, 0.03, 0.1, 0.2, 0.3),
                       true, steps),
      set_step_label(2, std::string("invalid")),
      set_step_label(3, std::string("occluded")),
      set_step_label(4, std::string("slip")),
      set_image_label(0, 0, std::string("edge")),
      set_image_label(0, 1, std::string("blurry")),
      set_sensel_mask(2, {0, 5, 23, 5}),
      set_note(-1, std::string("session note \xE2\x9C\x93")),
      set_note(3, std::string("step three")),
      set_bookmark(1, std::string("first touch")),
  };
}

inline bool same_annotations(const Annotations& a, const Annotations& b) {
  if (a.labels.size() != b.labels.size()) return false;
  for (const auto& [k, v] : a.labels) {
    auto it = b.labels.find(k);
    if (it == b.labels.end() || it->second.description != v.description || it->second.builtin != v.builtin)
      return false;
  }
  if (a.ground_truth_poses.size() != b.ground_truth_poses.size()) return false;
  for (const auto& [k, T] : a.ground_truth_poses) {
    auto it = b.ground_truth_poses.find(k);
    if (it == b.ground_truth_poses.end() || !(it->second.matrix() == T.matrix())) return false;
  }
  return a.ground_truth_object == b.ground_truth_object && a.step_labels == b.step_labels &&
         a.image_labels == b.image_labels && a.sensel_masks == b.sensel_masks && a.notes == b.notes &&
         a.bookmarks == b.bookmarks;
}

}  // namespace haptoscope::annotation::test
