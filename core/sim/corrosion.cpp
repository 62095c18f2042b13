#include "core/sim/corrosion.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "core/common/rng.hpp"
#include "core/sim/surface_sampling.hpp"

namespace haptoscope::sim {

namespace {

Eigen::Vector3d normal_of(const Mesh& m, const Eigen::Vector3i& t) {
  const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
  return (m.vertices[static_cast<std::size_t>(t[1])] - a)
      .cross(m.vertices[static_cast<std::size_t>(t[2])] - a);
}

// Regular k x k subdivision of every triangle whose longest edge exceeds max_edge. Points on a shared
// edge stay on that edge, so the surface has no gaps (neighbours may meet in T-junctions).
Mesh subdivide(const Mesh& in, double max_edge, std::size_t max_triangles) {
  Mesh out;
  out.vertices.reserve(in.vertices.size());
  std::size_t estimate = 0;
  std::vector<int> k_of(in.triangles.size(), 1);
  for (std::size_t i = 0; i < in.triangles.size(); ++i) {
    const Eigen::Vector3i& t = in.triangles[i];
    double longest = 0.0;
    for (int e = 0; e < 3; ++e) {
      longest = std::max(longest, (in.vertices[static_cast<std::size_t>(t[e])] -
                                   in.vertices[static_cast<std::size_t>(t[(e + 1) % 3])])
                                      .norm());
    }
    k_of[i] = std::max(1, static_cast<int>(std::ceil(longest / max_edge)));
    estimate += static_cast<std::size_t>(k_of[i]) * static_cast<std::size_t>(k_of[i]);
  }
  if (estimate > max_triangles) {  // too fine: scale the subdivision down uniformly
    const double f = std::sqrt(static_cast<double>(max_triangles) / static_cast<double>(estimate));
    for (int& k : k_of) k = std::max(1, static_cast<int>(k * f));
  }
  for (std::size_t i = 0; i < in.triangles.size(); ++i) {
    const Eigen::Vector3i& t = in.triangles[i];
    const Eigen::Vector3d& a = in.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = in.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = in.vertices[static_cast<std::size_t>(t[2])];
    const int k = k_of[i];
    const int base = static_cast<int>(out.vertices.size());
    // Grid vertex (r, s) with r + s <= k at a + r/k (b - a) + s/k (c - a); row-major by r.
    auto id = [&](int r, int s) { return base + r * (k + 1) - r * (r - 1) / 2 + s; };
    for (int r = 0; r <= k; ++r) {
      for (int s = 0; s <= k - r; ++s) {
        out.vertices.push_back(a + (static_cast<double>(r) / k) * (b - a) +
                               (static_cast<double>(s) / k) * (c - a));
      }
    }
    for (int r = 0; r < k; ++r) {
      for (int s = 0; s < k - r; ++s) {
        out.triangles.emplace_back(id(r, s), id(r + 1, s), id(r, s + 1));
        if (s + 1 < k - r) out.triangles.emplace_back(id(r + 1, s), id(r + 1, s + 1), id(r, s + 1));
      }
    }
  }
  weld_vertices(out);
  return out;
}

}  // namespace

std::vector<Eigen::Vector2i> sharp_edges(const Mesh& mesh, double angle_deg) {
  std::map<std::pair<int, int>, std::vector<int>> adjacency;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      adjacency[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(i));
    }
  }
  const double cos_limit = std::cos(angle_deg * M_PI / 180.0);
  std::vector<Eigen::Vector2i> sharp;
  for (const auto& [edge, tris] : adjacency) {
    bool is_sharp = tris.size() != 2;  // open or non-manifold edges count as sharp
    if (!is_sharp) {
      const Eigen::Vector3d n0 =
          normal_of(mesh, mesh.triangles[static_cast<std::size_t>(tris[0])]).normalized();
      const Eigen::Vector3d n1 =
          normal_of(mesh, mesh.triangles[static_cast<std::size_t>(tris[1])]).normalized();
      is_sharp = n0.dot(n1) < cos_limit;  // angle between the faces' normals
    }
    if (is_sharp) sharp.emplace_back(edge.first, edge.second);
  }
  return sharp;
}

Mesh corrode(const Mesh& input, const CorrosionParams& params, std::uint64_t seed) {
  Mesh welded = input;
  weld_vertices(welded);
  if (welded.triangles.empty() || !(params.patch_radius > 0.0)) return welded;
  Rng rng(mix64(seed ^ 0xC022051011ull));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);

  // Patch centres and radii.
  std::vector<std::pair<Eigen::Vector3d, double>> patches;
  auto radius = [&] { return params.patch_radius * (1.0 - params.radius_jitter * u01(rng)); };
  const std::vector<Eigen::Vector2i> sharp = sharp_edges(welded, params.sharp_angle_deg);
  std::vector<double> cumulative;
  double length = 0.0;
  for (const auto& e : sharp) {
    length +=
        (welded.vertices[static_cast<std::size_t>(e[0])] - welded.vertices[static_cast<std::size_t>(e[1])])
            .norm();
    cumulative.push_back(length);
  }
  if (length > 0.0) {
    // Each patch covers about one diameter of edge length.
    const auto count =
        static_cast<std::size_t>(std::ceil(params.edge_share * length / (2.0 * params.patch_radius)));
    for (std::size_t i = 0; i < count; ++i) {
      const double pick = u01(rng) * length;
      const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
      const auto& e = sharp[static_cast<std::size_t>(
          std::min<std::ptrdiff_t>(it - cumulative.begin(), static_cast<std::ptrdiff_t>(sharp.size()) - 1))];
      const Eigen::Vector3d& a = welded.vertices[static_cast<std::size_t>(e[0])];
      const Eigen::Vector3d& b = welded.vertices[static_cast<std::size_t>(e[1])];
      const Eigen::Vector3d on_edge = a + u01(rng) * (b - a);
      const Eigen::Vector3d jitter = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
      patches.emplace_back(on_edge + params.centre_offset * params.patch_radius * u01(rng) * jitter,
                           radius());
    }
  } else {
    // No sharp edges: patches anywhere, about smooth_area_share of the area.
    const SurfaceSampler sampler(welded);
    const double disk = M_PI * params.patch_radius * params.patch_radius;
    const auto count = static_cast<std::size_t>(
        std::max(1.0, std::round(params.smooth_area_share * sampler.total_area() / disk)));
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Vector3d c = sampler.sample(rng).point;
      patches.emplace_back(c, radius());
    }
  }

  // Round patches need triangles small compared with the radius.
  Mesh fine = subdivide(welded, params.patch_radius / 2.0, params.max_triangles);
  Mesh out;
  out.vertices = std::move(fine.vertices);
  for (const auto& t : fine.triangles) {
    const Eigen::Vector3d centroid =
        (out.vertices[static_cast<std::size_t>(t[0])] + out.vertices[static_cast<std::size_t>(t[1])] +
         out.vertices[static_cast<std::size_t>(t[2])]) /
        3.0;
    const bool removed = std::any_of(patches.begin(), patches.end(), [&](const auto& p) {
      return (centroid - p.first).squaredNorm() < p.second * p.second;
    });
    if (!removed) out.triangles.push_back(t);
  }
  weld_vertices(out);  // drops vertices of removed triangles
  return out;
}

}  // namespace haptoscope::sim
