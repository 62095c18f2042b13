// The 3-D Scene's surfaces, the lineage river and the Hypothesis Map through the real OSMesa path
// (issue 5 §2): the hypothesis's object mesh fills its projected silhouette (a pinhole projection of
// the box's corners computed here, independent of VTK) and nothing outside it; the ground-truth ghost
// and the pads draw, and leave no pixels when hidden; the river has one band per id of the stored run's
// top-k at each step, at its rank; the Hypothesis Map shows two views for a movable session and an
// explanation for a static one.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/geometry/pose.hpp"
#include "core/session/results_store.hpp"
#include "core/session/session_store.hpp"
#include "tests/viewer/stored_run_key.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

struct View {
  double x = 0, y = 0, w = 0, h = 0;
  Eigen::Vector3d position, focal, up;
  double view_angle_deg = 30.0;
};

View view_of(const nlohmann::json& rect, const nlohmann::json& camera) {
  View v;
  v.x = rect[0].get<double>();
  v.y = rect[1].get<double>();
  v.w = rect[2].get<double>();
  v.h = rect[3].get<double>();
  for (int i = 0; i < 3; ++i) {
    v.position[i] = camera.at("position")[i].get<double>();
    v.focal[i] = camera.at("focal_point")[i].get<double>();
    v.up[i] = camera.at("view_up")[i].get<double>();
  }
  v.view_angle_deg = camera.at("view_angle").get<double>();
  return v;
}

cv::Point2f project(const View& v, const Eigen::Vector3d& p) {
  const Eigen::Vector3d forward = (v.focal - v.position).normalized();
  const Eigen::Vector3d right = forward.cross(v.up).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const Eigen::Vector3d d = p - v.position;
  const double depth = d.dot(forward);
  const double f = 1.0 / std::tan(v.view_angle_deg * M_PI / 360.0);
  const double ndc_x = f * (v.h / v.w) * d.dot(right) / depth;
  const double ndc_y = f * d.dot(up) / depth;
  return {static_cast<float>(v.x + (ndc_x + 1.0) * 0.5 * v.w),
          static_cast<float>(v.y + (1.0 - ndc_y) * 0.5 * v.h)};
}

bool near_colour(const cv::Vec3b& bgr, int r, int g, int b, int tolerance = 3) {
  return std::abs(bgr[2] - r) <= tolerance && std::abs(bgr[1] - g) <= tolerance &&
         std::abs(bgr[0] - b) <= tolerance;
}
bool is_scene_background(const cv::Vec3b& bgr) { return near_colour(bgr, 33, 36, 41); }

// The run the renderer stored for the recipe's method and parameters.
session::StoredRun stored_run(const fs::path& session_path, const nlohmann::json& recipe) {
  auto run = session::load_results(session_path.string(), recipe.at("method").get<std::string>(),
                                   stored_params_hash(session_path, recipe));
  EXPECT_TRUE(run.ok()) << run.error().message;
  EXPECT_TRUE(run.ok() && run->has_value()) << "the render stores the run";
  return run.ok() && run->has_value() ? **run : session::StoredRun{};
}

Eigen::Vector3d half_extent(const std::string& object) {  // the meshes of viewer_test_support.hpp
  return object == "slab" ? Eigen::Vector3d(0.04, 0.04, 0.005) : Eigen::Vector3d(0.03, 0.02, 0.015);
}

// The scene at `step` with only the layers given on (every other layer off), rendered via a recipe.
// The panel is tall enough that the toolbar (which wraps in narrow panels) leaves the object large
// on screen: at 5 px points a small silhouette would be filled by the points alone.
cv::Mat render_scene_layers(const fs::path& scratch, int step, const nlohmann::json& on,
                            nlohmann::json& recipe) {
  auto r = render(session_args(scratch) + " --step " + std::to_string(step) +
                  " --panel scene --size 560x640 --out " + (scratch / "first.png").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  recipe = read_json(scratch / "first.json");
  auto& layers = recipe["panel_settings"]["scene"]["layers"];
  for (const char* key : {"contacts", "current_step", "free_space", "hypothesis", "hypothesis_points", "mesh",
                          "ground_truth", "pads", "pad_images"})
    layers[key] = false;
  for (const auto& [key, value] : on.items()) layers[key] = value;
  write_json(scratch / "edited.json", recipe);
  auto f = figure((scratch / "edited.json").string() + " --out " + (scratch / "scene.png").string());
  EXPECT_EQ(f.exit_code, 0) << f.output;
  recipe = read_json(scratch / "scene.json");
  return read_png(scratch / "scene.png");
}

// Silhouette of a centred box (half extents e) at pose T: the convex hull of its projected corners.
std::vector<cv::Point> silhouette(const View& v, const geometry::Pose& T, const Eigen::Vector3d& e) {
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(project(v, T * Eigen::Vector3d((i & 1) ? e.x() : -e.x(), (i & 2) ? e.y() : -e.y(),
                                                     (i & 4) ? e.z() : -e.z())));
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  std::vector<cv::Point> out;
  for (const auto& p : hull)
    out.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  return out;
}

struct Coverage {
  int inside = 0, inside_drawn = 0, outside = 0, outside_drawn = 0;
};

constexpr int kLegendRows = 30;  // the residual colour bar along the view's bottom edge is not counted

// Pixels of the view inside the silhouette (eroded by 2 px) drawn, and outside it (dilated by 3 px).
Coverage coverage(const cv::Mat& image, const View& v, const std::vector<cv::Point>& hull) {
  cv::Mat mask(image.rows, image.cols, CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  cv::Mat core, grown;
  cv::erode(mask, core, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  Coverage c;
  for (int y = static_cast<int>(v.y) + 1; y < static_cast<int>(v.y + v.h) - kLegendRows; ++y)
    for (int x = static_cast<int>(v.x) + 1; x < static_cast<int>(v.x + v.w) - 1; ++x) {
      const bool drawn = !is_scene_background(image.at<cv::Vec3b>(y, x));
      if (core.at<std::uint8_t>(y, x)) {
        ++c.inside;
        c.inside_drawn += drawn;
      } else if (!grown.at<std::uint8_t>(y, x)) {
        ++c.outside;
        c.outside_drawn += drawn;
      }
    }
  return c;
}

TEST(ViewerSurfaces, HypothesisMeshFillsItsProjectedSilhouetteAndHiddenLeavesNoPixels) {
  const fs::path scratch = scratch_dir();
  nlohmann::json recipe;
  const int step = 3;
  const cv::Mat image = render_scene_layers(scratch, step, {{"hypothesis", true}, {"mesh", true}}, recipe);
  ASSERT_FALSE(image.empty());
  const auto& scene = recipe["panel_settings"]["scene"];
  const View view = view_of(scene["view_rect"], scene["camera"]);
  const session::StoredRun run = stored_run(scratch / "box.hsession", recipe);
  ASSERT_GT(run.steps.size(), static_cast<std::size_t>(step));
  ASSERT_FALSE(run.steps[step].hypotheses.empty());
  const session::StoredHypothesis& top = run.steps[step].hypotheses.front();
  const auto hull = silhouette(view, geometry::from_row_major(top.T_world_object), half_extent(top.object));
  const Coverage c = coverage(image, view, hull);
  ASSERT_GT(c.inside, 400) << "the object should cover part of the view";
  EXPECT_GE(c.inside_drawn, c.inside * 98 / 100) << c.inside_drawn << " of " << c.inside << " inside";
  EXPECT_LE(c.outside_drawn, c.outside / 2000 + 1) << c.outside_drawn << " of " << c.outside << " outside";

  // Points alone (no mesh) leave the silhouette mostly open: the mesh is what fills it.
  const cv::Mat points_only =
      render_scene_layers(scratch, step, {{"hypothesis", true}, {"hypothesis_points", true}}, recipe);
  const Coverage p = coverage(points_only, view, hull);
  EXPECT_LT(p.inside_drawn, c.inside_drawn) << "points cover less than the mesh";

  const cv::Mat hidden = render_scene_layers(scratch, step, {{"hypothesis", true}, {"mesh", false}}, recipe);
  const Coverage h = coverage(hidden, view, hull);
  EXPECT_EQ(h.inside_drawn + h.outside_drawn, 0) << "a hidden mesh leaves no pixels";
  fs::remove_all(scratch);
}

TEST(ViewerSurfaces, GroundTruthGhostAndPadsDrawAndLeaveNoPixelsWhenHidden) {
  const fs::path scratch = scratch_dir();
  nlohmann::json recipe;
  const int step = 2;
  const cv::Mat ghost = render_scene_layers(scratch, step, {{"ground_truth", true}}, recipe);
  ASSERT_FALSE(ghost.empty());
  const auto& scene = recipe["panel_settings"]["scene"];
  const View view = view_of(scene["view_rect"], scene["camera"]);
  auto session = session::read_session((scratch / "box.hsession").string());
  ASSERT_TRUE(session.ok()) << session.error().message;
  const auto hull = silhouette(view, session->ground_truth.T_world_object[step], half_extent("box"));
  const Coverage g = coverage(ghost, view, hull);
  ASSERT_GT(g.inside, 400);
  EXPECT_GE(g.inside_drawn, g.inside * 98 / 100) << "the ghost fills the true object's silhouette";
  EXPECT_LE(g.outside_drawn, g.outside / 2000 + 1);

  const cv::Mat none = render_scene_layers(scratch, step, {}, recipe);
  const Coverage n = coverage(none, view, hull);
  EXPECT_EQ(n.inside_drawn + n.outside_drawn, 0)
      << "the hidden ghost (and every other layer) leaves no pixels";

  const cv::Mat pads = render_scene_layers(scratch, step, {{"pads", true}}, recipe);
  // Each pad's centre (the mean of its sensels, in the pad plane) is drawn.
  int centres = 0, drawn = 0;
  for (const auto& image : session->steps[step].images) {
    const auto it = std::find_if(session->sensors.begin(), session->sensors.end(),
                                 [&](const auto& l) { return l.id == image.sensor_id; });
    ASSERT_NE(it, session->sensors.end());
    const auto& layout = *it;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& xy : layout.sensel_xy) mean += xy;
    mean /= static_cast<double>(layout.sensel_xy.size());
    const cv::Point2f c = project(view, image.T_world_sensor * Eigen::Vector3d(mean.x(), mean.y(), 0.0));
    if (c.x < view.x + 2 || c.y < view.y + 2 || c.x > view.x + view.w - 2 || c.y > view.y + view.h - 2)
      continue;
    ++centres;
    drawn += !is_scene_background(pads.at<cv::Vec3b>(static_cast<int>(c.y), static_cast<int>(c.x)));
  }
  ASSERT_GT(centres, 0) << "some pad should be in view";
  EXPECT_EQ(drawn, centres);
  fs::remove_all(scratch);
}

// Runs of non-background pixels along a column inside [y0, y1): their centres.
std::vector<double> runs_along_column(const cv::Mat& image, int x, int y0, int y1,
                                      const cv::Vec3b& background) {
  std::vector<double> centres;
  int start = -1;
  for (int y = y0; y <= y1; ++y) {
    const bool on = y < y1 && cv::norm(cv::Vec3i(image.at<cv::Vec3b>(y, x)) - cv::Vec3i(background)) > 12;
    if (on && start < 0) start = y;
    if (!on && start >= 0) {
      centres.push_back(0.5 * (start + y - 1));
      start = -1;
    }
  }
  return centres;
}

TEST(ViewerSurfaces, LineageRiverHasOneBandPerTopKIdAtItsRankInEveryStep) {
  const fs::path scratch = scratch_dir();
  auto r = render(session_args(scratch) + " --step 3 --panel lineage --size 700x420 --out " +
                  (scratch / "first.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json recipe = read_json(scratch / "first.json");
  const int k = 6;
  recipe["panel_settings"]["lineage"]["k"] = k;
  write_json(scratch / "edited.json", recipe);
  auto f = figure((scratch / "edited.json").string() + " --out " + (scratch / "river.png").string());
  ASSERT_EQ(f.exit_code, 0) << f.output;
  recipe = read_json(scratch / "river.json");
  const cv::Mat image = read_png(scratch / "river.png");
  ASSERT_FALSE(image.empty());
  const auto& lineage = recipe["panel_settings"]["lineage"];
  ASSERT_EQ(lineage["k"].get<int>(), k);
  const auto& rect = lineage["plot_rect"];
  const double x0 = rect[0].get<double>(), y0 = rect[1].get<double>(), w = rect[2].get<double>(),
               h = rect[3].get<double>();
  ASSERT_GT(w, 100);
  ASSERT_GT(h, 100);

  const session::StoredRun run = stored_run(scratch / "box.hsession", recipe);
  const int steps = lineage["steps"].get<int>();
  ASSERT_EQ(steps, static_cast<int>(run.steps.size()));
  std::set<std::int64_t> ids;
  const cv::Vec3b background(36, 30, 28);  // the plot's background (28, 30, 36) as BGR
  const double row = h / k;
  for (int s = 0; s < steps; ++s) {
    const auto& hyps = run.steps[static_cast<std::size_t>(s)].hypotheses;
    const std::size_t expected = std::min<std::size_t>(hyps.size(), k);
    for (std::size_t i = 0; i < expected; ++i) ids.insert(hyps[i].id);
    const int x = static_cast<int>(x0 + (s + 0.5) * w / steps);
    const auto centres = runs_along_column(image, x, static_cast<int>(std::ceil(y0)) + 1,
                                           static_cast<int>(y0 + h) - 1, background);
    ASSERT_EQ(centres.size(), expected) << "step " << s;
    for (std::size_t i = 0; i < expected; ++i)
      EXPECT_NEAR(centres[i], y0 + (i + 0.5) * row, row * 0.25) << "step " << s << " rank " << i;
  }
  EXPECT_EQ(lineage["bands"].get<std::size_t>(), ids.size()) << "one band per id in a top-k";
  fs::remove_all(scratch);
}

TEST(ViewerSurfaces, HypothesisMapShowsTwoViewsForAMovableSessionAndExplainsStaticOnes) {
  const fs::path scratch = scratch_dir();
  // Static session: the panel explains; no views.
  auto r = render(session_args(scratch) + " --step 2 --panel hypothesis_map --size 640x360 --out " +
                  (scratch / "static.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto static_settings = read_json(scratch / "static.json")["panel_settings"]["hypothesis_map"];
  EXPECT_FALSE(static_settings["views"].get<bool>());
  const cv::Mat text = read_png(scratch / "static.png");
  ASSERT_FALSE(text.empty());
  cv::Mat grey;
  cv::cvtColor(text, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey > 150), 300) << "the explanation is written";

  // Movable session (a box pushed around between steps): two views, each with points.
  const std::string exe = HAPTOSCOPE_EXE;
  auto rec = run_command(exe + " record --mesh " + (data_dir() / "meshes" / "box.obj").string() +
                         " --preset movable --steps 5 --seed 3 --quiet --force --out " +
                         (scratch / "moved.hsession").string());
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  r = render((scratch / "moved.hsession").string() + " --db " + (data_dir() / "objects.hdb").string() +
             " --set num_triplets_movable=6 --step 4 --panel hypothesis_map --size 800x400 --out " +
             (scratch / "movable.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto settings = read_json(scratch / "movable.json")["panel_settings"]["hypothesis_map"];
  ASSERT_TRUE(settings["views"].get<bool>());
  EXPECT_GT(settings["map_points"].get<int>(), 40);
  EXPECT_GT(settings["naive_points"].get<int>(), settings["map_points"].get<int>())
      << "the concatenation holds every step's points; the map is voxel-filtered";
  const cv::Mat image = read_png(scratch / "movable.png");
  ASSERT_FALSE(image.empty());
  for (const char* key : {"map_rect", "naive_rect"}) {
    const auto& rect = settings[key];
    const int caption = 32;  // the caption line at the top of each view is not counted
    const cv::Rect roi(
        static_cast<int>(rect[0].get<double>()) + 1, static_cast<int>(rect[1].get<double>()) + caption,
        static_cast<int>(rect[2].get<double>()) - 2, static_cast<int>(rect[3].get<double>()) - caption - 1);
    ASSERT_GT(roi.width, 100) << key;
    int drawn = 0;
    for (int y = roi.y; y < roi.y + roi.height; ++y)
      for (int x = roi.x; x < roi.x + roi.width; ++x)
        drawn += !is_scene_background(image.at<cv::Vec3b>(y, x));
    EXPECT_GT(drawn, 300) << key << ": points drawn in the view";
  }
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
