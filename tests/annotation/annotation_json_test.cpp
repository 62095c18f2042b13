// Imported JSON with errors: the message names the source, the line:column and the field's path.

#include "core/annotation/annotation_json.hpp"
#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

// The error importing `text` into a fresh 6-step session.
std::string import_error(const std::string& text) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto store = open_store(path);
  auto r = import_annotations(store->annotations(), text, "labels.json", store->shape(), false);
  EXPECT_FALSE(r.ok());
  return r.ok() ? std::string() : r.error().message;
}

TEST(AnnotationJson, LineColumnOfAByteOffset) {
  const std::string t = "ab\ncd\n\nx";
  EXPECT_EQ(line_column(t, 0), "1:1");
  EXPECT_EQ(line_column(t, 1), "1:2");
  EXPECT_EQ(line_column(t, 3), "2:1");
  EXPECT_EQ(line_column(t, 7), "4:1");
}

TEST(AnnotationJson, SyntaxErrorNamesLineAndColumn) {
  const std::string text =
      "{\n"
      "  \"format\": \"haptoscope.annotations.v1\",\n"
      "  \"step_labels\": [{\"step\": 1 \"label\": \"slip\"}]\n"  // missing comma after the 1 (column 28)
      "}\n";
  const std::string e = import_error(text);
  // nlohmann reports the byte where it gave up: inside line 3, after the number (column >= 29).
  EXPECT_EQ(e.rfind("labels.json:3:", 0), 0u) << e;
  EXPECT_NE(e.find(": not valid JSON (parse error"), std::string::npos) << e;
  EXPECT_GE(std::stoi(e.substr(std::string("labels.json:3:").size())), 29) << e;
}

TEST(AnnotationJson, NumberTooLargeForADoubleNamesItsLineAndColumn) {
  // nlohmann throws out_of_range.406 (no byte position) for this literal, not a parse_error.
  const std::string text =
      "{\n"
      "  \"format\": \"haptoscope.annotations.v1\",\n"
      "  \"notes\": [{\"step\": 1e999, \"text\": \"x\"}]\n"
      "}\n";
  const std::string e = import_error(text);
  EXPECT_EQ(e.rfind("labels.json:3:22: not valid JSON (", 0), 0u) << e;
  EXPECT_NE(e.find("1e999"), std::string::npos) << e;
}

TEST(AnnotationJson, SemanticErrorNamesThePathAndItsLine) {
  const std::string text =
      "{\n"
      "  \"format\": \"haptoscope.annotations.v1\",\n"
      "  \"step_labels\": [\n"
      "    {\"step\": 0, \"label\": \"slip\"},\n"
      "    {\"step\": 1, \"label\": \"invalid\"},\n"
      "    {\"step\": 2, \"label\": \"valid\"},\n"
      "    {\"step\": 3,\n"
      "     \"label\": \"wobbly\"}\n"  // line 8, the value starts at column 15
      "  ]\n"
      "}\n";
  const std::string e = import_error(text);
  EXPECT_EQ(
      e,
      "labels.json:8:15: annotations.step_labels[3].label: \"wobbly\" is not a step label of this session "
      "(add it to the label set first)");
}

TEST(AnnotationJson, TypeAndRangeErrorsNameTheField) {
  const std::string wrong_type =
      "{\"format\": \"haptoscope.annotations.v1\",\n"
      " \"bookmarks\": [{\"step\": \"two\", \"name\": \"x\"}]}\n";
  EXPECT_EQ(import_error(wrong_type), "labels.json:2:25: annotations.bookmarks[0].step: expected an integer");

  const std::string out_of_range =
      "{\"format\": \"haptoscope.annotations.v1\",\n"
      " \"image_labels\": [\n"
      "  {\"step\": 0, \"sensor_id\": 0, \"label\": \"edge\"},\n"
      "  {\"step\": 0, \"sensor_id\": 9, \"label\": \"edge\"}]}\n";
  EXPECT_EQ(import_error(out_of_range),
            "labels.json:4:28: annotations.image_labels[1].sensor_id: no such sensor");

  const std::string unknown =
      "{\"format\": \"haptoscope.annotations.v1\", \"notes\": [{\"step\": -1, \"txt\": \"x\"}]}";
  EXPECT_EQ(import_error(unknown), "labels.json:1:71: annotations.notes[0].txt: unknown member");

  const std::string missing_mask_value =
      "{\"format\": \"haptoscope.annotations.v1\",\n\"sensel_masks\": [{\"sensor_id\": 1, \"masked\": [3, "
      "99]}]}";
  EXPECT_EQ(import_error(missing_mask_value),
            "labels.json:2:45: annotations.sensel_masks[0].masked: sensel 99 outside 0 ... 23");

  const std::string bad_pose =
      "{\"format\": \"haptoscope.annotations.v1\", \"ground_truth\": {\"object\": \"mug\", \"poses\": [\n"
      "  {\"step\": 0, \"T_world_object\": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]}}";
  EXPECT_EQ(import_error(bad_pose),
            "labels.json:2:33: annotations.ground_truth.poses[0].T_world_object: not a rigid transform "
            "(orthonormal rotation, last row 0 0 0 1)");

  EXPECT_EQ(
      import_error("{\"format\": \"something.else\"}"),
      "labels.json:1:12: annotations.format: expected \"haptoscope.annotations.v1\", got \"something.else\"");
}

}  // namespace
}  // namespace haptoscope::annotation::test
