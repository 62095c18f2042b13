#pragma once
// Shared fixtures for the session tests: deterministic sessions, bit-exact comparison, raw SQLite.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/session/session_store.hpp"

namespace haptoscope::session::test {

inline geometry::Pose random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return geometry::pose_from_xyz_rpy(u(rng), u(rng), u(rng), 3 * u(rng), 1.5 * u(rng), 3 * u(rng));
}

inline SensorLayout make_layout(int id, int rows, int cols) {
  std::mt19937 rng(static_cast<unsigned>(1000 + id));
  std::uniform_real_distribution<double> u(0.9, 1.1);
  SensorLayout l;
  l.id = id;
  l.name = "pad_" + std::to_string(id);
  l.rows = rows;
  l.cols = cols;
  l.pitch_row = 0.0022 + 1e-5 * id;
  l.pitch_col = 0.0025;
  l.foam_thickness = 0.004;
  l.e_max = 1.0 + 0.01 * id;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      l.sensel_xy.emplace_back((r - (rows - 1) / 2.0) * l.pitch_row, (c - (cols - 1) / 2.0) * l.pitch_col);
      l.gain.push_back(u(rng));
    }
  l.curve.compression = {0.0, 0.2, 0.5, 0.8, 1.0};
  l.curve.signal = {0.0, 0.1, 0.6, 1.0, 0.7};
  l.finger = id / 2;
  l.link = id % 2;
  l.used_for_contact = id != 3;
  return l;
}

inline std::vector<SensorLayout> make_layouts(int count, int rows = 27, int cols = 12) {
  std::vector<SensorLayout> out;
  for (int i = 0; i < count; ++i) out.push_back(make_layout(i, rows, cols));
  return out;
}

inline SessionMetadata make_metadata() {
  SessionMetadata m;
  m.created_utc = "2026-12-13T04:41:07Z";
  m.tool_version = "0.1.0";
  m.seed = 0xF00DCAFEDEADBEEFull;  // above INT64_MAX: exercises the bit-cast
  m.preset = "underwater";
  m.strategy = "wuc";
  m.object = "mug";
  m.sensor_kind = "hi-res";
  m.movable = true;
  m.notes = "haptoscope record --preset underwater \xE2\x9C\x93";
  return m;
}

// Deterministic in (k, sensors): the crash test regenerates steps to compare.
inline Step make_step(int k, const std::vector<SensorLayout>& sensors, std::size_t free_points = 200) {
  std::mt19937 rng(static_cast<unsigned>(7 + k));
  std::uniform_real_distribution<float> uf(-0.5f, 0.5f);
  Step s;
  s.index = k;
  s.valid = k % 3 != 1;
  s.action = k % 2 == 0 ? "wuc-approach" : "rotate-and-touch";
  s.T_world_eef = random_pose(rng);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    if ((k + static_cast<int>(i)) % 5 == 4) continue;  // not every pad every step
    TactileImage image;
    image.sensor_id = sensors[i].id;
    const std::size_t n = static_cast<std::size_t>(sensors[i].rows * sensors[i].cols);
    for (std::size_t j = 0; j < n; ++j) image.signals.push_back(uf(rng) + 0.5f);
    image.T_world_sensor = random_pose(rng);
    image.joint_angles = {0.1 * k, -0.2, 0.3 + 1e-9 * static_cast<double>(i)};
    s.images.push_back(std::move(image));
  }
  for (std::size_t j = 0; j < free_points; ++j) s.free_space.points.emplace_back(uf(rng), uf(rng), uf(rng));
  for (int j = 0; j < 7; ++j) {
    s.free_space.ray_origins.emplace_back(uf(rng), uf(rng), uf(rng));
    s.free_space.ray_ends.emplace_back(uf(rng), uf(rng), uf(rng));
  }
  return s;
}

inline geometry::Pose make_object_pose(int k) {
  std::mt19937 rng(static_cast<unsigned>(99 + k));
  return random_pose(rng);
}

template <class T>
bool bits_equal(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
inline bool bits_equal_pose(const geometry::Pose& a, const geometry::Pose& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}
template <class V>
bool bits_equal_vec(const std::vector<V>& a, const std::vector<V>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), sizeof(V) * a.size()) == 0);
}

inline void expect_sensor_equal(const SensorLayout& a, const SensorLayout& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_TRUE(bits_equal(a.pitch_row, b.pitch_row));
  EXPECT_TRUE(bits_equal(a.pitch_col, b.pitch_col));
  EXPECT_TRUE(bits_equal(a.foam_thickness, b.foam_thickness));
  EXPECT_TRUE(bits_equal(a.e_max, b.e_max));
  EXPECT_TRUE(bits_equal_vec(a.sensel_xy, b.sensel_xy));
  EXPECT_TRUE(bits_equal_vec(a.gain, b.gain));
  EXPECT_TRUE(bits_equal_vec(a.curve.compression, b.curve.compression));
  EXPECT_TRUE(bits_equal_vec(a.curve.signal, b.curve.signal));
  EXPECT_EQ(a.finger, b.finger);
  EXPECT_EQ(a.link, b.link);
  EXPECT_EQ(a.used_for_contact, b.used_for_contact);
}

// Bit-exact equality of two steps (returns false instead of reporting, for loops over many files).
inline bool steps_equal(const Step& a, const Step& b) {
  if (a.index != b.index || a.valid != b.valid || a.action != b.action) return false;
  if (!bits_equal_pose(a.T_world_eef, b.T_world_eef) || a.images.size() != b.images.size()) return false;
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    const TactileImage& x = a.images[i];
    const TactileImage& y = b.images[i];
    if (x.sensor_id != y.sensor_id || !bits_equal_vec(x.signals, y.signals) ||
        !bits_equal_pose(x.T_world_sensor, y.T_world_sensor) ||
        !bits_equal_vec(x.joint_angles, y.joint_angles))
      return false;
  }
  return bits_equal_vec(a.free_space.points, b.free_space.points) &&
         bits_equal_vec(a.free_space.ray_origins, b.free_space.ray_origins) &&
         bits_equal_vec(a.free_space.ray_ends, b.free_space.ray_ends);
}

// A fresh directory per test under the gtest temp dir, removed afterwards.
class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        std::filesystem::path(::testing::TempDir()) / ("hsession_" + std::string(info->test_suite_name()) +
                                                       "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // Writes a closed session with n steps; the sensors and steps it wrote are kept for comparison.
  std::string write_session(const std::string& name, int n, std::size_t free_points = 200) {
    const std::string path = file(name);
    sensors_ = make_layouts(3, 5, 4);
    steps_.clear();
    auto writer = SessionWriter::create(path, make_metadata(), sensors_, "mug", "assets/mug.obj", false);
    EXPECT_TRUE(writer.ok()) << (writer.ok() ? "" : writer.error().message);
    if (!writer.ok()) return path;
    for (int k = 0; k < n; ++k) {
      steps_.push_back(make_step(k, sensors_, free_points));
      Status s = (*writer)->append_step(steps_.back(), make_object_pose(k));
      EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    }
    Status c = (*writer)->close();
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
    return path;
  }

  std::filesystem::path dir_;
  std::vector<SensorLayout> sensors_;
  std::vector<Step> steps_;
};

// Runs SQL on a file with plain sqlite3 (the test's own crafting of bad files).
inline void raw_exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "") << " in: " << sql;
  sqlite3_free(err);
  sqlite3_close(db);
}

// Runs one statement with ?1 bound to a blob (for crafting malformed blobs).
inline void raw_exec_blob(const std::string& path, const std::string& sql,
                          const std::vector<unsigned char>& blob) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  sqlite3_exec(db, "PRAGMA ignore_check_constraints = ON", nullptr, nullptr, nullptr);
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_bind_blob(stmt, 1, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
  EXPECT_EQ(sqlite3_step(stmt), SQLITE_DONE) << sqlite3_errmsg(db) << " in: " << sql;
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

// 16 little-endian float64 (the pose blob layout).
inline std::vector<unsigned char> pose_blob(const std::array<double, 16>& m) {
  std::vector<unsigned char> out(128);
  std::memcpy(out.data(), m.data(), 128);  // the test platform is little-endian (x86-64, arm64)
  return out;
}

inline std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}
inline void write_bytes(const std::string& path, const std::vector<char>& bytes, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(n));
}

}  // namespace haptoscope::session::test
