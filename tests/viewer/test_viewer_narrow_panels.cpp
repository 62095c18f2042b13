// Panels in narrow and wide windows through the real OSMesa path: what was drawn is read back from the
// figure recipe beside the PNG (the panels record it: pixels in the image).
//  - Tactile Images: the colour bar's tick labels never overlap and stay inside the bar, and a wide bar
//    gets more ticks than a narrow one (widgets/colour_bar_labels.hpp);
//  - 3-D Scene: the free-space opacity slider's text fits its frame and the frame fits the panel
//    (widgets/slider_fit.hpp);
//  - Tactile Images: every pad of the step is drawn inside the panel (names wider than their pads wrap
//    the pads onto more rows instead of pushing the last ones out).

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

nlohmann::json render_panel(const fs::path& scratch, const std::string& panel, const std::string& size,
                            const nlohmann::json& script = nullptr) {
  const std::string name = panel + "_" + size;
  std::string input;
  if (!script.is_null()) {
    write_json(scratch / (name + ".script.json"), script);
    input = " --input " + (scratch / (name + ".script.json")).string();
  }
  auto r = render(session_args(scratch) + " --step 2 --panel " + panel + " --size " + size + input +
                  " --out " + (scratch / (name + ".png")).string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return nlohmann::json::object();
  return read_json(scratch / (name + ".json"))["panel_settings"][panel];
}

TEST(ViewerNarrowPanels, ColourBarLabelsNeverOverlapAtAnyPanelWidth) {
  const fs::path scratch = scratch_dir();
  std::map<int, std::size_t> labels_at;
  for (int width : {200, 320, 640, 1600}) {
    const nlohmann::json tactile = render_panel(scratch, "tactile", std::to_string(width) + "x420");
    ASSERT_TRUE(tactile.contains("colour_bar")) << tactile.dump();
    const auto& bar = tactile["colour_bar"];
    const double bar_width = bar["width"].get<double>();
    EXPECT_GT(bar_width, width - 40) << "the bar spans the panel";
    const auto& labels = bar["labels"];
    ASSERT_GE(labels.size(), 2u) << width << ": " << bar.dump();
    labels_at[width] = labels.size();
    EXPECT_EQ(labels.front()["text"], "0");
    EXPECT_EQ(labels.back()["text"], "4 mm");  // the foam is 4 mm thick
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const double x0 = labels[i]["x"][0].get<double>(), x1 = labels[i]["x"][1].get<double>();
      EXPECT_GE(x0, 0.0) << width << ": " << labels[i].dump();
      EXPECT_LE(x1, bar_width) << width << ": " << labels[i].dump();
      EXPECT_LT(x0, x1);
      if (i > 0) {  // ascending and apart (a font-size gap)
        EXPECT_LT(labels[i - 1]["x"][1].get<double>(), x0) << width << ": " << bar.dump();
      }
    }
  }
  EXPECT_GT(labels_at[1600], labels_at[320]) << "a wide bar has finer ticks";
  fs::remove_all(scratch);
}

TEST(ViewerNarrowPanels, EveryPadOfTheStepIsInsideTheTactilePanel) {
  const fs::path scratch = scratch_dir();
  for (int width : {320, 640, 1600}) {
    const nlohmann::json tactile = render_panel(scratch, "tactile", std::to_string(width) + "x600");
    const auto& pads = tactile["pads"];
    ASSERT_EQ(pads.size(), 6u) << "the ground preset's six pads";
    for (const auto& p : pads) {
      const double right = p["origin"][0].get<double>() + p["cols"].get<double>() * p["cell"].get<double>();
      EXPECT_LE(right, width) << width << ": pad " << p.dump() << " reaches past the panel";
    }
  }
  fs::remove_all(scratch);
}

TEST(ViewerNarrowPanels, FreeSpaceOpacitySliderTextFitsItsFrameAndTheFrameThePanel) {
  const fs::path scratch = scratch_dir();
  const nlohmann::json show_free_space = {
      {{"frames", 2}}, {{"click", "scene.layer.free_space"}}, {{"frames", 2}}};
  for (int width : {120, 160, 300, 900}) {
    const nlohmann::json scene =
        render_panel(scratch, "scene", std::to_string(width) + "x400", show_free_space);
    ASSERT_TRUE(scene.contains("opacity_slider")) << width << ": " << scene.dump();
    const auto& s = scene["opacity_slider"];
    const double x0 = s["rect"][0].get<double>(), x1 = s["rect"][2].get<double>();
    EXPECT_LE(s["text_width"].get<double>() + 2 * s["frame_padding"].get<double>(), x1 - x0 + 0.5)
        << width << ": the slider's text is clipped: " << s.dump();
    EXPECT_LE(x1, s["content_right"].get<double>() + 0.5) << width << ": past the panel: " << s.dump();
    EXPECT_GE(x0, 0.0);
  }
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
