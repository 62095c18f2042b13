#include "core/sensor/tactile_edges.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace haptoscope::sensor {

namespace {

// The compression image is scaled to int16 for OpenCV's Canny-on-gradients overload; thresholds scale
// with it. 1000 keeps 0.001 compression resolution and |Sobel| < 2^15 for apertures up to 5.
constexpr double kScale = 1000.0;

struct Grid {
  int rows = 0;
  int cols = 0;
  [[nodiscard]] bool inside(int r, int c) const { return r >= 0 && r < rows && c >= 0 && c < cols; }
  [[nodiscard]] int index(int r, int c) const { return r * cols + c; }
};

// A non-contact edge sensel hands its edge to the contact neighbours within 67.5 deg of its gradient.
constexpr double kUphillCos = 0.3826834323650898;  // cos(67.5 deg)

constexpr int kDr[8] = {-1, -1, 0, 1, 1, 1, 0, -1};  // P2..P9 of Zhang-Suen, clockwise from north
constexpr int kDc[8] = {0, 1, 1, 1, 0, -1, -1, -1};

int neighbour_count(const std::vector<unsigned char>& mask, const Grid& g, int r, int c) {
  int n = 0;
  for (int k = 0; k < 8; ++k) {
    const int rr = r + kDr[k], cc = c + kDc[k];
    if (g.inside(rr, cc) && mask[static_cast<std::size_t>(g.index(rr, cc))]) ++n;
  }
  return n;
}

// Zhang & Suen (1984) thinning: one-sensel-wide curves that keep the connectivity of the mask.
void thin(std::vector<unsigned char>& mask, const Grid& g) {
  auto at = [&](int r, int c) -> int {
    return g.inside(r, c) && mask[static_cast<std::size_t>(g.index(r, c))] ? 1 : 0;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<int> remove;
      for (int r = 0; r < g.rows; ++r) {
        for (int c = 0; c < g.cols; ++c) {
          if (!at(r, c)) continue;
          int p[8];
          for (int k = 0; k < 8; ++k) p[k] = at(r + kDr[k], c + kDc[k]);
          int b = 0, a = 0;
          for (int k = 0; k < 8; ++k) {
            b += p[k];
            if (p[k] == 0 && p[(k + 1) % 8] == 1) ++a;
          }
          if (b < 2 || b > 6 || a != 1) continue;
          // p[0] = P2 (north), p[2] = P4 (east), p[4] = P6 (south), p[6] = P8 (west)
          const bool cond = pass == 0 ? (p[0] * p[2] * p[4] == 0 && p[2] * p[4] * p[6] == 0)
                                      : (p[0] * p[2] * p[6] == 0 && p[0] * p[4] * p[6] == 0);
          if (cond) remove.push_back(g.index(r, c));
        }
      }
      for (int i : remove) mask[static_cast<std::size_t>(i)] = 0;
      changed = changed || !remove.empty();
    }
  }
}

}  // namespace

std::vector<double> compression_image(const TactileImage& image, const SensorLayout& layout,
                                      double contact_threshold) {
  const int n = layout.rows * layout.cols;
  std::vector<double> c(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < n && j < static_cast<int>(image.signals.size()); ++j) {
    const double e = calibrated_signal(layout, image, j);
    if (e > contact_threshold * layout.e_max)
      c[static_cast<std::size_t>(j)] = std::min(1.0, e / layout.e_max);
  }
  return c;
}

std::vector<TactileEdge2d> detect_edges(const std::vector<double>& compression, const SensorLayout& layout,
                                        const EdgeDetectionParams& params) {
  const Grid g{layout.rows, layout.cols};
  const std::size_t n = static_cast<std::size_t>(g.rows * g.cols);
  if (g.rows < 3 || g.cols < 3 || compression.size() != n || layout.sensel_xy.size() != n) return {};

  cv::Mat smooth(g.rows, g.cols, CV_32FC1);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c)
      smooth.at<float>(r, c) = static_cast<float>(
          std::clamp(compression[static_cast<std::size_t>(g.index(r, c))], 0.0, 1.0) * kScale);
  if (params.blur_sigma > 0.0) {
    const int k = params.blur_sigma > 1.0 ? 5 : 3;
    cv::GaussianBlur(smooth, smooth, cv::Size(k, k), params.blur_sigma, params.blur_sigma,
                     cv::BORDER_REPLICATE);
  }
  cv::Mat image;
  smooth.convertTo(image, CV_16SC1);
  // Sobel with a replicated border: outside the pad the image continues as its border sensels, so the
  // border of a pressed pad is not an edge (§9.1.1).
  cv::Mat dx, dy;
  cv::Sobel(image, dx, CV_16S, 1, 0, params.sobel_aperture, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(image, dy, CV_16S, 0, 1, params.sobel_aperture, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Mat canny;
  cv::Canny(dx, dy, canny, params.canny_low * kScale, params.canny_high * kScale, true);

  auto in_contact = [&](int r, int c) { return compression[static_cast<std::size_t>(g.index(r, c))] > 0.0; };
  // dx is the derivative along columns (image x), dy along rows.
  auto gradient = [&](int r, int c) {
    return Eigen::Vector2d(dy.at<short>(r, c), dx.at<short>(r, c));  // (d/drow, d/dcol)
  };

  // Step 3: an edge sensel out of contact hands the edge to its contact neighbours up its gradient.
  std::vector<unsigned char> mask(n, 0);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      if (!canny.at<unsigned char>(r, c)) continue;
      if (in_contact(r, c)) {
        mask[static_cast<std::size_t>(g.index(r, c))] = 1;
        continue;
      }
      const Eigen::Vector2d grad = gradient(r, c);
      if (grad.norm() <= 0.0) continue;
      for (int k = 0; k < 8; ++k) {
        const int rr = r + kDr[k], cc = c + kDc[k];
        const Eigen::Vector2d step(kDr[k], kDc[k]);
        if (g.inside(rr, cc) && in_contact(rr, cc) && step.normalized().dot(grad.normalized()) > kUphillCos)
          mask[static_cast<std::size_t>(g.index(rr, cc))] = 1;
      }
    }
  }
  thin(mask, g);

  // Step 4: 8-connected components.
  std::vector<int> label(n, -1);
  std::vector<TactileEdge2d> edges;
  for (std::size_t start = 0; start < n; ++start) {
    if (!mask[start] || label[start] >= 0) continue;
    std::vector<int> component;
    std::vector<int> stack = {static_cast<int>(start)};
    label[start] = 0;
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      component.push_back(j);
      for (int k = 0; k < 8; ++k) {
        const int rr = j / g.cols + kDr[k], cc = j % g.cols + kDc[k];
        if (!g.inside(rr, cc)) continue;
        const std::size_t q = static_cast<std::size_t>(g.index(rr, cc));
        if (mask[q] && label[q] < 0) {
          label[q] = 0;
          stack.push_back(static_cast<int>(q));
        }
      }
    }
    if (static_cast<int>(component.size()) < params.min_edge_sensels) continue;

    TactileEdge2d edge;
    std::vector<int> ends;
    for (int j : component)
      if (neighbour_count(mask, g, j / g.cols, j % g.cols) == 1) ends.push_back(j);
    std::sort(ends.begin(), ends.end());

    // Breadth-first order from the first end point (or the smallest sensel of a closed edge).
    std::sort(component.begin(), component.end());
    const int first = ends.empty() ? component.front() : ends.front();
    std::unordered_map<int, bool> seen;
    std::vector<int> queue = {first};
    seen[first] = true;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int j = queue[head];
      for (int k = 0; k < 8; ++k) {
        const int rr = j / g.cols + kDr[k], cc = j % g.cols + kDc[k];
        if (!g.inside(rr, cc) || !mask[static_cast<std::size_t>(g.index(rr, cc))]) continue;
        const int q = g.index(rr, cc);
        if (!seen[q]) {
          seen[q] = true;
          queue.push_back(q);
        }
      }
    }
    edge.sensels = queue;

    // Step 5: end point directions from the mask of edge sensels around each end point.
    for (int e : ends) {
      const int er = e / g.cols, ec = e % g.cols;
      const Eigen::Vector2d pe = layout.sensel_xy[static_cast<std::size_t>(e)];
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      int count = 0;
      for (int j : component) {
        const int r = j / g.cols, c = j % g.cols;
        if (j == e || std::abs(r - er) > params.direction_mask || std::abs(c - ec) > params.direction_mask)
          continue;
        mean += layout.sensel_xy[static_cast<std::size_t>(j)];
        ++count;
      }
      EdgeEndPoint2d end;
      end.sensel = e;
      end.on_border = er <= 1 || ec <= 1 || er >= g.rows - 2 || ec >= g.cols - 2;
      if (count > 0) {
        // The mask filter: principal axis of the edge sensels in the mask (with the end point itself),
        // signed from their mean towards the end point.
        mean = (mean + pe) / (count + 1);
        Eigen::Matrix2d scatter = (pe - mean) * (pe - mean).transpose();
        for (int j : component) {
          const int r = j / g.cols, c = j % g.cols;
          if (j == e || std::abs(r - er) > params.direction_mask || std::abs(c - ec) > params.direction_mask)
            continue;
          const Eigen::Vector2d d = layout.sensel_xy[static_cast<std::size_t>(j)] - mean;
          scatter += d * d.transpose();
        }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
        Eigen::Vector2d dir = eig.eigenvectors().col(1).normalized();
        if (dir.dot(pe - mean) < 0.0) dir = -dir;
        end.direction = dir;
      }
      edge.end_points.push_back(end);
    }
    edges.push_back(std::move(edge));
  }
  return edges;
}

std::vector<TactileEdge2d> detect_edges(const TactileImage& image, const SensorLayout& layout,
                                        const EdgeDetectionParams& params) {
  return detect_edges(compression_image(image, layout, params.contact_threshold), layout, params);
}

std::vector<TactileEdge3d> edges_to_world(const std::vector<TactileEdge2d>& edges, const TactileImage& image,
                                          const SensorLayout& layout, const SensorModelParams& model,
                                          unsigned long long noise_seed) {
  std::unordered_map<int, Eigen::Vector3d> local;
  for (const ContactPoint& p : contact_points_local(image, layout, model, noise_seed))
    local.emplace(p.sensel, p.p_sensor);
  const Eigen::Matrix3d R = image.T_world_sensor.linear();
  std::vector<TactileEdge3d> out;
  for (const TactileEdge2d& edge : edges) {
    TactileEdge3d e3;
    for (int j : edge.sensels) {
      const auto it = local.find(j);
      if (it == local.end()) continue;
      e3.sensels.push_back(j);
      e3.points.push_back(image.T_world_sensor * it->second);  // Eq 3.3
    }
    if (e3.points.empty()) continue;
    for (const EdgeEndPoint2d& end : edge.end_points) {
      const auto it = local.find(end.sensel);
      if (it == local.end()) continue;
      EdgeEndPoint3d e;
      e.sensel = end.sensel;
      e.position = image.T_world_sensor * it->second;                                // Eq 3.3
      e.direction = R * Eigen::Vector3d(end.direction.x(), end.direction.y(), 0.0);  // Eq 3.3, rotation only
      e.on_border = end.on_border;
      e3.end_points.push_back(e);
    }
    out.push_back(std::move(e3));
  }
  return out;
}

}  // namespace haptoscope::sensor
