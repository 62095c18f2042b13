// File > Open session through the real headless path with scripted input (issue 5 §1, §4): Ctrl+O and
// the File menu open the viewer's own file dialog in the session's folder, its listing shows the
// *.hsession files; choosing a corrupt one shows the error (Log, stderr) and the viewer keeps running
// with the previous session and its results (a hypothesis row can still be selected afterwards);
// choosing a good one opens it.

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

struct ScriptedRender {
  CommandRun run;
  nlohmann::json recipe;
};

ScriptedRender render_window(const fs::path& scratch, const nlohmann::json& script, const std::string& out) {
  write_json(scratch / (out + ".script.json"), script);
  ScriptedRender r;
  r.run =
      render(session_args(scratch) + " --step 1 --size 1600x1000 --input " +
             (scratch / (out + ".script.json")).string() + " --out " + (scratch / (out + ".png")).string());
  if (r.run.exit_code == 0) r.recipe = read_json(scratch / (out + ".json"));
  return r;
}

void write_corrupt_session(const fs::path& p) {
  std::ofstream out(p, std::ios::binary);
  out << "SQLite format 3";  // the header's start, then garbage: not a session
  for (int i = 0; i < 4000; ++i) out << static_cast<char>((i * 37) % 251);
}

TEST(ViewerOpenDialog, ACorruptSessionShowsAnErrorAndTheViewerKeepsItsSession) {
  const fs::path scratch = scratch_dir();
  write_corrupt_session(scratch / "corrupt.hsession");
  const ScriptedRender r = render_window(scratch,
                                         {{{"frames", 2}},
                                          {{"key", "O"}, {"ctrl", true}},
                                          {{"frames", 2}},
                                          {{"click", "file_browser.entry.corrupt.hsession"}},
                                          {{"frames", 1}},
                                          {{"click", "file_browser.open"}},
                                          {{"frames", 2}},
                                          {{"click", "file_browser.cancel"}},
                                          {{"frames", 2}},
                                          {{"click", "hypotheses.row.1"}},
                                          {{"frames", 2}}},
                                         "corrupt");
  ASSERT_EQ(r.run.exit_code, 0) << "the viewer keeps running: " << r.run.output;
  EXPECT_NE(r.run.output.find("cannot open session"), std::string::npos) << r.run.output;
  EXPECT_NE(r.run.output.find((scratch / "corrupt.hsession").string()), std::string::npos)
      << "the error names the file: " << r.run.output;
  // The previous session is still open with its results: a row of its hypotheses was selected.
  ASSERT_TRUE(r.recipe["selected_hypothesis"].is_number_integer()) << r.recipe.dump(2);
  EXPECT_NE(r.recipe["selected_hypothesis"], -1) << r.recipe.dump(2);
  EXPECT_EQ(r.recipe["step"], 1) << "opening a session would have reset the step";
  EXPECT_EQ(r.recipe["session"], (scratch / "box.hsession").string());
  fs::remove_all(scratch);
}

TEST(ViewerOpenDialog, TheFileMenuListsSessionsAndOpensTheChosenOne) {
  const fs::path scratch = scratch_dir();
  fs::create_directories(scratch / "other");
  fs::copy_file(scratch / "box.hsession", scratch / "other" / "second.hsession");
  std::ofstream(scratch / "other" / "notes.txt") << "not a session";
  // The listing filters *.hsession: clicking notes.txt names no item (the script fails).
  write_json(scratch / "filtered.script.json", nlohmann::json{{{"frames", 2}},
                                                              {{"click", "menu.file"}},
                                                              {{"frames", 2}},
                                                              {{"click", "menu.file.open_session"}},
                                                              {{"frames", 2}},
                                                              {{"click", "file_browser.entry.other"}},
                                                              {{"frames", 2}},
                                                              {{"click", "file_browser.entry.notes.txt"}}});
  auto filtered =
      render(session_args(scratch) + " --step 1 --input " + (scratch / "filtered.script.json").string() +
             " --out " + (scratch / "filtered.png").string());
  EXPECT_NE(filtered.exit_code, 0);
  EXPECT_NE(filtered.output.find("file_browser.entry.notes.txt"), std::string::npos) << filtered.output;

  const ScriptedRender r = render_window(scratch,
                                         {{{"frames", 2}},
                                          {{"click", "menu.file"}},
                                          {{"frames", 2}},
                                          {{"click", "menu.file.open_session"}},
                                          {{"frames", 2}},
                                          {{"click", "file_browser.entry.other"}},
                                          {{"frames", 2}},
                                          {{"click", "file_browser.entry.second.hsession"}},
                                          {{"frames", 1}},
                                          {{"click", "file_browser.open"}},
                                          {{"frames", 3}}},
                                         "second");
  ASSERT_EQ(r.run.exit_code, 0) << r.run.output;
  EXPECT_EQ(r.run.output.find("cannot open session"), std::string::npos) << r.run.output;
  EXPECT_EQ(r.recipe["step"], 0) << "a newly opened session starts at step 0";
  EXPECT_EQ(r.recipe["session"], (scratch / "other" / "second.hsession").string())
      << "the recipe names what is shown";
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
