// Area-weighted surface sampling.

#include <gtest/gtest.h>

#include "core/sim/mesh_primitives.hpp"
#include "core/sim/surface_sampling.hpp"

namespace haptoscope::sim {
namespace {

TEST(SurfaceSampling, BoxFacesHitInProportionToArea) {
  const Eigen::Vector3d size(0.1, 0.05, 0.02);
  const Mesh box = make_box(size);
  Rng rng(17);
  const auto samples = sample_surface(box, 60000, rng);
  ASSERT_EQ(samples.size(), 60000u);
  Eigen::Vector3d per_axis = Eigen::Vector3d::Zero();  // samples on the two faces normal to each axis
  for (const auto& s : samples) {
    int axis;
    s.normal.cwiseAbs().maxCoeff(&axis);
    per_axis[axis] += 1;
    EXPECT_NEAR(std::abs(s.point[axis]), size[axis] / 2, 1e-12);  // on the face of its normal
    EXPECT_GT(s.normal.dot(s.point), 0.0);                        // outward
    EXPECT_LE((s.point.cwiseAbs() - size / 2).maxCoeff(), 1e-12);
  }
  const Eigen::Vector3d area(size.y() * size.z(), size.x() * size.z(), size.x() * size.y());
  const Eigen::Vector3d expected = 60000.0 * area / area.sum();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(per_axis[a], expected[a], 5 * std::sqrt(expected[a])) << a;
}

TEST(SurfaceSampling, UniformWithinTriangleAndDeterministic) {
  Mesh tri;
  tri.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  Rng a(5), b(5);
  const auto sa = sample_surface(tri, 20000, a);
  const auto sb = sample_surface(tri, 20000, b);
  int below = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].point, sb[i].point);
    mean += sa[i].point;
    below += sa[i].point.x() + sa[i].point.y() < std::sqrt(0.5);  // half the area lies below this line
  }
  mean /= static_cast<double>(sa.size());
  EXPECT_NEAR(mean.x(), 1.0 / 3, 0.01);  // centroid
  EXPECT_NEAR(mean.y(), 1.0 / 3, 0.01);
  EXPECT_NEAR(below, 10000, 300);
  EXPECT_TRUE(sample_surface(Mesh{}, 10, a).empty());
}

}  // namespace
}  // namespace haptoscope::sim
