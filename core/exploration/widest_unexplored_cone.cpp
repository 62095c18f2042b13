#include "core/exploration/widest_unexplored_cone.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace haptoscope::exploration {

namespace {

using Dirs = std::vector<Eigen::Vector3d>;

Dirs directions(const geometry::Cloud& points, const Eigen::Vector3d& vertex, double min_distance) {
  Dirs dirs;
  dirs.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - vertex;
    const double n = d.norm();
    if (n > min_distance && std::isfinite(n)) dirs.push_back(d / n);
  }
  return dirs;
}

// Cosine of the angle to the nearest direction (the quantity the WUC axis minimises).
double max_dot(const Dirs& dirs, const Eigen::Vector3d& a) {
  double m = -1.0;
  for (const auto& d : dirs) m = std::max(m, a.dot(d));
  return m;
}

Eigen::Vector3d fibonacci(int i, int n) {
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - (2.0 * i + 1.0) / n;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = golden * i;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// The directions nearest to a (largest dots), at most k, nearest first.
std::vector<int> nearest(const Dirs& dirs, const Eigen::Vector3d& a, int k) {
  std::vector<int> idx(dirs.size());
  std::iota(idx.begin(), idx.end(), 0);
  const auto mid = idx.begin() + std::min<std::ptrdiff_t>(k, static_cast<std::ptrdiff_t>(idx.size()));
  std::partial_sort(idx.begin(), mid, idx.end(), [&](int x, int y) {
    const double dx = a.dot(dirs[static_cast<std::size_t>(x)]), dy = a.dot(dirs[static_cast<std::size_t>(y)]);
    return dx != dy ? dx > dy : x < y;
  });
  idx.erase(mid, idx.end());
  return idx;
}

// Local pattern search on the sphere: moves along 16 tangent directions, halving the step when none
// improves. Then polishes with the exact optimum candidates of a largest empty cap: the circumcentre of
// three nearest directions and the midpoint-away of two.
Eigen::Vector3d refine(const Dirs& dirs, Eigen::Vector3d a, double step, double min_step) {
  double best = max_dot(dirs, a);
  constexpr int kDirections = 16;
  while (step > min_step) {
    const Eigen::Matrix3d R = geometry::frame_with_z_axis(a);
    const Eigen::Vector3d e1 = R.col(0), e2 = R.col(1);
    Eigen::Vector3d best_a = a;
    double best_val = best;
    for (int k = 0; k < kDirections; ++k) {
      const double th = 2.0 * M_PI * k / kDirections;
      const Eigen::Vector3d cand =
          (a * std::cos(step) + (std::cos(th) * e1 + std::sin(th) * e2) * std::sin(step)).normalized();
      const double v = max_dot(dirs, cand);
      if (v < best_val) {
        best_val = v;
        best_a = cand;
      }
    }
    if (best_val < best) {
      best = best_val;
      a = best_a;
    } else {
      step *= 0.5;
    }
  }
  // Polish: the empty cap's centre is equidistant from its 2 or 3 bounding directions.
  const std::vector<int> near = nearest(dirs, a, 4);
  auto consider = [&](Eigen::Vector3d c) {
    if (!(c.norm() > 1e-12)) return;
    c.normalize();
    if (c.dot(a) < 0.0) c = -c;
    const double v = max_dot(dirs, c);
    if (v < best) {
      best = v;
      a = c;
    }
  };
  for (std::size_t i = 0; i < near.size(); ++i) {
    for (std::size_t j = i + 1; j < near.size(); ++j) {
      const Eigen::Vector3d& u = dirs[static_cast<std::size_t>(near[i])];
      const Eigen::Vector3d& v = dirs[static_cast<std::size_t>(near[j])];
      // Equidistant from u and v on the great circle through a: project a onto the bisector plane.
      const Eigen::Vector3d n = (u - v);
      if (n.norm() > 1e-12) consider(a - n.normalized() * n.normalized().dot(a));
      for (std::size_t k = j + 1; k < near.size(); ++k) {
        const Eigen::Vector3d& w = dirs[static_cast<std::size_t>(near[k])];
        consider((v - u).cross(w - u));  // circumcentre direction of the spherical triangle
      }
    }
  }
  return a;
}

}  // namespace

double empty_cone_half_angle(const geometry::Cloud& points, const Eigen::Vector3d& vertex,
                             const Eigen::Vector3d& axis, double min_distance) {
  const Dirs dirs = directions(points, vertex, min_distance);
  if (dirs.empty()) return M_PI;
  return std::acos(std::clamp(max_dot(dirs, axis.normalized()), -1.0, 1.0));
}

Cone widest_unexplored_cone(const geometry::Cloud& points, const Eigen::Vector3d& vertex,
                            const WucParams& params) {
  const Dirs dirs = directions(points, vertex, params.min_distance);
  Cone cone;
  if (dirs.empty()) {
    cone.axis = Eigen::Vector3d::UnitZ();
    cone.half_angle = M_PI;
    return cone;
  }
  const bool one_direction =
      std::all_of(dirs.begin(), dirs.end(), [&](const Eigen::Vector3d& d) { return d == dirs[0]; });
  if (one_direction) {  // every point seen in the same direction: the whole rest of the sphere is empty
    cone.axis = -dirs[0];
    cone.half_angle = M_PI;
    return cone;
  }
  const int n = std::max(params.candidates, 12);
  std::vector<std::pair<double, int>> scored;
  scored.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) scored.emplace_back(max_dot(dirs, fibonacci(i, n)), i);
  const int keep = std::clamp(params.refined, 1, n);
  std::partial_sort(scored.begin(), scored.begin() + keep, scored.end());  // ties by index: deterministic
  const double spacing = std::sqrt(4.0 * M_PI / n);
  double best = 2.0;
  for (int c = 0; c < keep; ++c) {
    const Eigen::Vector3d a =
        refine(dirs, fibonacci(scored[static_cast<std::size_t>(c)].second, n), spacing, params.min_step);
    const double v = max_dot(dirs, a);
    if (v < best) {
      best = v;
      cone.axis = a;
    }
  }
  cone.half_angle = std::acos(std::clamp(best, -1.0, 1.0));
  return cone;
}

WristTarget wuc_wrist_target(const Cone& cone, const Eigen::Vector3d& vertex, double s_objmax) {
  WristTarget t;
  const Eigen::Vector3d axis = cone.axis.normalized();
  t.position = vertex + 2.0 * s_objmax * axis;  // bounding sphere of radius 2 s_objmax (METHOD.md §8)
  t.approach = -axis;
  t.T_world_eef = geometry::Pose::Identity();
  t.T_world_eef.linear() = geometry::frame_with_z_axis(t.approach);
  t.T_world_eef.translation() = t.position;
  return t;
}

}  // namespace haptoscope::exploration
