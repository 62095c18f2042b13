// Corrupt annotation rows: a clear error naming the table, the row and the field, while the
// measurements stay readable.

#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

void expect_annotation_error(const std::string& path, const std::string& expected) {
  auto a = read_annotations(path);
  ASSERT_FALSE(a.ok()) << "expected: " << expected;
  EXPECT_NE(a.error().message.find(expected), std::string::npos) << a.error().message;
  EXPECT_EQ(a.error().message.rfind(path, 0), 0u) << "the message names the file: " << a.error().message;
  auto s = session::read_session(path);
  EXPECT_TRUE(s.ok()) << "measurements must stay readable: " << s.error().message;
}

class AnnotationCorrupt : public ::testing::Test {
 protected:
  void SetUp() override { path_ = write_session(dir_.file("s.hsession")); }
  TempDir dir_;
  std::string path_;
};

TEST_F(AnnotationCorrupt, StepOutsideTheSession) {
  ASSERT_EQ(raw_exec(path_, "INSERT INTO annotation_step_labels VALUES (999, 'invalid')"), "");
  expect_annotation_error(path_, "annotation_step_labels, step 999: step: the session has steps 0 to 5");
}

TEST_F(AnnotationCorrupt, WrongTypeInATableWithoutStrictTyping) {
  ASSERT_EQ(raw_exec(path_,
                     "DROP TABLE annotation_bookmarks; CREATE TABLE annotation_bookmarks(step, name);"
                     "INSERT INTO annotation_bookmarks VALUES (2, 42)"),
            "");
  expect_annotation_error(path_, "annotation_bookmarks, step 2: name: expected TEXT, got INTEGER");
}

TEST_F(AnnotationCorrupt, MaskBlobWithAByteThatIsNotZeroOrOne) {
  ASSERT_EQ(raw_exec(path_, "INSERT INTO annotation_sensel_masks VALUES (1, x'000102')"), "");
  expect_annotation_error(path_, "annotation_sensel_masks, sensor 1: masked: byte 2 is not 0 or 1");
}

TEST_F(AnnotationCorrupt, PoseBlobOfTheWrongSize) {
  ASSERT_EQ(raw_exec(path_,
                     "INSERT INTO annotation_ground_truth_object VALUES (1, 'mug');"
                     "INSERT INTO annotation_ground_truth_poses VALUES (0, x'00112233')"),
            "");
  expect_annotation_error(path_,
                          "annotation_ground_truth_poses, step 0: T_world_object: 4 bytes, expected 128");
}

TEST_F(AnnotationCorrupt, UnknownLabelKindAndUnknownLabel) {
  ASSERT_EQ(raw_exec(path_, "INSERT INTO annotation_step_labels VALUES (1, 'nonsense')"), "");
  expect_annotation_error(path_, "annotation_step_labels, step 1: label: \"nonsense\" is not a step label");
  ASSERT_EQ(raw_exec(path_,
                     "PRAGMA ignore_check_constraints = 1; DELETE FROM annotation_step_labels;"
                     "INSERT INTO annotation_labels VALUES ('tool', 'x', 0, '')"),
            "");
  expect_annotation_error(path_,
                          "annotation_labels, row 8: kind: expected \"step\" or \"image\", got \"tool\"");
}

TEST_F(AnnotationCorrupt, HistoryOutOfOrder) {
  ASSERT_EQ(raw_exec(path_,
                     "INSERT INTO annotation_history VALUES (1, 'a', '{}', 1, 'x');"
                     "INSERT INTO annotation_history VALUES (2, 'b', '{}', 0, 'x')"),
            "");
  expect_annotation_error(path_, "annotation_history, seq 2: undone: an applied edit after an undone one");
}

TEST_F(AnnotationCorrupt, AnEditorRefusesToOpenACorruptLayer) {
  ASSERT_EQ(raw_exec(path_, "INSERT INTO annotation_step_labels VALUES (999, 'invalid')"), "");
  auto store = AnnotationStore::open_file(path_);
  ASSERT_FALSE(store.ok());
  EXPECT_NE(store.error().message.find("annotation_step_labels, step 999"), std::string::npos);
  EXPECT_FALSE(fs::exists(path_ + "-annotating"));
}

}  // namespace
}  // namespace haptoscope::annotation::test
