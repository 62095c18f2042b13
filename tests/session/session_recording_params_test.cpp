// Format 3's recording_params (sessions/FORMAT.md): the recorder-side settings round-trip bit-exact
// through the SQLite file (read_session and read_session_summary), an older file reads as it is with
// none, and bad names / values are refused naming the field, by the writer and by the reader.

#include <limits>

#include "tests/session/session_test_util.hpp"

namespace haptoscope::session::test {
namespace {

using RecordingParams = SessionTest;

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

std::string write_with(const std::string& path, const std::vector<RecordingParam>& params) {
  SessionMetadata meta = make_metadata();
  meta.recording_params = params;
  auto writer = SessionWriter::create(path, meta, make_layouts(1, 5, 4), "mug", "mug.obj", false);
  if (!writer) return writer.error().message;
  if (Status s = (*writer)->append_step(make_step(0, make_layouts(1, 5, 4)), make_object_pose(0)); !s)
    return s.error().message;
  if (Status s = (*writer)->close(); !s) return s.error().message;
  return "";
}

TEST_F(RecordingParams, RoundTripBitExactOrderedByName) {
  const std::string path = file("p.hsession");
  const double tiny = std::numeric_limits<double>::denorm_min();
  ASSERT_EQ(write_with(path, {{"edge_max_rise", 0.05}, {"a_2", -1.0 / 3.0}, {"z", tiny}}), "");
  auto s = read_session(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->format_version, 3);
  ASSERT_EQ(s->metadata.recording_params.size(), 3u);
  EXPECT_EQ(s->metadata.recording_params[0].name, "a_2");
  EXPECT_TRUE(bits_equal(s->metadata.recording_params[0].value, -1.0 / 3.0));
  EXPECT_EQ(s->metadata.recording_params[1].name, "edge_max_rise");
  EXPECT_TRUE(bits_equal(s->metadata.recording_params[1].value, 0.05));
  EXPECT_TRUE(bits_equal(s->metadata.recording_params[2].value, tiny));
  EXPECT_EQ(recording_param(s->metadata, "edge_max_rise"), 0.05);
  EXPECT_FALSE(recording_param(s->metadata, "edge_max").has_value());
  auto summary = read_session_summary(path);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  ASSERT_EQ(summary->metadata.recording_params.size(), 3u);
  EXPECT_EQ(summary->metadata.recording_params[1].name, "edge_max_rise");
}

TEST_F(RecordingParams, NoneWrittenNoneRead) {
  const std::string path = file("none.hsession");
  ASSERT_EQ(write_with(path, {}), "");
  auto s = read_session(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->format_version, 3);
  EXPECT_TRUE(s->metadata.recording_params.empty());
}

TEST_F(RecordingParams, AFormat2FileReadsAsItIsWithNone) {
  // What a file written before format 3 looks like: no recording_params table, user_version 2.
  const std::string path = file("old.hsession");
  ASSERT_EQ(write_with(path, {{"edge_max_rise", 0.05}}), "");
  raw_exec(path, "DROP TABLE recording_params; PRAGMA user_version = 2;");
  auto s = read_session(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->format_version, 2);
  EXPECT_TRUE(s->metadata.recording_params.empty());
  EXPECT_FALSE(recording_param(s->metadata, "edge_max_rise").has_value());
  // The committed fixtures (formats 1 and 2) read too, with none.
  auto fixture = read_session(std::string(HAPTOSCOPE_SOURCE_DIR) + "/sessions/hex_nut_ground_wuc.hsession");
  ASSERT_TRUE(fixture.ok()) << fixture.error().message;
  EXPECT_LT(fixture->format_version, 3);
  EXPECT_TRUE(fixture->metadata.recording_params.empty());
}

TEST_F(RecordingParams, AFormat3FileWithoutTheTableIsRefused) {
  const std::string path = file("cut.hsession");
  ASSERT_EQ(write_with(path, {}), "");
  raw_exec(path, "DROP TABLE recording_params");
  EXPECT_TRUE(fails_with(read_session(path), path, {"missing table recording_params"}));
}

TEST_F(RecordingParams, WriterRefusesBadNamesAndValuesNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    std::vector<RecordingParam> params;
    const char* field;
  } cases[] = {
      {{{"Edge", 0.1}}, "recording_params.name"},  {{{"", 0.1}}, "recording_params.name"},
      {{{"a b", 0.1}}, "recording_params.name"},   {{{std::string(65, 'a'), 0.1}}, "recording_params.name"},
      {{{"x", 1.0}, {"x", 2.0}}, "appears twice"}, {{{"x", nan}}, "recording_params.value (x)"},
      {{{"x", inf}}, "recording_params.value (x)"}};
  int k = 0;
  for (const auto& c : cases) {
    std::string name = "bad";
    name += std::to_string(k++);
    name += ".hsession";
    const std::string path = file(name);
    const std::string err = write_with(path, c.params);
    EXPECT_NE(err.find(c.field), std::string::npos) << err;
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(path)) << "refused before the file is created: " << err;
  }
  std::vector<RecordingParam> many;
  for (int i = 0; i < 65; ++i) {
    std::string name = "p";
    name += std::to_string(i);
    many.push_back({name, 0.0});
  }
  const std::string err = write_with(file("many.hsession"), many);
  EXPECT_NE(err.find("at most 64"), std::string::npos) << err;
}

TEST_F(RecordingParams, ReaderRefusesBadStoredRowsNamingTheField) {
  const std::string path = file("r.hsession");
  ASSERT_EQ(write_with(path, {{"edge_max_rise", 0.05}}), "");
  raw_exec(path, "INSERT INTO recording_params VALUES ('Bad Name', 1.0)");
  EXPECT_TRUE(fails_with(read_session(path), path, {"recording_params.name", "'Bad Name'"}));
  EXPECT_FALSE(read_session_summary(path).ok());
}

}  // namespace
}  // namespace haptoscope::session::test
