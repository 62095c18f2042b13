#pragma once
// Area-weighted random points on a mesh surface, with the triangle's normal (as wound).

#include <Eigen/Core>
#include <vector>

#include "core/common/rng.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::sim {

struct SurfaceSample {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  // unit geometric normal of the triangle, outward for CCW winding
  int triangle = -1;
};

// Precomputes the cumulative triangle areas once; sample() is O(log triangles).
class SurfaceSampler {
 public:
  explicit SurfaceSampler(const Mesh& mesh);  // keeps a reference: the mesh must outlive the sampler
  [[nodiscard]] bool empty() const { return total_area_ <= 0.0; }
  [[nodiscard]] double total_area() const { return total_area_; }
  // Uniform over the surface area; requires !empty().
  [[nodiscard]] SurfaceSample sample(Rng& rng) const;

 private:
  const Mesh& mesh_;
  std::vector<double> cumulative_;  // cumulative_[i] = area of triangles 0..i
  double total_area_ = 0.0;
};

// `count` independent samples (empty when the mesh has no area).
[[nodiscard]] std::vector<SurfaceSample> sample_surface(const Mesh& mesh, std::size_t count, Rng& rng);

}  // namespace haptoscope::sim
