// RayCaster (BVH) against the brute-force reference on thousands of random rays.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "core/common/rng.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::sim {
namespace {

Eigen::Vector3d random_unit(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(n(rng), n(rng), n(rng));
  } while (v.norm() < 1e-9);
  return v.normalized();
}

Mesh triangle_soup(int count, std::uint64_t seed) {
  Rng rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1), small(-0.02, 0.02);
  Mesh m;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) m.vertices.push_back(c + Eigen::Vector3d(small(rng), small(rng), small(rng)));
    m.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
  }
  return m;
}

struct Case {
  std::string name;
  Mesh mesh;
};

class RayCasterVsBruteForce : public ::testing::TestWithParam<int> {
 protected:
  static Case make_case(int which) {
    switch (which) {
      case 0:
        return {"icosphere", make_icosphere(0.05, 3)};
      case 1:
        return {"soup", triangle_soup(1500, 7)};
      default:
        return {"cube", make_box(Eigen::Vector3d(0.1, 0.06, 0.04))};
    }
  }
};

TEST_P(RayCasterVsBruteForce, SameClosestHitOnRandomRays) {
  const Case c = make_case(GetParam());
  const RayCaster caster(c.mesh);
  Rng rng(42 + static_cast<std::uint64_t>(GetParam()));
  std::uniform_real_distribution<double> box(-0.12, 0.12);
  int hits = 0, misses = 0, tie_diffs = 0;
  for (int i = 0; i < 4000; ++i) {
    // Half the rays start outside towards the object, half start inside (hits from behind).
    Eigen::Vector3d origin;
    Eigen::Vector3d target(box(rng), box(rng), box(rng));
    if (i % 2 == 0) {
      origin = 0.4 * random_unit(rng);
    } else {
      origin = Eigen::Vector3d(box(rng), box(rng), box(rng)) * 0.3;
      target = origin + random_unit(rng);
    }
    const Eigen::Vector3d dir = (target - origin).normalized();
    const double t_max = (i % 5 == 0) ? 0.3 : std::numeric_limits<double>::infinity();
    const double t_min = (i % 7 == 0) ? 0.01 : 0.0;
    const auto fast = caster.cast(origin, dir, t_max, t_min);
    const auto slow = cast_brute_force(c.mesh, origin, dir, t_max, t_min);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << c.name << " ray " << i;
    EXPECT_EQ(caster.occluded(origin, dir, t_max, t_min), slow.has_value()) << c.name << " ray " << i;
    if (!slow) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_NEAR(fast->t, slow->t, 1e-9 * slow->t) << c.name << " ray " << i;
    EXPECT_GT(fast->t, t_min);
    EXPECT_LE(fast->t, t_max);
    if (fast->triangle != slow->triangle) {
      // Only acceptable on ties (a ray through a shared edge or vertex).
      ++tie_diffs;
      EXPECT_EQ(fast->t, slow->t) << c.name << " ray " << i;
    }
    EXPECT_NEAR(fast->normal.norm(), 1.0, 1e-12);
    EXPECT_LT((fast->point - (origin + fast->t * dir)).norm(), 1e-12);
  }
  EXPECT_GT(hits, 500) << c.name;
  EXPECT_GT(misses, 100) << c.name;
  EXPECT_LT(tie_diffs, 20) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Meshes, RayCasterVsBruteForce, ::testing::Values(0, 1, 2));

TEST(RayCaster, CubeFaceHitDistanceAndNormal) {
  const RayCaster caster(make_box(Eigen::Vector3d(0.2, 0.2, 0.2)));
  const auto hit = caster.cast(Eigen::Vector3d(0.01, 0.02, 1.0), Eigen::Vector3d(0, 0, -1));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.9, 1e-15);
  EXPECT_NEAR(hit->normal.z(), 1.0, 1e-15);  // outward-wound top face
  // From inside, the back face of the top is hit, normal still as wound.
  const auto inside = caster.cast(Eigen::Vector3d(0.01, 0.02, 0.0), Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(inside);
  EXPECT_NEAR(inside->t, 0.1, 1e-15);
  EXPECT_NEAR(inside->normal.z(), 1.0, 1e-15);
}

TEST(RayCaster, IntervalIsHalfOpen) {
  const RayCaster caster(make_box(Eigen::Vector3d(0.2, 0.2, 0.2)));
  const Eigen::Vector3d o(0, 0, 1), d(0, 0, -1);
  EXPECT_FALSE(caster.cast(o, d, 0.89));
  EXPECT_TRUE(caster.cast(o, d, 0.9));            // t_max inclusive
  const auto far = caster.cast(o, d, 10.0, 0.9);  // t_min exclusive: the bottom face at 1.1
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->t, 1.1, 1e-15);
  EXPECT_FALSE(caster.occluded(o, d, 0.5));
  EXPECT_TRUE(caster.occluded(o, d, 1.0));
}

TEST(RayCaster, AxisParallelRaysAlongFacesAndEmptyMesh) {
  const RayCaster caster(make_box(Eigen::Vector3d(0.2, 0.2, 0.2)));
  // Direction components exactly zero, origins exactly on the faces' planes, edges and corners.
  for (int axis = 0; axis < 3; ++axis) {
    for (double a : {-0.1, -0.05, 0.0, 0.05, 0.1, 0.1000001}) {
      for (double b : {-0.1, -0.02, 0.0, 0.1}) {
        Eigen::Vector3d o = Eigen::Vector3d::Zero();
        o[(axis + 1) % 3] = a;
        o[(axis + 2) % 3] = b;
        o[axis] = -1.0;
        const Eigen::Vector3d d = Eigen::Vector3d::Unit(axis);
        const auto hit = caster.cast(o, d);
        const auto ref = cast_brute_force(caster.mesh(), o, d);
        ASSERT_EQ(hit.has_value(), ref.has_value()) << axis << " " << a << " " << b;
        if (ref) {
          EXPECT_EQ(hit->t, ref->t);
        }
      }
    }
  }
  const RayCaster empty{Mesh{}};
  EXPECT_FALSE(empty.cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(empty.occluded(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 1.0));
}

TEST(RayCaster, MovedCasterKeepsMesh) {
  RayCaster a(make_icosphere(0.05, 2));
  const RayCaster b(std::move(a));
  EXPECT_EQ(b.mesh().triangles.size(), 320u);
  EXPECT_TRUE(b.cast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)));
}

}  // namespace
}  // namespace haptoscope::sim
