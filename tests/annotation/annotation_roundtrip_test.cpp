// Every annotation kind survives closing and reopening the file and a JSON export/import; format 1
// sessions open (read-only: no annotations, file untouched; editable: upgraded on the first write).

#include "core/annotation/annotation_json.hpp"
#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

TEST(AnnotationRoundTrip, EveryKindSurvivesReopening) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  Annotations expected;
  {
    auto store = open_store(path);
    ASSERT_TRUE(store);
    ASSERT_FALSE(store->read_only()) << store->read_only_reason();
    for (Edit e : every_kind_edits(6)) expect_ok(store->apply(std::move(e)));
    expected = store->annotations();
  }
  // What the edits should have produced, written out by hand.
  EXPECT_EQ(expected.ground_truth_object, "cup");
  EXPECT_EQ(expected.ground_truth_poses.size(), 5u);  // step 1 propagated to 2 ... 5
  EXPECT_EQ(expected.step_labels.at(2), "invalid");
  EXPECT_EQ(expected.step_labels.at(3), "occluded");
  EXPECT_EQ(expected.image_labels.at({0, 1}), "blurry");
  EXPECT_EQ(expected.sensel_masks.at(2), (std::vector<int>{0, 5, 23}));
  EXPECT_EQ(expected.notes.at(-1), "session note \xE2\x9C\x93");
  EXPECT_EQ(expected.bookmarks.at(1), "first touch");
  EXPECT_EQ(expected.labels.size(), 9u);  // 7 built-in + 2 custom
  EXPECT_FALSE(expected.labels.at({LabelKind::step, "occluded"}).builtin);

  auto reread = read_annotations(path);
  ASSERT_TRUE(reread.ok()) << reread.error().message;
  EXPECT_TRUE(same_annotations(*reread, expected));
  // The measurements are untouched and still readable.
  auto s = session::read_session(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->steps.size(), 6u);
  EXPECT_TRUE(session::test::bits_equal_vec(s->steps[3].images[0].signals,
                                            session::test::make_step(3, s->sensors, 20).images[0].signals));
}

TEST(AnnotationRoundTrip, JsonExportImportIsLossless) {
  TempDir dir;
  const std::string a = write_session(dir.file("a.hsession"));
  const std::string b = write_session(dir.file("b.hsession"));
  auto sa = open_store(a);
  for (Edit e : every_kind_edits(6)) expect_ok(sa->apply(std::move(e)));
  const std::string json = annotations_to_json(sa->annotations());

  auto sb = open_store(b);
  auto imported = import_annotations(sb->annotations(), json, "a.json", sb->shape(), false);
  ASSERT_TRUE(imported.ok()) << imported.error().message;
  expect_ok(sb->apply(diff(sb->annotations(), *imported, "import")));
  EXPECT_TRUE(same_annotations(sb->annotations(), sa->annotations()));
  EXPECT_EQ(annotations_to_json(sb->annotations()), json);  // doubles printed round-trip exactly
}

TEST(AnnotationRoundTrip, ImportReplaceRemovesWhatTheFileDoesNotList) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  for (Edit e : every_kind_edits(6)) expect_ok(store->apply(std::move(e)));
  const std::string json =
      R"({"format": "haptoscope.annotations.v1", "step_labels": [{"step": 0, "label": "slip"}]})";
  auto replaced = import_annotations(store->annotations(), json, "r.json", store->shape(), true);
  ASSERT_TRUE(replaced.ok()) << replaced.error().message;
  EXPECT_EQ(replaced->step_labels, (std::map<int, std::string>{{0, "slip"}}));
  EXPECT_TRUE(replaced->notes.empty());
  EXPECT_TRUE(replaced->sensel_masks.empty());
  EXPECT_FALSE(replaced->ground_truth_object.has_value());
  EXPECT_EQ(replaced->labels.size(), 9u);  // the label set stays
}

TEST(AnnotationFormat1, ReadOnlyOpenShowsNoAnnotationsAndLeavesTheFileAlone) {
  TempDir dir;
  const std::string path = copy_format1_session(dir.file("old.hsession"));
  const std::string before = file_bytes(path);
  auto s = session::read_session(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->format_version, 1);
  auto a = read_annotations(path);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_TRUE(same_annotations(*a, default_annotations()));
  EXPECT_EQ(file_bytes(path), before);
}

TEST(AnnotationFormat1, FirstWriteCreatesTheTablesAndKeepsTheMeasurements) {
  TempDir dir;
  const std::string path = copy_format1_session(dir.file("old.hsession"));
  auto before = session::read_session(path);
  ASSERT_TRUE(before.ok());
  {
    auto store = open_store(path);
    ASSERT_TRUE(store);
    EXPECT_TRUE(same_annotations(store->annotations(), default_annotations()));
    expect_ok(store->apply(set_step_label(4, std::string("invalid"))));
  }
  auto after = session::read_session(path);
  ASSERT_TRUE(after.ok()) << after.error().message;
  EXPECT_EQ(after->format_version, 2);
  ASSERT_EQ(after->steps.size(), before->steps.size());
  for (std::size_t k = 0; k < after->steps.size(); ++k) {
    EXPECT_EQ(after->steps[k].valid, before->steps[k].valid);  // the recorded verdict is never rewritten
    ASSERT_EQ(after->steps[k].images.size(), before->steps[k].images.size());
    for (std::size_t i = 0; i < after->steps[k].images.size(); ++i)
      EXPECT_TRUE(session::test::bits_equal_vec(after->steps[k].images[i].signals,
                                                before->steps[k].images[i].signals));
  }
  auto a = read_annotations(path);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->step_labels.at(4), "invalid");
  // The measurement tables keep their 14 append-only triggers.
  EXPECT_EQ(
      raw_int(path, "SELECT count(*) FROM sqlite_schema WHERE type = 'trigger' AND sql LIKE '%append-only%'"),
      14);
}

TEST(AnnotationEdits, ProblemsAreRefusedBeforeAnythingIsWritten) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  const auto refused = [&](Edit e, const std::string& expected) {
    Status s = store->apply(std::move(e));
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find(expected), std::string::npos) << s.error().message;
  };
  refused(set_step_label(9, std::string("invalid")),
          "annotation_step_labels, step 9: step: the session has steps 0 to 5");
  refused(set_step_label(1, std::string("wobbly")),
          "annotation_step_labels, step 1: label: \"wobbly\" is not a step label");
  refused(set_image_label(0, 7, std::string("edge")),
          "annotation_image_labels, step 0, sensor 7: sensor_id: no such sensor");
  refused(set_image_label(4, 0, std::string("edge")),
          "sensor_id: the step has no Tactile Image of this sensor");
  refused(set_sensel_mask(1, {24}), "annotation_sensel_masks, sensor 1: masked: sensel 24 outside 0 ... 23");
  refused(remove_label(LabelKind::step, "slip"), "built-in step label \"slip\" cannot be removed");
  refused(set_ground_truth(std::nullopt, 0, geometry::Pose::Identity(), false, 6),
          "annotation_ground_truth_object: object: missing");
  expect_ok(store->apply(define_label(LabelKind::step, "wobbly", "")));
  expect_ok(store->apply(set_step_label(1, std::string("wobbly"))));
  refused(remove_label(LabelKind::step, "wobbly"), "annotation_step_labels, step 1: label: \"wobbly\"");
  EXPECT_EQ(store->history().size(), 2u);  // only the two edits that went through
}

}  // namespace
}  // namespace haptoscope::annotation::test
