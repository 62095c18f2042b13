// Writer -> reader round trips, bit-exact, and the writer's refusals.

#include "tests/session/session_test_util.hpp"

namespace haptoscope::session::test {
namespace {

using RoundTrip = SessionTest;
using Writer = SessionTest;

TEST_F(RoundTrip, EveryFieldBitExact) {
  const std::string path = file("run.hsession");
  const std::vector<SensorLayout> sensors = make_layouts(6);
  const SessionMetadata meta = make_metadata();
  auto writer = SessionWriter::create(path, meta, sensors, "mug", "assets/objects/mug.obj", false);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  std::vector<Step> steps;
  for (int k = 0; k < 6; ++k) {
    steps.push_back(make_step(k, sensors, 500));
    if (k == 5) steps.back().free_space = {};  // an empty free space survives too
    const GroundTruthStep truth{make_object_pose(k), make_object_pose(k + 100)};  // true wrist != believed
    ASSERT_TRUE((*writer)->append_step(steps.back(), truth).ok());
  }
  Step empty;
  empty.index = 6;
  empty.action = "";
  steps.push_back(empty);
  ASSERT_TRUE((*writer)->append_step(steps[6], make_object_pose(6)).ok());  // true wrist = believed
  EXPECT_EQ((*writer)->steps_written(), 7u);
  ASSERT_TRUE((*writer)->close().ok());
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));

  auto read = read_session(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  const Session& s = *read;
  EXPECT_EQ(s.path, path);
  EXPECT_EQ(s.format_version, kFormatVersion);
  EXPECT_EQ(s.metadata.created_utc, meta.created_utc);
  EXPECT_EQ(s.metadata.tool_version, meta.tool_version);
  EXPECT_EQ(s.metadata.seed, meta.seed);
  EXPECT_EQ(s.metadata.preset, meta.preset);
  EXPECT_EQ(s.metadata.strategy, meta.strategy);
  EXPECT_EQ(s.metadata.object, meta.object);
  EXPECT_EQ(s.metadata.sensor_kind, meta.sensor_kind);
  EXPECT_EQ(s.metadata.movable, meta.movable);
  EXPECT_EQ(s.metadata.notes, meta.notes);
  ASSERT_EQ(s.sensors.size(), sensors.size());
  for (std::size_t i = 0; i < sensors.size(); ++i) expect_sensor_equal(s.sensors[i], sensors[i]);
  ASSERT_EQ(s.steps.size(), 7u);
  for (std::size_t k = 0; k < steps.size(); ++k)
    EXPECT_TRUE(steps_equal(s.steps[k], steps[k])) << "step " << k;
  ASSERT_TRUE(s.has_ground_truth);
  EXPECT_EQ(s.ground_truth.object, "mug");
  EXPECT_EQ(s.ground_truth.mesh_path, "assets/objects/mug.obj");
  ASSERT_EQ(s.ground_truth.T_world_object.size(), 7u);
  for (int k = 0; k < 7; ++k)
    EXPECT_TRUE(
        bits_equal_pose(s.ground_truth.T_world_object[static_cast<std::size_t>(k)], make_object_pose(k)));
  ASSERT_EQ(s.ground_truth.T_world_eef.size(), 7u);
  for (int k = 0; k < 6; ++k)
    EXPECT_TRUE(
        bits_equal_pose(s.ground_truth.T_world_eef[static_cast<std::size_t>(k)], make_object_pose(k + 100)));
  EXPECT_TRUE(bits_equal_pose(s.ground_truth.T_world_eef[6], steps[6].T_world_eef));
  // The true sensor pose moves the believed one by the wrist error.
  const TactileImage& image = s.steps[2].images[1];
  const geometry::Pose T_true = true_sensor_pose(s, 2, image);
  const geometry::Pose expected =
      make_object_pose(102) * s.steps[2].T_world_eef.inverse() * image.T_world_sensor;
  EXPECT_TRUE(T_true.isApprox(expected, 1e-12));
}

TEST_F(RoundTrip, WithoutGroundTruth) {
  const std::string path = file("hw.hsession");
  const auto sensors = make_layouts(2, 12, 6);
  auto writer = SessionWriter::create(path, make_metadata(), sensors, "", "", false);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  const Step step = make_step(0, sensors);
  EXPECT_FALSE((*writer)->append_step(step, make_object_pose(0)).ok());  // no GT object: refused
  ASSERT_TRUE((*writer)->append_step(step).ok());
  ASSERT_TRUE((*writer)->close().ok());
  auto read = read_session(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_FALSE(read->has_ground_truth);
  EXPECT_TRUE(read->ground_truth.T_world_object.empty());
  ASSERT_EQ(read->steps.size(), 1u);
  EXPECT_TRUE(steps_equal(read->steps[0], step));
}

TEST_F(RoundTrip, ZeroSteps) {
  const std::string path = write_session("zero.hsession", 0);
  auto read = read_session(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_TRUE(read->steps.empty());
  EXPECT_EQ(read->sensors.size(), 3u);
}

TEST_F(RoundTrip, Summary) {
  const std::string path = write_session("sum.hsession", 5);
  auto summary = read_session_summary(path);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary->steps, 5u);
  EXPECT_EQ(summary->valid_steps, 3u);  // steps 1 and 4 are invalid (k % 3 == 1)
  EXPECT_EQ(summary->sensors, 3u);
  EXPECT_TRUE(summary->has_ground_truth);
  EXPECT_EQ(summary->gt_object, "mug");
  EXPECT_EQ(summary->metadata.preset, "underwater");
}

TEST_F(RoundTrip, PathWithUriCharacters) {
  const std::string path = write_session("odd ?#%name.hsession", 2);
  auto read = read_session(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->steps.size(), 2u);
}

TEST_F(Writer, RefusesExistingFileWithoutOverwrite) {
  const std::string path = write_session("a.hsession", 2);
  const auto before = read_bytes(path);
  auto again = SessionWriter::create(path, make_metadata(), sensors_, "mug", "m.obj", false);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("already exists"), std::string::npos) << again.error().message;
  EXPECT_EQ(read_bytes(path), before);
  auto replaced = SessionWriter::create(path, make_metadata(), sensors_, "mug", "m.obj", true);
  ASSERT_TRUE(replaced.ok()) << replaced.error().message;
  ASSERT_TRUE((*replaced)->close().ok());
  auto read = read_session(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_TRUE(read->steps.empty());
}

TEST_F(Writer, RejectsOutOfOrderStepIndex) {
  const auto sensors = make_layouts(1, 4, 4);
  auto writer = SessionWriter::create(file("w.hsession"), make_metadata(), sensors, "o", "o.obj", false);
  ASSERT_TRUE(writer.ok());
  Status s = (*writer)->append_step(make_step(1, sensors), make_object_pose(0));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("expected step index 0"), std::string::npos) << s.error().message;
}

TEST_F(Writer, RejectsInvalidStepsBeforeWriting) {
  const auto sensors = make_layouts(2, 4, 4);
  const std::string path = file("w.hsession");
  auto writer = SessionWriter::create(path, make_metadata(), sensors, "o", "o.obj", false);
  ASSERT_TRUE(writer.ok());
  Step wrong_size = make_step(0, sensors);
  wrong_size.images[0].signals.pop_back();
  Status s = (*writer)->append_step(wrong_size, make_object_pose(0));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("15 values, expected 16 (4 x 4)"), std::string::npos) << s.error().message;
  Step unknown = make_step(0, sensors);
  unknown.images[0].sensor_id = 42;
  EXPECT_FALSE((*writer)->append_step(unknown, make_object_pose(0)).ok());
  Step nan_pose = make_step(0, sensors);
  nan_pose.T_world_eef.matrix()(0, 3) = std::nan("");
  EXPECT_FALSE((*writer)->append_step(nan_pose, make_object_pose(0)).ok());
  EXPECT_FALSE((*writer)->append_step(make_step(0, sensors), geometry::Pose(Eigen::Matrix4d::Zero())).ok());
  EXPECT_EQ((*writer)->steps_written(), 0u);
  ASSERT_TRUE((*writer)->append_step(make_step(0, sensors), make_object_pose(0)).ok());
  ASSERT_TRUE((*writer)->close().ok());
  EXPECT_FALSE((*writer)->close().ok());
  auto read = read_session(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->steps.size(), 1u);
}

TEST_F(Writer, RejectsInvalidSensors) {
  auto sensors = make_layouts(2, 4, 4);
  sensors[1].id = 0;
  auto dup = SessionWriter::create(file("d.hsession"), make_metadata(), sensors, "", "", false);
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.error().message.find("duplicate sensor id 0"), std::string::npos) << dup.error().message;
  EXPECT_FALSE(std::filesystem::exists(file("d.hsession")));
  sensors = make_layouts(1, 4, 4);
  sensors[0].gain.resize(3);
  EXPECT_FALSE(SessionWriter::create(file("g.hsession"), make_metadata(), sensors, "", "", false).ok());
  sensors = make_layouts(1, 100, 100);
  EXPECT_FALSE(SessionWriter::create(file("big.hsession"), make_metadata(), sensors, "", "", false).ok());
}

TEST_F(Writer, MeasurementTablesAreAppendOnly) {
  const std::string path = write_session("ao.hsession", 2);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  for (const char* sql :
       {"UPDATE steps SET valid = 0", "DELETE FROM tactile_images", "DELETE FROM free_space",
        "UPDATE ground_truth_poses SET step = 5", "DELETE FROM sensors", "UPDATE metadata SET seed = 1"}) {
    char* err = nullptr;
    EXPECT_NE(sqlite3_exec(db, sql, nullptr, nullptr, &err), SQLITE_OK) << sql;
    EXPECT_NE(std::string(err ? err : "").find("append-only"), std::string::npos) << sql;
    sqlite3_free(err);
  }
  // Derived data is not: results and annotations accept rows (later issues fill them).
  EXPECT_EQ(sqlite3_exec(db,
                         "INSERT INTO results VALUES ('icp', 'abc', '{}', 0, x'00', '2026-01-01T00:00:00Z');"
                         "INSERT INTO annotations(kind, step, sensor_id, payload, created_utc) "
                         "VALUES ('note', 0, 1, 'hi', '2026-01-01T00:00:00Z');",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  auto read = read_session(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  for (std::size_t k = 0; k < 2; ++k) EXPECT_TRUE(steps_equal(read->steps[k], steps_[k]));
}

}  // namespace
}  // namespace haptoscope::session::test
