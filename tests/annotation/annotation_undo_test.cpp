// Undo/redo over every annotation edit: the stacks, one undo step per edit (also for edits touching
// many rows), a new edit dropping the redo stack, and the history surviving reopening.

#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

TEST(AnnotationUndo, StacksUndoAndRedoEveryKindInOrder) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  ASSERT_TRUE(store);
  const std::vector<Edit> edits = every_kind_edits(6);
  std::vector<Annotations> states = {store->annotations()};  // states[i]: after i edits
  for (const Edit& e : edits) {
    expect_ok(store->apply(e));
    states.push_back(store->annotations());
  }
  EXPECT_FALSE(store->can_redo());
  // Undo all, checking each intermediate state against the one recorded on the way in.
  for (std::size_t i = edits.size(); i > 0; --i) {
    EXPECT_EQ(store->undo_description(), edits[i - 1].description);
    expect_ok(store->undo());
    EXPECT_TRUE(same_annotations(store->annotations(), states[i - 1])) << "after undoing edit " << i;
  }
  EXPECT_FALSE(store->can_undo());
  EXPECT_FALSE(store->undo().ok());  // "nothing to undo"
  // Redo all.
  for (std::size_t i = 1; i <= edits.size(); ++i) {
    expect_ok(store->redo());
    EXPECT_TRUE(same_annotations(store->annotations(), states[i])) << "after redoing edit " << i;
  }
  EXPECT_FALSE(store->redo().ok());
}

TEST(AnnotationUndo, PropagatedGroundTruthIsOneUndoStep) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  const geometry::Pose T = geometry::pose_from_xyz_rpy(0.1, 0, 0, 0, 0, 0.5);
  expect_ok(store->apply(accept_hypothesis(2, 1, "mug", T, true, 6)));
  EXPECT_EQ(store->annotations().ground_truth_poses.size(), 4u);  // steps 2, 3, 4, 5
  EXPECT_TRUE(store->annotations().ground_truth_poses.at(5).matrix() == T.matrix());
  expect_ok(store->undo());
  EXPECT_TRUE(store->annotations().ground_truth_poses.empty());
  EXPECT_FALSE(store->annotations().ground_truth_object.has_value());
}

TEST(AnnotationUndo, ANewEditDropsTheRedoStack) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  expect_ok(store->apply(set_step_label(0, std::string("slip"))));
  expect_ok(store->apply(set_step_label(1, std::string("slip"))));
  expect_ok(store->undo());
  ASSERT_TRUE(store->can_redo());
  expect_ok(store->apply(set_step_label(2, std::string("slip"))));
  EXPECT_FALSE(store->can_redo());
  EXPECT_EQ(store->annotations().step_labels, (std::map<int, std::string>{{0, "slip"}, {2, "slip"}}));
  EXPECT_EQ(raw_int(path, "SELECT count(*) FROM annotation_history"), 2);
}

TEST(AnnotationUndo, EditsThatChangeNothingAreNotRecorded) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  expect_ok(store->apply(set_step_label(0, std::string("slip"))));
  expect_ok(store->apply(set_step_label(0, std::string("slip"))));
  expect_ok(store->apply(set_note(3, std::nullopt)));
  EXPECT_EQ(store->history().size(), 1u);
}

TEST(AnnotationUndo, TheHistoryIsPersistedAcrossReopening) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  {
    auto store = open_store(path);
    expect_ok(store->apply(set_bookmark(1, std::string("a"))));
    expect_ok(store->apply(set_bookmark(2, std::string("b"))));
    expect_ok(store->undo());
  }
  auto store = open_store(path);
  ASSERT_EQ(store->history().size(), 2u);
  EXPECT_TRUE(store->history()[1].undone);
  EXPECT_EQ(store->annotations().bookmarks, (std::map<int, std::string>{{1, "a"}}));
  expect_ok(store->redo());
  EXPECT_EQ(store->annotations().bookmarks, (std::map<int, std::string>{{1, "a"}, {2, "b"}}));
  expect_ok(store->undo());
  expect_ok(store->undo());
  EXPECT_TRUE(store->annotations().bookmarks.empty());
}

TEST(AnnotationUndo, AHistoryThatNoLongerMatchesIsRefused) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  {
    auto store = open_store(path);
    expect_ok(store->apply(set_bookmark(1, std::string("a"))));
  }
  // Someone rewrote the row behind Haptoscope's back.
  ASSERT_EQ(raw_exec(path, "UPDATE annotation_bookmarks SET name = 'z' WHERE step = 1"), "");
  auto store = open_store(path);
  Status s = store->undo();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("annotation_history, seq 1: the annotations no longer match this edit"),
            std::string::npos)
      << s.error().message;
  EXPECT_EQ(store->annotations().bookmarks.at(1), "z");  // nothing changed
}

}  // namespace
}  // namespace haptoscope::annotation::test

namespace haptoscope::annotation::test {
namespace {

TEST(AnnotationUndo, GroundTruthObjectAndPoseSeparately) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  expect_ok(store->apply(set_ground_truth_object(std::string("cup"))));
  expect_ok(store->apply(
      set_ground_truth(std::nullopt, 2, geometry::pose_from_xyz_rpy(0, 0, 0.1, 0, 0, 0), false, 6)));
  EXPECT_FALSE(store->apply(set_ground_truth_object(std::nullopt)).ok());  // a pose still needs it
  expect_ok(store->apply(clear_ground_truth_pose(2)));
  expect_ok(store->apply(set_ground_truth_object(std::nullopt)));
  EXPECT_FALSE(store->annotations().ground_truth_object.has_value());
  expect_ok(store->undo());
  expect_ok(store->undo());
  EXPECT_EQ(store->annotations().ground_truth_object, "cup");
  EXPECT_EQ(store->annotations().ground_truth_poses.size(), 1u);
}

}  // namespace
}  // namespace haptoscope::annotation::test
