#pragma once
// The 3-D Scene's camera as a figure recipe records it, and a pinhole projection of world points to
// image pixels computed here, independent of VTK (tests/viewer/test_viewer_scene.cpp and
// test_viewer_selection.cpp compare rendered pixels with it).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace haptoscope::viewer_test {

struct View {
  double x = 0, y = 0, w = 0, h = 0;  // the view's rect in the image (pixels, top-left origin)
  Eigen::Vector3d position, focal, up;
  double view_angle_deg = 30.0;
};

inline View view_from_recipe(const nlohmann::json& recipe) {
  const auto& s = recipe.at("panel_settings").at("scene");
  View v;
  const auto& r = s.at("view_rect");
  v.x = r[0].get<double>();
  v.y = r[1].get<double>();
  v.w = r[2].get<double>();
  v.h = r[3].get<double>();
  const auto& c = s.at("camera");
  for (int i = 0; i < 3; ++i) {
    v.position[i] = c.at("position")[i].get<double>();
    v.focal[i] = c.at("focal_point")[i].get<double>();
    v.up[i] = c.at("view_up")[i].get<double>();
  }
  v.view_angle_deg = c.at("view_angle").get<double>();
  return v;
}

// Perspective projection of a world point to image pixels (top-left origin); false behind the camera.
inline bool project(const View& v, const Eigen::Vector3d& p, double& px, double& py) {
  const Eigen::Vector3d forward = (v.focal - v.position).normalized();
  const Eigen::Vector3d right = forward.cross(v.up).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const Eigen::Vector3d d = p - v.position;
  const double depth = d.dot(forward);
  if (depth <= 1e-9) return false;
  const double f = 1.0 / std::tan(v.view_angle_deg * M_PI / 360.0);
  const double ndc_x = f * (v.h / v.w) * d.dot(right) / depth;
  const double ndc_y = f * d.dot(up) / depth;
  px = v.x + (ndc_x + 1.0) * 0.5 * v.w;
  py = v.y + (1.0 - ndc_y) * 0.5 * v.h;
  return true;
}

// The scene's background colour (renderer background 0.13, 0.14, 0.16), BGR as OpenCV reads it.
inline bool is_background(const cv::Vec3b& bgr) {
  return std::abs(bgr[2] - 33) <= 3 && std::abs(bgr[1] - 36) <= 3 && std::abs(bgr[0] - 41) <= 3;
}

}  // namespace haptoscope::viewer_test
