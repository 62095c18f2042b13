// Which results a run no longer matches after edits (the viewer's "results stale" banner): validity
// changes only where a label changes the recorder's verdict, masks per pad, ground truth per step.

#include "core/annotation/annotation_staleness.hpp"
#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

class AnnotationStaleness : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = session::read_session(write_session(dir_.file("s.hsession")));
    ASSERT_TRUE(s.ok()) << s.error().message;
    session_ = std::move(*s);
  }
  TempDir dir_;
  session::Session session_;
};

TEST_F(AnnotationStaleness, NothingChangedIsNotStale) {
  const Annotations a = default_annotations();
  Annotations b = a;
  b.notes[2] = "a note";
  b.bookmarks[3] = "here";
  b.image_labels[{0, 0}] = "edge";
  b.step_labels[1] = "slip";  // a label without an effect on validity
  const Staleness s = staleness(session_, a, b);
  EXPECT_FALSE(s.any());
  EXPECT_EQ(s.summary(session_), "");
}

TEST_F(AnnotationStaleness, ValidityMasksAndGroundTruthAreNamed) {
  // The fixture's recorder marked steps 1 and 4 invalid (k % 3 == 1).
  ASSERT_FALSE(session_.steps[1].valid);
  ASSERT_FALSE(session_.steps[4].valid);
  const Annotations run = default_annotations();
  Annotations now = run;
  now.step_labels[1] = "invalid";  // already invalid: no change
  now.step_labels[2] = "invalid";
  now.step_labels[3] = "invalid";
  now.step_labels[4] = "valid";  // recorded invalid: counts again
  now.sensel_masks[1] = {0, 3};
  now.ground_truth_object = "cup";
  const geometry::Pose T = geometry::pose_from_xyz_rpy(0.01, 0, 0, 0, 0, 0.2);
  for (int k = 3; k < 6; ++k) now.ground_truth_poses[k] = T;
  const Staleness s = staleness(session_, run, now);
  EXPECT_EQ(s.validity_steps, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(s.mask_sensors, (std::vector<int>{1}));
  EXPECT_EQ(s.ground_truth_steps, (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(s.ground_truth_object);
  EXPECT_EQ(s.summary(session_), "step validity (steps 2-4), masks (" + session_.sensors[1].name +
                                     "), ground truth (object; steps 3-5)");
  // Back to the run's annotations: current again; a pose moved by 1e-9 m is a change.
  EXPECT_FALSE(staleness(session_, run, run).any());
  Annotations moved = now;
  moved.ground_truth_poses[4].translation().x() += 1e-9;
  const Staleness m = staleness(session_, now, moved);
  EXPECT_EQ(m.ground_truth_steps, (std::vector<int>{4}));
  EXPECT_FALSE(m.ground_truth_object);
  EXPECT_EQ(m.summary(session_), "ground truth (step 4)");
}

TEST_F(AnnotationStaleness, AnEmptyMaskEqualsNoMask) {
  Annotations a = default_annotations(), b = a;
  b.sensel_masks[2] = {};
  EXPECT_FALSE(staleness(session_, a, b).any());
  b.sensel_masks[2] = {5};
  EXPECT_EQ(staleness(session_, a, b).mask_sensors, (std::vector<int>{2}));
}

}  // namespace
}  // namespace haptoscope::annotation::test
