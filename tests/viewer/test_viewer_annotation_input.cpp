// Annotating outside the Annotations panel, through the real OSMesa path (haptoscope-render with
// scripted input): dragging the 3-D Scene's ground-truth gizmo moves the object by the dragged amount
// (the test projects with the recipe's camera itself) and one undo restores it; clicking a sensel in
// Tactile Images with "mask sensels" on stores the mask, the pad's menu labels the image; bookmark
// markers sit under the Timeline slider's grab at their step and a click jumps there; Ctrl+Z and the
// Edit menu undo with the Annotations panel closed; the menu bar names what is stale until Re-run.

#include <Eigen/Geometry>
#include <cmath>

#include "core/session/session_store.hpp"
#include "tests/viewer/viewer_test_support.hpp"

// Causes of the failures that kept three of these disabled (issue 7): the menu bar drew its stale
// indicator twice (two Re-run buttons with one ID: the click did nothing); the bookmark test took the
// speed slider's grab for part of the step slider's; scripted drags lost up to a pixel per step (ImGui
// floors the pointer), the z ring's noted point lay within reach of the y ring, and the ring check
// read a reference into a temporary JSON document.

namespace haptoscope::viewer_test {
namespace {

nlohmann::json annotations_of(const fs::path& session) {
  auto r = run_command(std::string(HAPTOSCOPE_EXE) + " annotate " + session.string() + " --list --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output, nullptr, false);
}

CommandRun annotate(const fs::path& session, const std::string& args) {
  return run_command(std::string(HAPTOSCOPE_EXE) + " annotate " + session.string() + " " + args);
}

CommandRun render_script(const fs::path& scratch, const std::string& panel, int step, const std::string& size,
                         const nlohmann::json& script, const std::string& out) {
  write_json(scratch / (out + ".script.json"), script);
  return render(session_args(scratch) + " --step " + std::to_string(step) + " --panel " + panel + " --size " +
                size + " --input " + (scratch / (out + ".script.json")).string() + " --out " +
                (scratch / (out + ".png")).string());
}

bool near_rgb(const cv::Vec3b& bgr, int r, int g, int b, int tol) {
  return std::abs(bgr[2] - r) <= tol && std::abs(bgr[1] - g) <= tol && std::abs(bgr[0] - b) <= tol;
}

int count_colour(const cv::Mat& bgr, int r, int g, int b, int tol = 12) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) n += near_rgb(bgr.at<cv::Vec3b>(y, x), r, g, b, tol);
  return n;
}

Eigen::Matrix4d matrix_of(const nlohmann::json& row_major) {
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = row_major[static_cast<std::size_t>(i)].get<double>();
  return m;
}

// The test's own pinhole model of a VTK camera (perspective, vertical view angle) in a view rect.
struct Camera {
  Eigen::Vector3d eye, forward, right, up;
  double f = 1, cx = 0, cy = 0;
  explicit Camera(const nlohmann::json& scene) {
    const auto& c = scene["camera"];
    const auto& r = scene["view_rect"];
    auto vec = [](const nlohmann::json& v) { return Eigen::Vector3d(v[0], v[1], v[2]); };
    eye = vec(c["position"]);
    forward = (vec(c["focal_point"]) - eye).normalized();
    right = forward.cross(vec(c["view_up"])).normalized();
    up = right.cross(forward);
    f = 0.5 * r[3].get<double>() / std::tan(0.5 * c["view_angle"].get<double>() * M_PI / 180.0);
    cx = r[0].get<double>() + 0.5 * r[2].get<double>();
    cy = r[1].get<double>() + 0.5 * r[3].get<double>();
  }
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = p - eye;
    const double z = v.dot(forward);
    return {cx + f * v.dot(right) / z, cy - f * v.dot(up) / z};
  }
};

TEST(ViewerAnnotationInput, DraggingTheGizmoMovesTheGroundTruthByTheDraggedAmountAndOneUndoRestoresIt) {
  const fs::path scratch = scratch_dir();
  auto session = session::read_session((scratch / "box.hsession").string());
  ASSERT_TRUE(session.ok()) << session.error().message;
  ASSERT_TRUE(session->has_ground_truth);
  const Eigen::Matrix4d recorded = session->ground_truth.T_world_object[1].matrix();
  const Eigen::Vector3d O = recorded.block<3, 1>(0, 3);

  // 1: the gizmo on, nothing dragged: the camera the scene uses (in the recipe).
  auto look = render_script(scratch, "scene", 1, "800x600",
                            {{{"frames", 2}}, {{"click", "scene.gizmo"}}, {{"frames", 2}}}, "look");
  ASSERT_EQ(look.exit_code, 0) << look.output;
  const Camera camera(read_json(scratch / "look.json")["panel_settings"]["scene"]);
  const Eigen::Vector2d o = camera.project(O);
  const Eigen::Vector2d along_x = camera.project(O + Eigen::Vector3d(0.01, 0, 0)) - o;  // pixels per cm
  ASSERT_GT(along_x.norm(), 5.0) << "the x axis is seen end-on";
  EXPECT_TRUE(annotations_of(scratch / "box.hsession")["ground_truth"]["poses"].empty());

  // 2: drag the x arrow's tip ~40 px along the axis's screen direction, by whole pixels (ImGui floors
  // the pointer): the origin follows the drag's component along the axis's image.
  const Eigen::Vector2d axis_dir = along_x.normalized();
  const Eigen::Vector2d pointer = (40.0 * axis_dir).array().round().matrix();
  const Eigen::Vector2d drag = pointer.dot(axis_dir) * axis_dir;
  auto moved =
      render_script(scratch, "scene", 1, "800x600",
                    {{{"frames", 2}},
                     {{"click", "scene.gizmo"}},
                     {{"frames", 2}},
                     {{"drag", "scene.gizmo.translate.x"}, {"by", {pointer.x(), pointer.y()}}, {"steps", 5}},
                     {{"frames", 2}}},
                    "moved");
  ASSERT_EQ(moved.exit_code, 0) << moved.output;
  const nlohmann::json after = annotations_of(scratch / "box.hsession");
  const auto& poses = after["ground_truth"]["poses"];
  ASSERT_EQ(poses.size(), 3u) << "step 1 and, propagated (static object), steps 2 and 3: " << after.dump(2);
  EXPECT_EQ(poses[0]["step"], 1);
  EXPECT_EQ(after["ground_truth"]["object"], "box");
  const Eigen::Matrix4d T = matrix_of(poses[0]["T_world_object"]);
  // Reference by bisection: the x shift that moves the origin's image 40 px.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((camera.project(O + Eigen::Vector3d(mid, 0, 0)) - o).norm() < drag.norm() ? lo : hi) = mid;
  }
  const double expected_dx = 0.5 * (lo + hi);
  EXPECT_NEAR(T(0, 3) - recorded(0, 3), expected_dx, 1e-3 * expected_dx);
  EXPECT_NEAR(T(1, 3), recorded(1, 3), 1e-9) << "only x moves";
  EXPECT_NEAR(T(2, 3), recorded(2, 3), 1e-9) << "only x moves";
  EXPECT_TRUE((T.block<3, 3>(0, 0).isApprox(recorded.block<3, 3>(0, 0), 1e-12))) << "no rotation";
  // Seen through the same camera the object followed the pointer: its origin moved by the drag.
  EXPECT_NEAR((camera.project(T.block<3, 1>(0, 3)) - o - drag).norm(), 0.0, 0.5);
  auto history = annotate(scratch / "box.hsession", "--history");
  EXPECT_NE(history.output.find("move the ground truth +"), std::string::npos) << history.output;

  // 3: one Ctrl+Z (the gizmo's drag was one edit) restores the recorded pose.
  auto undone = render_script(scratch, "scene", 1, "800x600",
                              {{{"frames", 2}}, {{"key", "Z"}, {"ctrl", true}}}, "undo");
  ASSERT_EQ(undone.exit_code, 0) << undone.output;
  EXPECT_TRUE(annotations_of(scratch / "box.hsession")["ground_truth"]["poses"].empty());

  // 4: a drag on the z ring turns the object about z only; translation unchanged.
  auto turned = render_script(scratch, "scene", 1, "800x600",
                              {{{"frames", 2}},
                               {{"click", "scene.gizmo"}},
                               {{"frames", 2}},
                               {{"drag", "scene.gizmo.rotate.z"}, {"by", {0, 30}}, {"steps", 6}},
                               {{"frames", 2}}},
                              "turned");
  ASSERT_EQ(turned.exit_code, 0) << turned.output;
  const nlohmann::json turned_poses = annotations_of(
      scratch / "box.hsession")["ground_truth"]["poses"];  // a copy: the parsed document is a temporary
  ASSERT_EQ(turned_poses.size(), 3u);
  const Eigen::Matrix4d R = matrix_of(turned_poses[0]["T_world_object"]);
  EXPECT_TRUE((R.block<3, 1>(0, 3).isApprox(recorded.block<3, 1>(0, 3), 1e-12))) << "turns about its origin";
  const Eigen::AngleAxisd delta(
      Eigen::Matrix3d(R.block<3, 3>(0, 0) * recorded.block<3, 3>(0, 0).transpose()));
  EXPECT_GT(delta.angle(), 5.0 * M_PI / 180.0);
  EXPECT_NEAR(std::abs(delta.axis().z()), 1.0, 1e-9) << "about world z";
  const cv::Mat image = read_png(scratch / "turned.png");
  ASSERT_FALSE(image.empty());
  EXPECT_GT(count_colour(image, 255, 230, 120, 20), 30) << "the object's points drawn over the scene";
  fs::remove_all(scratch);
}

TEST(ViewerAnnotationInput, ClickingASenselInMaskingModeStoresTheMaskAndThePadMenuLabelsTheImage) {
  const fs::path scratch = scratch_dir();
  auto session = session::read_session((scratch / "box.hsession").string());
  ASSERT_TRUE(session.ok()) << session.error().message;
  const auto& image = session->steps[0].images.front();
  const sensor::SensorLayout* layout = nullptr;
  for (const auto& l : session->sensors)
    if (l.id == image.sensor_id) layout = &l;
  ASSERT_NE(layout, nullptr);
  const int row = layout->rows - 2, col = 1, j = row * layout->cols + col;
  const std::string pad = "tactile.pad." + std::to_string(layout->id);
  const nlohmann::json at = {(col + 0.5) / layout->cols, (row + 0.5) / layout->rows};

  // Masking off: a click changes nothing.
  auto off =
      render_script(scratch, "tactile", 0, "900x700", {{{"frames", 2}}, {{"click", pad}, {"at", at}}}, "off");
  ASSERT_EQ(off.exit_code, 0) << off.output;
  EXPECT_TRUE(annotations_of(scratch / "box.hsession")["sensel_masks"].empty());
  EXPECT_EQ(count_colour(read_png(scratch / "off.png"), 220, 40, 40, 4), 0);

  auto on = render_script(
      scratch, "tactile", 0, "900x700",
      {{{"frames", 2}}, {{"click", "tactile.masking"}}, {{"click", pad}, {"at", at}}, {{"frames", 2}}}, "on");
  ASSERT_EQ(on.exit_code, 0) << on.output;
  const nlohmann::json masks = annotations_of(scratch / "box.hsession")["sensel_masks"];
  ASSERT_EQ(masks.size(), 1u) << masks.dump();
  EXPECT_EQ(masks[0]["sensor_id"], layout->id) << masks.dump();
  EXPECT_EQ(masks[0]["masked"], nlohmann::json::array({j})) << masks.dump();
  EXPECT_GT(count_colour(read_png(scratch / "on.png"), 220, 40, 40, 4), 4)
      << "the masked sensel is drawn red";

  // Right click: the pad's menu labels this step's image "edge" (one edit), Ctrl+Z removes it.
  auto label = render_script(scratch, "tactile", 0, "900x700",
                             {{{"frames", 2}},
                              {{"click", pad}, {"at", at}, {"button", "right"}},
                              {{"frames", 2}},
                              {{"click", "tactile.menu.label.edge"}},
                              {{"frames", 2}}},
                             "label");
  ASSERT_EQ(label.exit_code, 0) << label.output;
  const nlohmann::json labels = annotations_of(scratch / "box.hsession")["image_labels"];
  ASSERT_EQ(labels.size(), 1u) << labels.dump();
  EXPECT_EQ(labels[0]["step"], 0);
  EXPECT_EQ(labels[0]["sensor_id"], layout->id);
  EXPECT_EQ(labels[0]["label"], "edge");
  EXPECT_EQ(annotations_of(scratch / "box.hsession")["sensel_masks"].size(), 1u) << "the mask stays";
  fs::remove_all(scratch);
}

// Columns of the image holding the colour within `y0..y1`, and how many such pixels each has.
std::vector<int> colour_columns(const cv::Mat& img, int r, int g, int b, int tol, int y0, int y1) {
  std::vector<int> counts(static_cast<std::size_t>(img.cols), 0);
  for (int y = std::max(0, y0); y < std::min(img.rows, y1); ++y)
    for (int x = 0; x < img.cols; ++x)
      counts[static_cast<std::size_t>(x)] += near_rgb(img.at<cv::Vec3b>(y, x), r, g, b, tol);
  return counts;
}

// The x of each bookmark flag's pole (the column with the most magenta in each run of columns).
std::vector<int> flag_poles(const cv::Mat& img) {
  const auto counts = colour_columns(img, 230, 60, 200, 10, 0, img.rows);
  std::vector<int> poles;
  for (int x = 0; x < img.cols;) {
    if (counts[static_cast<std::size_t>(x)] == 0) {
      ++x;
      continue;
    }
    int best = x;
    for (; x < img.cols && counts[static_cast<std::size_t>(x)] > 0; ++x)
      if (counts[static_cast<std::size_t>(x)] > counts[static_cast<std::size_t>(best)]) best = x;
    poles.push_back(best);
  }
  return poles;
}

// The centre x of the step slider's grab (ImGui dark style SliderGrab colour): the leftmost run of
// columns holding it. The speed slider right of it has a grab of the same colour, so the span of all
// such columns would reach into that one.
double grab_centre(const cv::Mat& img) {
  const auto counts = colour_columns(img, 61, 133, 224, 6, 0, img.rows);
  int lo = -1, hi = -1;
  for (int x = 0; x < img.cols; ++x) {
    const bool grab = counts[static_cast<std::size_t>(x)] >= 3;
    if (grab && lo < 0) lo = x;
    if (grab) hi = x;
    if (!grab && lo >= 0) break;
  }
  return lo < 0 ? -1.0 : 0.5 * (lo + hi);
}

TEST(ViewerAnnotationInput, BookmarkMarkersSitUnderTheSliderGrabAtTheirStepAndAClickJumpsThere) {
  const fs::path scratch = scratch_dir();
  // Without bookmarks: no flag.
  auto plain = render_script(scratch, "timeline", 1, "900x140", {{{"frames", 2}}}, "plain");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_TRUE(flag_poles(read_png(scratch / "plain.png")).empty());
  auto marked = annotate(scratch / "box.hsession", "--bookmark 1=first --bookmark 3=last");
  ASSERT_EQ(marked.exit_code, 0) << marked.output;

  for (int step : {1, 3}) {
    const std::string out = "step" + std::to_string(step);
    auto r = render_script(scratch, "timeline", step, "900x140", {{{"frames", 2}}}, out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const cv::Mat img = read_png(scratch / (out + ".png"));
    ASSERT_FALSE(img.empty());
    const std::vector<int> poles = flag_poles(img);
    ASSERT_EQ(poles.size(), 2u) << "two bookmark flags";
    EXPECT_LT(poles[0], poles[1]);
    const double grab = grab_centre(img);
    ASSERT_GT(grab, 0) << "no slider grab found";
    EXPECT_NEAR(poles[step == 1 ? 0 : 1], grab, 1.5) << "the flag of step " << step << " is under the grab";
  }

  // At step 1, a click on the flag of step 3 jumps there (the recipe records the step shown).
  const cv::Mat img = read_png(scratch / "step1.png");
  const std::vector<int> poles = flag_poles(img);
  ASSERT_EQ(poles.size(), 2u);
  int flag_y = -1;
  for (int y = 0; y < img.rows && flag_y < 0; ++y)
    if (near_rgb(img.at<cv::Vec3b>(y, poles[1]), 230, 60, 200, 10)) flag_y = y + 3;
  auto jump = render_script(scratch, "timeline", 1, "900x140",
                            {{{"frames", 2}}, {{"click_at", {poles[1], flag_y}}}, {{"frames", 2}}}, "jump");
  ASSERT_EQ(jump.exit_code, 0) << jump.output;
  EXPECT_EQ(read_json(scratch / "jump.json")["step"], 3);
  fs::remove_all(scratch);
}

TEST(ViewerAnnotationInput, CtrlZAndTheEditMenuUndoWithTheAnnotationsPanelClosed) {
  const fs::path scratch = scratch_dir();
  auto labelled = annotate(scratch / "box.hsession", "--label-step 2=slip --label-step 3=invalid");
  ASSERT_EQ(labelled.exit_code, 0) << labelled.output;
  ASSERT_EQ(annotations_of(scratch / "box.hsession")["step_labels"].size(), 2u);

  // Only the Timeline is drawn: Ctrl+Z undoes the last edit (label step 3).
  auto key = render_script(scratch, "timeline", 0, "900x140",
                           {{{"frames", 2}}, {{"key", "Z"}, {"ctrl", true}}}, "key");
  ASSERT_EQ(key.exit_code, 0) << key.output;
  auto labels = annotations_of(scratch / "box.hsession")["step_labels"];
  ASSERT_EQ(labels.size(), 1u) << labels.dump();
  EXPECT_EQ(labels[0]["step"], 2);

  // The whole window: Edit > Undo (named after the edit) undoes the first one.
  auto menu = render_script(scratch, "window", 0, "1600x1000",
                            {{{"frames", 2}},
                             {{"click", "menu.edit"}},
                             {{"frames", 2}},
                             {{"click", "menu.edit.undo"}},
                             {{"frames", 2}}},
                            "menu");
  ASSERT_EQ(menu.exit_code, 0) << menu.output;
  EXPECT_TRUE(annotations_of(scratch / "box.hsession")["step_labels"].empty());
  // And Ctrl+Shift+Z redoes it.
  auto redo = render_script(scratch, "timeline", 0, "900x140",
                            {{{"frames", 2}}, {{"key", "Z"}, {"ctrl", true}, {"shift", true}}}, "redo");
  ASSERT_EQ(redo.exit_code, 0) << redo.output;
  EXPECT_EQ(annotations_of(scratch / "box.hsession")["step_labels"].size(), 1u);
  fs::remove_all(scratch);
}

// The main menu bar's strip of a whole-window render at scale 1 (the panels below hold orange of
// their own: the slab's lineage colour, the plots' step marker).
cv::Mat menu_bar(const cv::Mat& window) { return window.rowRange(0, std::min(window.rows, 20)); }

TEST(ViewerAnnotationInput, TheMenuBarNamesStaleResultsUntilReRun) {
  const fs::path scratch = scratch_dir();
  // Fresh: nothing stale, so there is no Re-run to click.
  auto fresh =
      render_script(scratch, "window", 0, "1600x1000", {{{"frames", 2}}, {{"click", "menu.rerun"}}}, "fresh");
  EXPECT_NE(fresh.exit_code, 0);
  EXPECT_NE(fresh.output.find("no item \"menu.rerun\""), std::string::npos) << fresh.output;

  // Mask a sensel in Tactile Images (results stale: masks), then Re-run from the menu bar.
  auto session = session::read_session((scratch / "box.hsession").string());
  ASSERT_TRUE(session.ok());
  const int sensor = session->steps[0].images.front().sensor_id;
  auto rerun = render_script(scratch, "window", 0, "1600x1000",
                             {{{"frames", 2}},
                              {{"click", "tactile.masking"}},
                              {{"click", "tactile.pad." + std::to_string(sensor)}, {"at", {0.1, 0.1}}},
                              {{"frames", 3}},
                              {{"click", "menu.rerun"}},
                              {{"frames", 3}}},
                             "rerun");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_EQ(annotations_of(scratch / "box.hsession")["sensel_masks"].size(), 1u);
  EXPECT_LT(count_colour(menu_bar(read_png(scratch / "rerun.png")), 255, 140, 64, 30), 5)
      << "still stale after Re-run";
  // The same edit without Re-run: the menu bar says what is stale (orange text).
  auto stale = render_script(scratch, "window", 0, "1600x1000",
                             {{{"frames", 2}},
                              {{"click", "tactile.masking"}},
                              {{"click", "tactile.pad." + std::to_string(sensor)}, {"at", {0.3, 0.1}}},
                              {{"frames", 3}}},
                             "stale");
  ASSERT_EQ(stale.exit_code, 0) << stale.output;
  EXPECT_GT(count_colour(menu_bar(read_png(scratch / "stale.png")), 255, 140, 64, 30), 50)
      << "no stale indicator";
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
