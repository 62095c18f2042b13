// What fuzzing the annotation JSON and tables found (tests/fuzz/annotation_*_fuzzer.cpp), each kept
// as a regression: a deeply nested JSON file overflowed the stack (now an error at its line and
// column); an import that leaves poses without an object named no line; a note that is not UTF-8
// (from a file, or typed) crashed the export (now refused, naming the table, the row and the field).

#include "core/annotation/annotation_json.hpp"
#include "core/annotation/utf8.hpp"
#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

SessionShape small_shape() {
  SessionShape s;
  s.steps = 6;
  for (int id = 0; id < 4; ++id) s.sensels[id] = 24;
  s.image_sensors.assign(6, {0, 1, 2, 3});
  return s;
}

TEST(AnnotationFuzzFindings, DeeplyNestedJsonIsAnErrorAtItsLineAndColumn) {
  const std::string deep =
      "{\"format\": \"haptoscope.annotations.v1\",\n \"labels\": " + std::string(1000000, '[') +
      std::string(1000000, ']') + "}";
  auto parsed = parse_annotations_json(deep, "deep.json");
  ASSERT_FALSE(parsed.ok());
  // The root object is level 1; the first '[' (level 2) is at line 2, column 12, so level 33 at 43.
  EXPECT_EQ(parsed.error().message.rfind("deep.json:2:43: nested more than 32 levels deep", 0), 0u)
      << parsed.error().message;
  // 32 levels still parse (and fail on their content, not their depth).
  const std::string ok_depth =
      "{\"format\": \"haptoscope.annotations.v1\", \"labels\": " + std::string(31, '[') +
      std::string(31, ']') + "}";
  auto shallow = parse_annotations_json(ok_depth, "ok.json");
  ASSERT_FALSE(shallow.ok());
  EXPECT_EQ(shallow.error().message.find("nested"), std::string::npos) << shallow.error().message;
  EXPECT_FALSE(edit_from_json(std::string(100000, '[') + std::string(100000, ']')).ok());
}

TEST(AnnotationFuzzFindings, PosesWithoutAnObjectNameTheLineOfTheGroundTruth) {
  const std::string text =
      "{\"format\": \"haptoscope.annotations.v1\",\n"
      " \"ground_truth\": {\"poses\": [{\"step\": 0, \"T_world_object\": [1,0,0,0, 0,1,0,0, 0,0,1,0, "
      "0,0,0,1]}]}}\n";
  auto imported = import_annotations(default_annotations(), text, "gt.json", small_shape(), false);
  ASSERT_FALSE(imported.ok());
  // At the ground_truth member (the object it lacks has no position of its own).
  EXPECT_EQ(
      imported.error().message,
      "gt.json:2:18: annotations.ground_truth.object: missing: poses are annotated, so the object must be "
      "too");
}

TEST(AnnotationFuzzFindings, Utf8IsCheckedByteByByte) {
  EXPECT_FALSE(invalid_utf8_at("plain ascii").has_value());
  EXPECT_FALSE(
      invalid_utf8_at("\xE2\x9C\x93 \xF0\x9F\x98\x80 \xC3\xA9").has_value());  // check mark, emoji, e-acute
  EXPECT_EQ(invalid_utf8_at("ab\xFF"), 2u);                                    // never a UTF-8 byte
  EXPECT_EQ(invalid_utf8_at("a\xC3"), 1u);                                     // truncated
  EXPECT_EQ(invalid_utf8_at("\xC0\xAF"), 0u);                                  // overlong '/'
  EXPECT_EQ(invalid_utf8_at("x\xED\xA0\x80"), 1u);                             // a surrogate
  EXPECT_EQ(invalid_utf8_at("\xF4\x90\x80\x80"), 0u);                          // above U+10FFFF
  EXPECT_EQ(invalid_utf8_at("\xE2\x28\xA1"), 0u);                              // bad continuation
}

TEST(AnnotationFuzzFindings, ANoteThatIsNotUtf8IsRefusedWhenReadAndWhenTyped) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  ASSERT_EQ(raw_exec(path, "INSERT INTO annotation_notes VALUES (4, CAST(x'fffe41' AS TEXT))"), "");
  auto read = read_annotations(path);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().message.rfind(path, 0), 0u) << read.error().message;
  EXPECT_NE(read.error().message.find("annotation_notes, step 4: text: not valid UTF-8 (byte 0)"),
            std::string::npos)
      << read.error().message;
  EXPECT_TRUE(session::read_session(path).ok()) << "the measurements stay readable";

  const std::string clean = write_session(dir.file("t.hsession"));
  auto store = open_store(clean);
  ASSERT_NE(store, nullptr);
  Status typed = store->apply(set_note(2, std::string("caf\xE9")));  // Latin-1, not UTF-8
  ASSERT_FALSE(typed.ok());
  EXPECT_NE(typed.error().message.find("text: not valid UTF-8 (byte 3)"), std::string::npos)
      << typed.error().message;
  EXPECT_FALSE(store->can_undo()) << "nothing was written";
  // Every exported state is JSON again (no exception): the one written before stays exportable.
  EXPECT_FALSE(annotations_to_json(store->annotations()).empty());
}

}  // namespace
}  // namespace haptoscope::annotation::test
