// Recognition by parts in the viewer through the real OSMesa path (issue 6, viewer): a small closed-loop
// session (`record --strategy edge-following --db DB` on a cube, with the part recogniser in the loop)
// rendered with --method parts:
//  - 3-D Scene: every region of the step in its own colour (widgets/parts_colours.hpp, by region id, the
//    same ids `run --method parts --json` reports for the same parameters), none of them with the
//    "regions" toggle off;
//  - Parts panel (thesis Fig. 9.6): the selected match draws its region's input points red, the matched
//    part blue and the part's object white in the 3-D view; the red points are contacts on the cube, so
//    they fall inside the true cube's projected silhouette; the part is a piece of its object, so the
//    blue pixels lie inside the white object's extent;
//  - Timeline: one marker per request recorded in the session's actions.

#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>

#include "core/session/session_store.hpp"
#include "tests/viewer/scene_projection.hpp"
#include "tests/viewer/viewer_test_support.hpp"
#include "widgets/parts_colours.hpp"

namespace haptoscope::viewer_test {
namespace {

constexpr int kSteps = 8;
constexpr int kStep = kSteps - 1;  // the step rendered
constexpr double kCubeHalf = 0.03;

// data: parts.hdb (a cube and a slab, with parts) and loop.hsession, made once per renderer build.
const fs::path& parts_dir() {
  static const fs::path dir = renderer_stamped_data("viewer_parts_data", [](const fs::path& d) {
    fs::remove(d / "loop.hsession");
    fs::remove(d / "parts.hdb");
    fs::create_directories(d / "meshes");
    write_box_obj(d / "meshes" / "cube.obj", kCubeHalf, kCubeHalf, kCubeHalf);
    write_box_obj(d / "meshes" / "slab.obj", 0.04, 0.035, 0.006);
    const std::string exe = HAPTOSCOPE_EXE;
    auto db = run_command(exe + " db build " + (d / "meshes").string() + " --quiet --parts --out " +
                          (d / "parts.hdb").string());
    EXPECT_EQ(db.exit_code, 0) << db.output;
    auto rec = run_command(exe + " record --mesh " + (d / "meshes" / "cube.obj").string() +
                           " --preset ground --strategy edge-following --steps " + std::to_string(kSteps) +
                           " --seed 3 --pose 0.01,-0.02,0.015,0.3,0.2,0.1 --quiet --force --db " +
                           (d / "parts.hdb").string() + " --out " + (d / "loop.hsession").string());
    EXPECT_EQ(rec.exit_code, 0) << rec.output;
    return db.exit_code == 0 && rec.exit_code == 0;
  });
  return dir;
}

std::string parts_args() {
  return (parts_dir() / "loop.hsession").string() + " --db " + (parts_dir() / "parts.hdb").string() +
         " --method parts";
}

fs::path scratch() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path d =
      fs::temp_directory_path() / ("haptoscope_viewer_parts_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The step's regions as `run --method parts --json` reports them with the renderer's parameters.
nlohmann::json run_step(int step) {
  const fs::path out = scratch() / "run.json";
  const fs::path err =
      scratch() / "run.stderr";  // with --json the "results: stored/cached" line is on stderr
  // In a subshell: run_command appends 2>&1, which must not send stderr into the JSON file.
  std::string cmd = "(";
  cmd += HAPTOSCOPE_EXE;
  cmd +=
      " run " + parts_args() + " --json " + kLightParams + " > " + out.string() + " 2> " + err.string() + ")";
  auto r = run_command(cmd);
  std::ifstream err_file(err);
  EXPECT_EQ(r.exit_code, 0) << err_file.rdbuf();
  const nlohmann::json j = read_json(out);
  return j["steps"][static_cast<std::size_t>(step)];
}

bool near(const cv::Vec3b& bgr, const widgets::Rgb& c, int tol) {
  return std::abs(bgr[2] - c[0]) <= tol && std::abs(bgr[1] - c[1]) <= tol && std::abs(bgr[0] - c[2]) <= tol;
}

int count_colour(const cv::Mat& img, const widgets::Rgb& c, int tol, const cv::Rect& area) {
  int n = 0;
  for (int y = area.y; y < area.y + area.height; ++y)
    for (int x = area.x; x < area.x + area.width; ++x) n += near(img.at<cv::Vec3b>(y, x), c, tol);
  return n;
}

cv::Rect rect_of(const nlohmann::json& settings, const cv::Mat& img) {
  const auto& r = settings.at("view_rect");
  cv::Rect rect(static_cast<int>(r[0].get<double>()), static_cast<int>(r[1].get<double>()),
                static_cast<int>(r[2].get<double>()), static_cast<int>(r[3].get<double>()));
  return rect & cv::Rect(0, 0, img.cols, img.rows);
}

TEST(ViewerParts, SceneColoursEveryRegionByItsIdAndHidesThemWhenToggledOff) {
  const fs::path dir = scratch();
  const nlohmann::json step = run_step(kStep);
  std::vector<int> regions;
  for (const auto& r : step["regions"])
    if (r["status"] != "deleted" && r["points"].get<int>() >= 30) regions.push_back(r["id"].get<int>());
  ASSERT_FALSE(regions.empty()) << "the session has a region at step " << kStep << ": " << step.dump();

  auto on = render(parts_args() + " --step " + std::to_string(kStep) +
                   " --panel scene --size 900x700 --out " + (dir / "on.png").string());
  ASSERT_EQ(on.exit_code, 0) << on.output;
  write_json(dir / "off.script.json",
             nlohmann::json{{{"frames", 2}}, {{"click", "scene.regions"}}, {{"frames", 2}}});
  auto off =
      render(parts_args() + " --step " + std::to_string(kStep) + " --panel scene --size 900x700 --input " +
             (dir / "off.script.json").string() + " --out " + (dir / "off.png").string());
  ASSERT_EQ(off.exit_code, 0) << off.output;
  const cv::Mat img_on = read_png(dir / "on.png"), img_off = read_png(dir / "off.png");
  ASSERT_FALSE(img_on.empty());
  ASSERT_FALSE(img_off.empty());
  const nlohmann::json recipe = read_json(dir / "on.json");
  const cv::Rect view = rect_of(recipe["panel_settings"]["scene"], img_on);
  for (int id : regions) {
    const widgets::Rgb c = widgets::region_colour(id);
    const int with = count_colour(img_on, c, 10, view), without = count_colour(img_off, c, 10, view);
    EXPECT_GT(with, 40) << "region " << id << " drawn in its colour";
    EXPECT_LT(without, with / 10 + 5) << "region " << id << ": that colour is the regions layer's";
  }
  // Distinct regions get distinct colours (ids below the palette size).
  for (std::size_t a = 0; a < regions.size(); ++a)
    for (std::size_t b = a + 1; b < regions.size(); ++b)
      if (regions[a] % 8 != regions[b] % 8) {
        EXPECT_NE(widgets::region_colour(regions[a]), widgets::region_colour(regions[b]));
      }
  fs::remove_all(dir);
}

TEST(ViewerParts, PartsPanelDrawsTheSelectedMatchAsFig96) {
  const fs::path dir = scratch();
  auto r = render(parts_args() + " --step " + std::to_string(kStep) +
                  " --panel parts --size 1200x700 --out " + (dir / "parts.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat img = read_png(dir / "parts.png");
  ASSERT_FALSE(img.empty());
  const nlohmann::json recipe = read_json(dir / "parts.json");
  const auto& settings = recipe["panel_settings"]["parts"];
  const cv::Rect view = rect_of(settings, img);
  ASSERT_GT(view.area(), 100 * 100) << settings.dump();

  std::vector<cv::Point> red, blue, white;
  for (int y = view.y; y < view.y + view.height; ++y)
    for (int x = view.x; x < view.x + view.width; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (near(p, widgets::kMatchInputColour, 25)) red.emplace_back(x, y);
      if (near(p, widgets::kMatchPartColour, 25)) blue.emplace_back(x, y);
      if (near(p, widgets::kMatchObjectColour, 8)) white.emplace_back(x, y);
    }
  ASSERT_GT(red.size(), 30u) << "the region's input points";
  ASSERT_GT(blue.size(), 30u) << "the matched part";
  ASSERT_GT(white.size(), 30u) << "the part's object";

  // Blue (the part, a piece of its object at the same pose) within the white object's extent.
  std::vector<cv::Point> object = white;
  object.insert(object.end(), blue.begin(), blue.end());
  const cv::Rect extent = cv::boundingRect(object) + cv::Size(4, 4) - cv::Point(2, 2);
  std::size_t inside = 0;
  for (const auto& p : blue) inside += extent.contains(p);
  EXPECT_GE(inside, blue.size() * 95 / 100) << "the part lies on its object";

  // Red: contacts on the true cube (ground-truth pose), so inside its projected silhouette.
  auto session = session::read_session((parts_dir() / "loop.hsession").string());
  ASSERT_TRUE(session) << session.error().message;
  const geometry::Pose T = session->ground_truth.T_world_object[static_cast<std::size_t>(kStep)];
  View v;
  v.x = view.x;
  v.y = view.y;
  v.w = view.width;
  v.h = view.height;
  const auto& c = settings.at("camera");
  for (int i = 0; i < 3; ++i) {
    v.position[i] = c.at("position")[i].get<double>();
    v.focal[i] = c.at("focal_point")[i].get<double>();
    v.up[i] = c.at("view_up")[i].get<double>();
  }
  v.view_angle_deg = c.at("view_angle").get<double>();
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p =
        T * Eigen::Vector3d((i & 1) ? kCubeHalf : -kCubeHalf, (i & 2) ? kCubeHalf : -kCubeHalf,
                            (i & 4) ? kCubeHalf : -kCubeHalf);
    double px = 0, py = 0;
    ASSERT_TRUE(project(v, p, px, py));
    corners.emplace_back(static_cast<float>(px), static_cast<float>(py));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  std::size_t on_cube = 0;
  for (const auto& p : red) on_cube += cv::pointPolygonTest(hull, cv::Point2f(p.x, p.y), true) >= -6.0;
  EXPECT_GE(on_cube, red.size() * 9 / 10) << "input points on the true cube's silhouette";
  fs::remove_all(dir);
}

TEST(ViewerParts, TimelineShowsOneMarkerPerRecordedRequest) {
  const fs::path dir = scratch();
  auto session = session::read_session((parts_dir() / "loop.hsession").string());
  ASSERT_TRUE(session) << session.error().message;
  int explore = 0, go_to = 0;
  for (const auto& s : session->steps) {
    explore += s.action.find("request=explore-region:") != std::string::npos;
    go_to += s.action.find("request=go-to-point:") != std::string::npos;
  }
  ASSERT_GT(explore + go_to, 0) << "the closed loop recorded requests";
  auto r =
      render(parts_args() + " --step 0 --panel timeline --size 1400x160 --out " + (dir / "t.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat img = read_png(dir / "t.png");
  ASSERT_FALSE(img.empty());
  const auto blobs = [&](const widgets::Rgb& c) {
    cv::Mat mask(img.rows, img.cols, CV_8U, cv::Scalar(0));
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x)
        mask.at<unsigned char>(y, x) = near(img.at<cv::Vec3b>(y, x), c, 12) ? 255 : 0;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
    int count = 0;
    for (int i = 1; i < n; ++i) count += stats.at<int>(i, cv::CC_STAT_AREA) >= 6;
    return count;
  };
  EXPECT_EQ(blobs(widgets::kExploreRegionMarker), explore) << "explore-region markers";
  EXPECT_EQ(blobs(widgets::kGoToPointMarker), go_to) << "go-to-point markers";
  fs::remove_all(dir);
}

TEST(ViewerParts, HypothesesTableLabelsThePartFittingWeightAndWhatItWasFittedFrom) {
  const fs::path dir = scratch();
  const nlohmann::json step = run_step(kStep);
  ASSERT_FALSE(step["hypotheses"].empty()) << "part fitting found hypotheses at step " << kStep;
  auto r = render(parts_args() + " --step " + std::to_string(kStep) +
                  " --panel hypotheses --size 1400x500 --out " + (dir / "h.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json table = read_json(dir / "h.json")["panel_settings"]["hypotheses"];
  std::vector<std::string> columns;
  for (const auto& c : table["columns"]) columns.push_back(c.get<std::string>());
  const auto has = [&](const std::string& c) {
    return std::find(columns.begin(), columns.end(), c) != columns.end();
  };
  EXPECT_TRUE(has("ln weight (Eq 9.2)")) << table["columns"].dump();
  EXPECT_TRUE(has("parts") && has("points")) << table["columns"].dump();
  EXPECT_FALSE(has("ln wt_cont") || has("ln wt_free")) << "part fitting has no wt_cont / wt_free";
  const auto& rows = table["rows"];
  ASSERT_EQ(rows.size(), std::min<std::size_t>(10, step["hypotheses"].size()));
  std::map<int, int> region_points;
  for (const auto& reg : step["regions"]) region_points[reg["id"].get<int>()] = reg["points"].get<int>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& h = step["hypotheses"][i];
    EXPECT_EQ(rows[i]["object"], h["object"]) << i;
    ASSERT_TRUE(rows[i].contains("parts")) << rows[i].dump();
    EXPECT_EQ(rows[i]["parts"].get<std::size_t>(), h["parts"].size()) << i;
    int points = 0;
    for (const auto& p : h["parts"]) points += region_points[p["region"].get<int>()];
    EXPECT_EQ(rows[i]["points"].get<int>(), points) << i;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace haptoscope::viewer_test
