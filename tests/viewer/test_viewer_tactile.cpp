// The Tactile Images panel through the real OSMesa path: the hottest pixel of the rendered heatmaps
// (found by inverting the viridis colour scale, inside the cells) lies in the sensel with the highest
// signal of the step, and that sensel is where the simulated object presses the foam: an analytic ray-box
// intersection from the sensel along the pad normal, at the true sensor and object poses, meets the
// box within the foam. The recipe records where each pad's heatmap was drawn.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "core/recognition/recognition_params.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/session/session_store.hpp"
#include "tests/viewer/viewer_test_support.hpp"
#include "widgets/colormap.hpp"

namespace haptoscope::viewer_test {
namespace {

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(std::numeric_limits<double>::lowest());
};

Box obj_bounds(const fs::path& obj) {
  Box b;
  std::ifstream in(obj);
  std::string tag;
  while (in >> tag) {
    if (tag == "v") {
      Eigen::Vector3d v;
      in >> v.x() >> v.y() >> v.z();
      b.lo = b.lo.cwiseMin(v);
      b.hi = b.hi.cwiseMax(v);
    }
    std::getline(in, tag);
  }
  return b;
}

// Analytic compression share (0..1) of a sensel at `base` looking along `normal` (world) into the foam
// of thickness z_max, for the box at T_world_object: 1 - h / z_max where h is the distance to the box
// along the normal (slab method); 1 when the base is inside the box, 0 when the box is beyond the foam.
double analytic_compression(const Box& box, const geometry::Pose& T_world_object, const Eigen::Vector3d& base,
                            const Eigen::Vector3d& normal, double z_max) {
  const Eigen::Vector3d p = T_world_object.inverse() * base;
  const Eigen::Vector3d d = T_world_object.linear().transpose() * normal;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (p[k] < box.lo[k] || p[k] > box.hi[k]) return 0.0;
      continue;
    }
    double a = (box.lo[k] - p[k]) / d[k], b = (box.hi[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t1 < 0.0) return 0.0;
  if (t0 <= 0.0) return 1.0;  // inside
  return t0 >= z_max ? 0.0 : 1.0 - t0 / z_max;
}

// Heat (0..1) of a pixel by the nearest colour of the viridis scale; < 0 when no scale colour is near
// (text, outlines, background).
double heat_of(const cv::Vec3b& bgr) {
  static const std::vector<widgets::Rgb> scale = [] {
    std::vector<widgets::Rgb> s;
    for (int i = 0; i <= 1000; ++i) s.push_back(widgets::viridis(i / 1000.0));
    return s;
  }();
  int best = -1, best_d = 7 * 7 * 3;
  for (int i = 0; i <= 1000; ++i) {
    const int dr = bgr[2] - scale[i][0], dg = bgr[1] - scale[i][1], db = bgr[0] - scale[i][2];
    const int d = dr * dr + dg * dg + db * db;
    if (d < best_d) best_d = d, best = i;
  }
  return best < 0 ? -1.0 : best / 1000.0;
}

struct Sensel {
  int sensor = -1, row = -1, col = -1;
};

// The hottest sensel of the rendered heatmaps, from the pads' placement in the recipe: each cell's
// heat is read from its inner pixels (the middle half: the white contact outline and its antialiased
// edge blend towards scale colours), the hottest pixel there counts.
Sensel hottest_rendered_sensel(const cv::Mat& image, const nlohmann::json& pads, double& heat) {
  Sensel best;
  heat = -1.0;
  for (const auto& pad : pads) {
    const double ox = pad.at("origin")[0].get<double>(), oy = pad.at("origin")[1].get<double>();
    const double cell = pad.at("cell").get<double>();
    const int rows = pad.at("rows").get<int>(), cols = pad.at("cols").get<int>();
    for (int row = 0; row < rows; ++row)
      for (int col = 0; col < cols; ++col)
        for (int y = static_cast<int>(oy + (row + 0.25) * cell);
             y < static_cast<int>(oy + (row + 0.75) * cell); ++y)
          for (int x = static_cast<int>(ox + (col + 0.25) * cell);
               x < static_cast<int>(ox + (col + 0.75) * cell); ++x) {
            if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) continue;
            const double h = heat_of(image.at<cv::Vec3b>(y, x));
            if (h <= heat) continue;
            heat = h;
            best = {pad.at("sensor").get<int>(), row, col};
          }
  }
  return best;
}

TEST(ViewerTactile, HottestPixelIsTheStrongestSenselAndTheObjectPressesThere) {
  const fs::path scratch = scratch_dir();
  auto session = session::read_session((scratch / "box.hsession").string());
  ASSERT_TRUE(session.ok()) << session.error().message;
  ASSERT_TRUE(session->has_ground_truth);
  const Box box = obj_bounds(data_dir() / "meshes" / "box.obj");
  ASSERT_LT(box.lo.x(), box.hi.x());
  const double threshold = recognition::RecognitionParams{}.contact_threshold;
  int steps_with_contact = 0;
  for (int k = 0; k < static_cast<int>(session->steps.size()); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const session::Step& step = session->steps[static_cast<std::size_t>(k)];
    const geometry::Pose& T_object = session->ground_truth.T_world_object[static_cast<std::size_t>(k)];
    // From the data: the strongest calibrated signal; from geometry: the analytic compressions.
    double max_share = 0.0, max_analytic = 0.0;
    Sensel deepest;
    std::map<std::tuple<int, int, int>, std::pair<double, double>> sensels;  // (share, analytic)
    for (const auto& image : step.images) {
      const auto found = std::find_if(session->sensors.begin(), session->sensors.end(),
                                      [&](const auto& l) { return l.id == image.sensor_id; });
      ASSERT_NE(found, session->sensors.end()) << "image of unknown sensor " << image.sensor_id;
      const auto& layout = *found;
      const geometry::Pose T_pad = session::true_sensor_pose(*session, static_cast<std::size_t>(k), image);
      const Eigen::Vector3d normal = T_pad.linear().col(2);
      for (int j = 0; j < layout.rows * layout.cols; ++j) {
        const double share = sensor::calibrated_signal(layout, image, j) / layout.e_max;
        const auto& xy = layout.sensel_xy[static_cast<std::size_t>(j)];
        const double analytic = analytic_compression(
            box, T_object, T_pad * Eigen::Vector3d(xy.x(), xy.y(), 0.0), normal, layout.foam_thickness);
        sensels[{layout.id, j / layout.cols, j % layout.cols}] = {share, analytic};
        max_share = std::max(max_share, share);
        if (analytic > max_analytic)
          max_analytic = analytic, deepest = {layout.id, j / layout.cols, j % layout.cols};
      }
    }
    if (max_share <= threshold) continue;  // no contact at this step
    ++steps_with_contact;
    ASSERT_GT(max_analytic, 0.3) << "the recorded contact should come from the box pressing a pad";

    auto r = render(session_args(scratch) + " --step " + std::to_string(k) +
                    " --panel tactile --size 900x700 --out " + (scratch / "tactile.png").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto recipe = read_json(scratch / "tactile.json");
    const auto& pads = recipe.at("panel_settings").at("tactile").at("pads");
    ASSERT_EQ(pads.size(), step.images.size());
    const cv::Mat image = read_png(scratch / "tactile.png");
    double heat = 0.0;
    const Sensel hot = hottest_rendered_sensel(image, pads, heat);
    ASSERT_GE(hot.sensor, 0) << "no heatmap pixel found";
    const auto [share, analytic] = sensels.at({hot.sensor, hot.row, hot.col});
    // The colour scale maps compression share 0..1; the hottest pixel shows the strongest signal
    // (ties within the scale's resolution allowed).
    EXPECT_NEAR(heat, std::min(1.0, max_share), 0.01)
        << "hottest pixel in pad " << hot.sensor << " row " << hot.row << " col " << hot.col;
    EXPECT_GE(share, std::min(1.0, max_share) - 0.01)
        << "pad " << hot.sensor << " row " << hot.row << " col " << hot.col << " is drawn hottest, signal "
        << share << " of a maximum " << max_share;
    EXPECT_GT(analytic, 0.0) << "the box does not reach the foam over the hottest sensel (pad " << hot.sensor
                             << " row " << hot.row << " col " << hot.col << ")";
  }
  EXPECT_GE(steps_with_contact, 2);
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
