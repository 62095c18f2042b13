// Edges in the viewer through the real OSMesa path (issue 6, viewer): a session whose step 0 has one
// pad pressed on its columns 3..5 only (a straight step edge along the rows) and every other pad
// untouched. With "edges" toggled on (scripted click), the Tactile Images panel draws magenta edge
// pixels, and they lie on the first pressed column (the analytic edge: Canny's edge sensels are moved
// to the contact side), along the pad; toggled off (the default) there is none. The 3-D Scene's
// cumulative-edge layer likewise shows magenta edge points and red (unexplored) end points only when on.

#include <algorithm>
#include <type_traits>

#include "core/sensor/sensor_model.hpp"
#include "core/session/session_store.hpp"
#include "tests/viewer/viewer_test_support.hpp"
#include "widgets/colormap.hpp"

namespace haptoscope::viewer_test {
namespace {

constexpr int kFirstPressedColumn = 3;
constexpr double kPressedShare = 0.8;  // e / e_max of the pressed sensels

// A copy of the shared session with step 0 replaced by the synthetic step edge; returns the pressed
// pad's id.
int write_edge_session(const fs::path& from, const fs::path& to) {
  auto read = session::read_session(from.string());
  EXPECT_TRUE(read) << read.error().message;
  if (!read) return -1;
  session::Session s = std::move(*read);
  auto writer = session::SessionWriter::create(to.string(), s.metadata, s.sensors, s.ground_truth.object,
                                               s.ground_truth.mesh_path, true);
  EXPECT_TRUE(writer) << writer.error().message;
  if (!writer) return -1;
  int pressed = -1;
  for (std::size_t k = 0; k < s.steps.size(); ++k) {
    session::Step step = s.steps[k];
    if (k == 0) {
      for (auto& image : step.images) {
        const sensor::SensorLayout* layout = nullptr;
        for (const auto& l : s.sensors)
          if (l.id == image.sensor_id) layout = &l;
        const bool press = pressed < 0 && layout && layout->used_for_contact;
        if (press) pressed = image.sensor_id;
        for (int j = 0; j < static_cast<int>(image.signals.size()); ++j) {
          const bool on = press && j % layout->cols >= kFirstPressedColumn;
          const double gain = layout && j < static_cast<int>(layout->gain.size()) ? layout->gain[j] : 1.0;
          image.signals[j] = on ? static_cast<float>(kPressedShare * layout->e_max * gain) : 0.0f;
        }
      }
    }
    const session::GroundTruthStep truth{s.ground_truth.T_world_object[k], s.ground_truth.T_world_eef[k]};
    EXPECT_TRUE((*writer)->append_step(step, truth));
  }
  EXPECT_TRUE((*writer)->close());
  return pressed;
}

struct PixelBox {
  int count = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  double sum_x = 0;
  void add(int x, int y) {
    ++count;
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
    sum_x += x;
  }
};

template <class Pred>
PixelBox find_pixels(const cv::Mat& bgr, Pred pred) {
  PixelBox box;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      bool hit = false;
      if constexpr (std::is_invocable_v<Pred, int, int, int, int>)
        hit = pred(p[2], p[1], p[0], y);
      else
        hit = pred(p[2], p[1], p[0]);
      if (hit) box.add(x, y);
    }
  return box;
}

bool magenta(int r, int g, int b) { return r > 140 && b > 140 && g < 110; }  // the edge colours
bool red(int r, int g, int b) { return r > 230 && g < 45 && b < 45; }        // an unexplored end point

// In the 3-D Scene the selected hypothesis's mesh is hidden first (both renders): where recognition
// places the box depends on the method's results, and it can cover the edge points.
CommandRun render_edges(const fs::path& scratch, const std::string& panel, bool toggle,
                        const std::string& out) {
  nlohmann::json script = nlohmann::json::array({{{"frames", 2}}});
  if (panel == "scene") script.push_back({{"click", "scene.layer.hypothesis"}});
  if (toggle) script.push_back({{"click", panel + ".edges"}});
  script.push_back({{"frames", 2}});
  std::string input;
  if (script.size() > 2) {
    write_json(scratch / (out + ".script.json"), script);
    input = " --input " + (scratch / (out + ".script.json")).string();
  }
  return render((scratch / "edge.hsession").string() + " --db " + (data_dir() / "objects.hdb").string() +
                " --step 0 --panel " + panel + " --size 900x700" + input + " --out " +
                (scratch / (out + ".png")).string());
}

TEST(ViewerEdges, TactileImagesShowTheStepEdgeOnlyWhenToggledOn) {
  const fs::path scratch = scratch_dir();
  ASSERT_GE(write_edge_session(scratch / "box.hsession", scratch / "edge.hsession"), 0);
  auto off = render_edges(scratch, "tactile", false, "off");
  ASSERT_EQ(off.exit_code, 0) << off.output;
  auto on = render_edges(scratch, "tactile", true, "on");
  ASSERT_EQ(on.exit_code, 0) << on.output;
  const cv::Mat img_off = read_png(scratch / "off.png"), img_on = read_png(scratch / "on.png");
  ASSERT_FALSE(img_off.empty());
  ASSERT_FALSE(img_on.empty());
  EXPECT_EQ(find_pixels(img_off, magenta).count, 0) << "edges are off by default";

  const PixelBox edge = find_pixels(img_on, magenta);
  ASSERT_GT(edge.count, 50) << "edge pixels over the pressed pad";
  // The pressed sensels (viridis at the pressed share): columns 3..5 of the pad, 3 sensels wide.
  const widgets::Rgb lit = widgets::viridis(kPressedShare);
  // Only the rows the pad occupies: the colour bar above it also shows that colour.
  const int pad_top = edge.y0, pad_bottom = edge.y1;
  const PixelBox pressed = find_pixels(img_off, [&](int r, int g, int b, int y) {
    return y >= pad_top && y <= pad_bottom && std::abs(r - lit[0]) <= 3 && std::abs(g - lit[1]) <= 3 &&
           std::abs(b - lit[2]) <= 3;
  });
  ASSERT_GT(pressed.count, 100);
  const double cell = (pressed.x1 - pressed.x0 + 1) / 3.0;
  const double expected_x = pressed.x0 + 0.5 * cell;  // the centre of the first pressed column
  EXPECT_NEAR(edge.sum_x / edge.count, expected_x, 0.35 * cell)
      << "edge pixels centred on column " << kFirstPressedColumn << " (cell " << cell << " px)";
  EXPECT_LE(edge.x1 - edge.x0, 1.5 * cell) << "one column wide";
  EXPECT_GE(edge.y1 - edge.y0, 12 * cell * 0.75) << "along the pad's 12 rows";
  fs::remove_all(scratch);
}

TEST(ViewerEdges, TheSceneShowsCumulativeEdgesOnlyWhenToggledOn) {
  const fs::path scratch = scratch_dir();
  ASSERT_GE(write_edge_session(scratch / "box.hsession", scratch / "edge.hsession"), 0);
  auto off = render_edges(scratch, "scene", false, "off");
  ASSERT_EQ(off.exit_code, 0) << off.output;
  auto on = render_edges(scratch, "scene", true, "on");
  ASSERT_EQ(on.exit_code, 0) << on.output;
  const cv::Mat img_off = read_png(scratch / "off.png"), img_on = read_png(scratch / "on.png");
  EXPECT_EQ(find_pixels(img_off, magenta).count, 0);
  EXPECT_EQ(find_pixels(img_off, red).count, 0);
  EXPECT_GT(find_pixels(img_on, magenta).count, 20) << "the cumulative edge's points";
  EXPECT_GT(find_pixels(img_on, red).count, 5) << "its end points, not explored yet";
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
