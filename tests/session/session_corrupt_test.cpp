// Untrusted input: every damaged or foreign file gives an Error naming the file (and the step and
// field where relevant) or a valid session; never a crash, never garbage.

#include "tests/session/session_test_util.hpp"

namespace haptoscope::session::test {
namespace {

using CorruptFile = SessionTest;

::testing::AssertionResult fails_with(const Result<Session>& r, const std::string& path,
                                      std::initializer_list<std::string> parts) {
  if (r.ok()) return ::testing::AssertionFailure() << "read succeeded";
  const std::string& m = r.error().message;
  if (m.rfind(path, 0) != 0)
    return ::testing::AssertionFailure() << "message does not start with the file: " << m;
  for (const std::string& part : parts)
    if (m.find(part) == std::string::npos)
      return ::testing::AssertionFailure() << "message lacks \"" << part << "\": " << m;
  return ::testing::AssertionSuccess() << m;
}

// Checks that a read either failed or returned a prefix of the original steps, bit-exact.
void expect_error_or_prefix(const Result<Session>& r, const std::vector<Step>& original,
                            const std::string& what) {
  if (!r.ok()) {
    EXPECT_FALSE(r.error().message.empty()) << what;
    return;
  }
  ASSERT_LE(r->steps.size(), original.size()) << what;
  for (std::size_t k = 0; k < r->steps.size(); ++k)
    EXPECT_TRUE(steps_equal(r->steps[k], original[k])) << what;
}

const char* kDropTriggers =
    "DROP TRIGGER steps_append_only_u; DROP TRIGGER steps_append_only_d;"
    "DROP TRIGGER tactile_images_append_only_u; DROP TRIGGER tactile_images_append_only_d;"
    "DROP TRIGGER ground_truth_poses_append_only_u; DROP TRIGGER ground_truth_poses_append_only_d;"
    "DROP TRIGGER free_space_append_only_u; DROP TRIGGER free_space_append_only_d;";

TEST_F(CorruptFile, MissingFile) {
  const std::string path = file("nope.hsession");
  EXPECT_TRUE(fails_with(read_session(path), path, {"no such file"}));
  EXPECT_FALSE(read_session_summary(path).ok());
}

TEST_F(CorruptFile, EmptyFile) {
  const std::string path = file("empty.hsession");
  write_bytes(path, {}, 0);
  EXPECT_TRUE(fails_with(read_session(path), path, {"empty file (0 bytes)"}));
}

TEST_F(CorruptFile, NotAnSqliteFile) {
  const std::string path = file("text.hsession");
  const std::string text(4096, 'x');
  write_bytes(path, std::vector<char>(text.begin(), text.end()), text.size());
  EXPECT_TRUE(fails_with(read_session(path), path, {"not an SQLite file", "not a Haptoscope session"}));
  write_bytes(path, std::vector<char>(text.begin(), text.end()), 10);
  EXPECT_TRUE(fails_with(read_session(path), path, {"not an SQLite file"}));
}

TEST_F(CorruptFile, Directory) {
  EXPECT_TRUE(fails_with(read_session(dir_.string()), dir_.string(), {"not a regular file"}));
}

TEST_F(CorruptFile, ForeignSqliteDatabase) {
  const std::string path = file("foreign.db");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(db, "CREATE TABLE steps(x); INSERT INTO steps VALUES (1);", nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  EXPECT_TRUE(
      fails_with(read_session(path), path, {"not a Haptoscope session", "application_id 0x00000000"}));
  raw_exec(path, "PRAGMA application_id = 1234");
  EXPECT_TRUE(fails_with(read_session(path), path, {"not a Haptoscope session", "0x000004D2"}));
}

TEST_F(CorruptFile, NewerFormatVersion) {
  const std::string path = write_session("new.hsession", 1);
  raw_exec(path, "PRAGMA user_version = " + std::to_string(kFormatVersion + 1));
  EXPECT_TRUE(fails_with(read_session(path), path,
                         {"written by a newer Haptoscope (format " + std::to_string(kFormatVersion + 1) +
                          " > " + std::to_string(kFormatVersion) + ")"}));
  EXPECT_FALSE(read_session_summary(path).ok());
}

TEST_F(CorruptFile, FormatVersionZero) {
  const std::string path = write_session("zero.hsession", 1);
  raw_exec(path, "PRAGMA user_version = 0");
  EXPECT_TRUE(fails_with(read_session(path), path, {"format version 0"}));
}

TEST_F(CorruptFile, MissingTable) {
  const std::string path = write_session("mt.hsession", 1);
  raw_exec(path, "DROP TABLE annotations");
  EXPECT_TRUE(fails_with(read_session(path), path, {"missing table annotations"}));
}

TEST_F(CorruptFile, TableReplacedByView) {
  const std::string path = write_session("view.hsession", 1);
  raw_exec(path, "DROP TABLE results; CREATE VIEW results AS SELECT 1 AS method");
  EXPECT_TRUE(fails_with(read_session(path), path, {"missing table results"}));
}

TEST_F(CorruptFile, MissingColumn) {
  const std::string path = write_session("mc.hsession", 1);
  raw_exec(path,
           "DROP TRIGGER steps_append_only_u; DROP TRIGGER steps_append_only_d; "
           "ALTER TABLE steps DROP COLUMN action");
  EXPECT_TRUE(fails_with(read_session(path), path, {"missing column steps.action"}));
}

TEST_F(CorruptFile, NanPose) {
  const std::string path = write_session("nan.hsession", 4);
  raw_exec(path, kDropTriggers);
  std::array<double, 16> m = geometry::to_row_major(geometry::Pose::Identity());
  m[3] = std::nan("");
  raw_exec_blob(path, "UPDATE steps SET T_world_eef = ?1 WHERE step = 2", pose_blob(m));
  EXPECT_TRUE(fails_with(read_session(path), path, {"step 2, steps.T_world_eef", "not a rigid transform"}));
}

TEST_F(CorruptFile, NonRigidPose) {
  const std::string path = write_session("scale.hsession", 3);
  raw_exec(path, kDropTriggers);
  const geometry::Pose scaled(Eigen::Matrix4d(Eigen::Vector4d(2.0, 2.0, 2.0, 1.0).asDiagonal()));
  raw_exec_blob(path, "UPDATE ground_truth_poses SET T_world_object = ?1 WHERE step = 1",
                pose_blob(geometry::to_row_major(scaled)));
  EXPECT_TRUE(
      fails_with(read_session(path), path, {"step 1, ground_truth_poses.T_world_object", "not a rigid"}));
}

TEST_F(CorruptFile, WrongSizePoseBlob) {
  const std::string path = write_session("short.hsession", 3);
  raw_exec(path, kDropTriggers);
  raw_exec_blob(path, "UPDATE tactile_images SET T_world_sensor = ?1 WHERE step = 1",
                std::vector<unsigned char>(64, 0));
  EXPECT_TRUE(fails_with(read_session(path), path, {"step 1, tactile_images.T_world_sensor", "64 bytes"}));
}

TEST_F(CorruptFile, WrongSizeSignals) {
  const std::string path = file("run.hsession");
  const auto sensors = make_layouts(3, 27, 12);
  {
    auto writer = SessionWriter::create(path, make_metadata(), sensors, "mug", "m.obj", false);
    ASSERT_TRUE(writer.ok());
    for (int k = 0; k < 5; ++k)
      ASSERT_TRUE((*writer)->append_step(make_step(k, sensors), make_object_pose(k)).ok());
    ASSERT_TRUE((*writer)->close().ok());
  }
  raw_exec(path, kDropTriggers);
  const std::string sql = "UPDATE tactile_images SET signals = ?1 WHERE step = 3 AND sensor_id = 2";
  raw_exec_blob(path, sql, std::vector<unsigned char>(1280, 0));
  EXPECT_TRUE(fails_with(read_session(path), path,
                         {"step 3, tactile_images.signals (sensor 2): 320 values, expected 324 (27 x 12)"}));
  raw_exec_blob(path, sql, std::vector<unsigned char>(1282, 0));
  EXPECT_TRUE(fails_with(read_session(path), path,
                         {"step 3, tactile_images.signals (sensor 2)", "not a whole number"}));
  std::vector<unsigned char> nan_signals(1296, 0);
  const float nan = std::nanf("");
  std::memcpy(nan_signals.data() + 40, &nan, 4);
  raw_exec_blob(path, sql, nan_signals);
  EXPECT_TRUE(fails_with(read_session(path), path, {"step 3, tactile_images.signals (sensor 2)", "NaN"}));
}

TEST_F(CorruptFile, SignalsOfWrongType) {
  const std::string path = write_session("type.hsession", 2);
  raw_exec(
      path,
      std::string(kDropTriggers) +
          "ALTER TABLE tactile_images RENAME TO ti_old;"
          "CREATE TABLE tactile_images(step, slot, sensor_id, signals, T_world_sensor, joint_angles);"
          "INSERT INTO tactile_images SELECT step, slot, sensor_id, 'text', T_world_sensor, joint_angles "
          "FROM ti_old;");
  EXPECT_TRUE(fails_with(read_session(path), path, {"step 0, tactile_images.signals", "not a BLOB"}));
}

TEST_F(CorruptFile, UnknownSensorId) {
  const std::string path = write_session("sid.hsession", 3);
  raw_exec(
      path,
      std::string(kDropTriggers) +
          "PRAGMA foreign_keys=OFF; UPDATE tactile_images SET sensor_id = 9 WHERE step = 1 AND slot = 0");
  EXPECT_TRUE(
      fails_with(read_session(path), path, {"step 1, tactile_images.sensor_id", "unknown sensor id 9"}));
}

TEST_F(CorruptFile, ImageForMissingStep) {
  const std::string path = write_session("orphan.hsession", 2);
  raw_exec(path, std::string(kDropTriggers) + "UPDATE tactile_images SET step = 7 WHERE step = 1");
  EXPECT_TRUE(fails_with(read_session(path), path, {"tactile_images.step", "step 7, which is not in steps"}));
}

TEST_F(CorruptFile, StepGap) {
  const std::string path = write_session("gap.hsession", 4);
  raw_exec(path, std::string(kDropTriggers) +
                     "DELETE FROM tactile_images WHERE step = 2; DELETE FROM free_space WHERE step = 2;"
                     "DELETE FROM ground_truth_poses WHERE step = 2; DELETE FROM steps WHERE step = 2");
  EXPECT_TRUE(fails_with(read_session(path), path, {"steps.step", "found step 3 where step 2 was expected"}));
}

TEST_F(CorruptFile, GroundTruthCountMismatch) {
  const std::string path = write_session("gt.hsession", 4);
  raw_exec(path, std::string(kDropTriggers) + "DELETE FROM ground_truth_poses WHERE step = 3");
  EXPECT_TRUE(fails_with(read_session(path), path, {"ground_truth_poses", "3 poses for 4 steps"}));
  EXPECT_FALSE(read_session_summary(path).ok());
}

TEST_F(CorruptFile, FreeSpaceRowMissing) {
  const std::string path = write_session("fs.hsession", 3);
  raw_exec(path, std::string(kDropTriggers) + "DELETE FROM free_space WHERE step = 1");
  EXPECT_TRUE(fails_with(read_session(path), path, {"step 1, free_space", "row missing"}));
}

TEST_F(CorruptFile, FreeSpaceRayMismatch) {
  const std::string path = write_session("rays.hsession", 2);
  raw_exec(path, std::string(kDropTriggers) +
                     "UPDATE free_space SET ray_ends = substr(ray_ends, 13) WHERE step = 1");
  EXPECT_TRUE(fails_with(read_session(path), path, {"step 1, free_space.ray_ends", "6 ends, expected 7"}));
}

TEST_F(CorruptFile, OversizedSensorRejectedBeforeAllocation) {
  const std::string path = write_session("huge.hsession", 1);
  raw_exec(
      path,
      "DROP TRIGGER sensors_append_only_u; UPDATE sensors SET \"rows\" = 100000, cols = 100000 WHERE id = 0");
  EXPECT_TRUE(fails_with(read_session(path), path, {"sensors.rows/cols (sensor 0)", "100000 x 100000"}));
}

// Truncation of a closed file at 50 offsets: an error or a prefix of the steps, never garbage.
TEST_F(CorruptFile, TruncatedCopies) {
  const std::string path = write_session("trunc.hsession", 12, 1500);
  const std::vector<char> bytes = read_bytes(path);
  ASSERT_GT(bytes.size(), 4096u);
  const std::string copy = file("copy.hsession");
  int errors = 0;
  for (int i = 0; i < 50; ++i) {
    const std::size_t n =
        bytes.size() * static_cast<std::size_t>(i) / 50 + static_cast<std::size_t>(i * 7 % 97);
    write_bytes(copy, bytes, std::min(n, bytes.size() - 1));
    auto r = read_session(copy);
    expect_error_or_prefix(r, steps_, "truncated at " + std::to_string(n));
    errors += r.ok() ? 0 : 1;
    if (!r.ok()) {
      EXPECT_EQ(r.error().message.rfind(copy, 0), 0u) << r.error().message;
    }
  }
  EXPECT_GT(errors, 0);
}

// 200 single-byte flips (fixed seed): an error or a valid session, never a crash.
TEST_F(CorruptFile, ByteFlips) {
  const std::string path = write_session("flip.hsession", 6, 300);
  const std::vector<char> bytes = read_bytes(path);
  const std::string copy = file("copy.hsession");
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<std::size_t> pos(0, bytes.size() - 1);
  std::uniform_int_distribution<int> bit(0, 7);
  int ok = 0;
  for (int i = 0; i < 200; ++i) {
    std::vector<char> flipped = bytes;
    const std::size_t at = pos(rng);
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << bit(rng)));
    write_bytes(copy, flipped, flipped.size());
    auto r = read_session(copy);
    if (r.ok()) {
      ++ok;
      // Whatever is returned passed every check: structure is consistent with the sensors.
      EXPECT_LE(r->steps.size(), steps_.size()) << "flip at " << at;
      for (const Step& s : r->steps)
        for (const TactileImage& image : s.images) EXPECT_EQ(image.signals.size(), 20u) << "flip at " << at;
      EXPECT_EQ(r->ground_truth.T_world_object.size(), r->steps.size());
    } else {
      EXPECT_EQ(r.error().message.rfind(copy, 0), 0u) << r.error().message;
    }
  }
  EXPECT_GT(ok, 0);  // most flips land in blob payloads
}

// A crashed writer leaves its committed steps in the -wal: they must be read, and reading must
// not checkpoint (the files are left as found).
TEST_F(CorruptFile, LeftoverWalIsRead) {
  const std::string path = file("live.hsession");
  const auto sensors = make_layouts(2, 4, 4);
  auto writer = SessionWriter::create(path, make_metadata(), sensors, "mug", "m.obj", false);
  ASSERT_TRUE(writer.ok());
  std::vector<Step> steps;
  for (int k = 0; k < 3; ++k) {
    steps.push_back(make_step(k, sensors));
    ASSERT_TRUE((*writer)->append_step(steps.back(), make_object_pose(k)).ok());
  }
  ASSERT_TRUE(std::filesystem::exists(path + "-wal"));
  // Copy the file pair as a crash would leave it (the writer is still open: no checkpoint yet).
  const std::string crashed = file("crashed.hsession");
  std::filesystem::copy_file(path, crashed);
  std::filesystem::copy_file(path + "-wal", crashed + "-wal");
  const auto main_before = read_bytes(crashed);
  const auto wal_before = read_bytes(crashed + "-wal");

  // Also readable while the writer is live.
  auto live = read_session(path);
  ASSERT_TRUE(live.ok()) << live.error().message;
  EXPECT_EQ(live->steps.size(), 3u);

  auto r = read_session(crashed);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->steps.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(steps_equal(r->steps[k], steps[k]));
  EXPECT_EQ(read_bytes(crashed), main_before);
  EXPECT_EQ(read_bytes(crashed + "-wal"), wal_before);
  ASSERT_TRUE((*writer)->close().ok());
}

}  // namespace
}  // namespace haptoscope::session::test

namespace haptoscope::session::test {
namespace {

// A writer destroyed without close() leaves a WAL-mode file (SQLite checkpoints and removes the
// -wal on the last close): still a complete, readable session.
TEST_F(CorruptFile, WriterDestroyedWithoutClose) {
  const std::string path = file("noclose.hsession");
  const auto sensors = make_layouts(2, 4, 4);
  std::vector<Step> steps;
  {
    auto writer = SessionWriter::create(path, make_metadata(), sensors, "mug", "m.obj", false);
    ASSERT_TRUE(writer.ok());
    for (int k = 0; k < 3; ++k) {
      steps.push_back(make_step(k, sensors));
      ASSERT_TRUE((*writer)->append_step(steps.back(), make_object_pose(k)).ok());
    }
  }
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  auto r = read_session(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->steps.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(steps_equal(r->steps[k], steps[k]));
}

// The empty -wal a checkpoint can leave behind is ignored (immutable open of the main file).
TEST_F(CorruptFile, EmptyLeftoverWal) {
  const std::string path = write_session("emptywal.hsession", 2);
  write_bytes(path + "-wal", {}, 0);
  auto r = read_session(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->steps.size(), 2u);
}

// Garbage in a leftover -wal: SQLite ignores frames whose checksums fail, so the main file's
// committed content is read (or an Error); never a crash.
TEST_F(CorruptFile, GarbageLeftoverWal) {
  const std::string path = write_session("badwal.hsession", 2);
  std::vector<char> junk(8192);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>(i * 131 + 7);
  write_bytes(path + "-wal", junk, junk.size());
  auto r = read_session(path);
  if (r.ok()) {
    ASSERT_EQ(r->steps.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) EXPECT_TRUE(steps_equal(r->steps[k], steps_[k]));
  }
}

}  // namespace
}  // namespace haptoscope::session::test
