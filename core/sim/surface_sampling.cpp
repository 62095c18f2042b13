#include "core/sim/surface_sampling.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <random>

namespace haptoscope::sim {

SurfaceSampler::SurfaceSampler(const Mesh& mesh) : mesh_(mesh) {
  cumulative_.reserve(mesh.triangles.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    sum += triangle_area(mesh, i);
    cumulative_.push_back(sum);
  }
  total_area_ = sum;
}

SurfaceSample SurfaceSampler::sample(Rng& rng) const {
  assert(!empty());
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double pick = u01(rng) * total_area_;
  // First triangle whose cumulative area exceeds the pick (zero-area triangles are never chosen).
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), pick);
  const auto tri = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
      it - cumulative_.begin(), static_cast<std::ptrdiff_t>(cumulative_.size()) - 1));
  const Eigen::Vector3i& f = mesh_.triangles[tri];
  const Eigen::Vector3d& a = mesh_.vertices[static_cast<std::size_t>(f[0])];
  const Eigen::Vector3d& b = mesh_.vertices[static_cast<std::size_t>(f[1])];
  const Eigen::Vector3d& c = mesh_.vertices[static_cast<std::size_t>(f[2])];
  // Uniform barycentric point: sqrt trick (Osada et al. 2002).
  const double r1 = std::sqrt(u01(rng)), r2 = u01(rng);
  SurfaceSample s;
  s.point = (1.0 - r1) * a + r1 * (1.0 - r2) * b + r1 * r2 * c;
  s.normal = (b - a).cross(c - a).normalized();
  s.triangle = static_cast<int>(tri);
  return s;
}

std::vector<SurfaceSample> sample_surface(const Mesh& mesh, std::size_t count, Rng& rng) {
  const SurfaceSampler sampler(mesh);
  std::vector<SurfaceSample> out;
  if (sampler.empty()) return out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(sampler.sample(rng));
  return out;
}

}  // namespace haptoscope::sim
