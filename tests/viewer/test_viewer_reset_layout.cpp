// View > Reset layout (issue 5 §1) through the real OSMesa path, with the layout kept in a file as the
// GUI keeps imgui.ini (`haptoscope-render render --layout FILE.ini`: windows move and resize, the file is
// read at the start and written at the end). Scripted input drags the Timeline's title bar, resizes the
// 3-D Scene's window by its grip and closes the Parameters panel; the next run reads the changed layout
// back from the file (so the comparison below can fail); Reset layout then puts every window at its
// default rect, the one the fixed headless layout draws, opens the closed panel again, and the next run
// reads the default layout back from the file.

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

constexpr const char* kSize = "1280x800";

// The window places of a whole-window render (recipe "window" settings): name -> {x, y, w, h}.
std::map<std::string, std::array<double, 4>> windows_of(const nlohmann::json& recipe) {
  std::map<std::string, std::array<double, 4>> out;
  for (const auto& [name, w] : recipe["panel_settings"]["window"]["windows"].items()) {
    const auto& r = w["rect"];
    out[name] = {r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>()};
  }
  return out;
}

nlohmann::json render_window(const fs::path& scratch, const std::string& name, const fs::path& layout,
                             const nlohmann::json& script) {
  std::string args = session_args(scratch) + " --step 1 --size " + kSize;
  if (!layout.empty()) args += " --layout " + layout.string();
  if (!script.is_null()) {
    write_json(scratch / (name + ".script.json"), script);
    args += " --input " + (scratch / (name + ".script.json")).string();
  }
  auto r = render(args + " --out " + (scratch / (name + ".png")).string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return nlohmann::json::object();
  return read_json(scratch / (name + ".json"));
}

void expect_same_places(const std::map<std::string, std::array<double, 4>>& actual,
                        const std::map<std::string, std::array<double, 4>>& expected,
                        const std::string& what) {
  ASSERT_FALSE(expected.empty());
  for (const auto& [name, rect] : expected) {
    auto it = actual.find(name);
    ASSERT_NE(it, actual.end()) << what << ": window " << name << " is not drawn";
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(it->second[k], rect[k], 0.5) << what << ": window " << name << " [" << k << "]";
  }
}

TEST(ViewerResetLayout, ResetPutsMovedResizedAndClosedWindowsBackAndTheFileKeepsIt) {
  const fs::path scratch = scratch_dir();
  const fs::path layout = scratch / "imgui.ini";
  const auto defaults = windows_of(render_window(scratch, "default", "", nullptr));  // the fixed layout
  ASSERT_TRUE(defaults.count("timeline") && defaults.count("scene") && defaults.count("parameters"));

  // A fresh layout file starts at the default layout.
  expect_same_places(windows_of(render_window(scratch, "fresh", layout, nullptr)), defaults, "fresh file");

  const nlohmann::json change = {
      {{"frames", 2}}, {{"drag", "window.timeline.title"}, {"by", {120, 200}}, {"steps", 6}},
      {{"frames", 2}}, {{"drag", "window.scene.grip"}, {"by", {-150, -90}}, {"steps", 6}},
      {{"frames", 2}}, {{"click", "menu.view"}},
      {{"frames", 1}}, {{"click", "menu.view.panel.parameters"}},
      {{"frames", 2}}};
  const nlohmann::json changed = render_window(scratch, "changed", layout, change);
  const auto moved = windows_of(changed);
  ASSERT_TRUE(moved.count("timeline") && moved.count("scene")) << changed.dump(2);
  EXPECT_NEAR(moved.at("timeline")[0], defaults.at("timeline")[0] + 120, 2.0) << "the Timeline moved right";
  EXPECT_NEAR(moved.at("timeline")[1], defaults.at("timeline")[1] + 200, 2.0) << "and down";
  EXPECT_NEAR(moved.at("scene")[2], defaults.at("scene")[2] - 150, 2.0) << "the 3-D Scene's window narrower";
  EXPECT_NEAR(moved.at("scene")[3], defaults.at("scene")[3] - 90, 2.0) << "and lower";
  EXPECT_EQ(changed["panel_settings"]["window"]["open"]["parameters"], false) << "Parameters closed";

  // The changed layout persists: the next run reads it from the file.
  const auto reread = windows_of(render_window(scratch, "reread", layout, nullptr));
  EXPECT_NEAR(reread.at("timeline")[1], moved.at("timeline")[1], 0.5);
  EXPECT_NEAR(reread.at("scene")[2], moved.at("scene")[2], 0.5);

  // Close Parameters again, then View > Reset layout.
  const nlohmann::json reset = {
      {{"frames", 2}}, {{"click", "menu.view"}}, {{"frames", 1}}, {{"click", "menu.view.panel.parameters"}},
      {{"frames", 2}}, {{"click", "menu.view"}}, {{"frames", 1}}, {{"click", "menu.view.reset_layout"}},
      {{"frames", 2}}};
  const nlohmann::json after = render_window(scratch, "reset", layout, reset);
  expect_same_places(windows_of(after), defaults, "after Reset layout");
  for (const auto& [name, open] : after["panel_settings"]["window"]["open"].items())
    EXPECT_EQ(open, true) << "Reset layout opens " << name << " again";

  // And the default layout is what the file keeps.
  expect_same_places(windows_of(render_window(scratch, "after_reset", layout, nullptr)), defaults,
                     "the run after Reset layout");
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
