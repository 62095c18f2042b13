// RayCaster (Embree + double refinement) against the brute-force reference on thousands of random
// rays, and rays exactly through shared edges and vertices (watertightness).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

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
    EXPECT_GT(fast->t, t_min);
    EXPECT_LE(fast->t, t_max);
    if (fast->triangle == slow->triangle) {
      // Embree's float t is refined with the brute force's own double formula: bit-identical.
      EXPECT_EQ(fast->t, slow->t) << c.name << " ray " << i;
    } else {
      // Only acceptable on ties (a ray through a shared edge or vertex), equal up to rounding.
      ++tie_diffs;
      EXPECT_NEAR(fast->t, slow->t, 1e-14 * slow->t) << c.name << " ray " << i;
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
          // Rays along edges and diagonals: the two triangles of a face may tie (a rounding apart).
          EXPECT_NEAR(hit->t, ref->t, 1e-15);
          if (hit->triangle == ref->triangle) {
            EXPECT_EQ(hit->t, ref->t);
          }
        }
      }
    }
  }
  const RayCaster empty{Mesh{}};
  EXPECT_FALSE(empty.cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(empty.occluded(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 1.0));
}

// Unit square [-1, 1]^2 in z = 0 split along the diagonal x == y (counter-clockwise, normal +z).
Mesh two_triangle_square(double half) {
  Mesh m;
  m.vertices = {{-half, -half, 0.0}, {half, -half, 0.0}, {half, half, 0.0}, {-half, half, 0.0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(RayCaster, RayThroughSharedDiagonalEdgeHits) {
  const Mesh square = two_triangle_square(0.01);
  const RayCaster caster(square);
  for (double s : {-0.0075, -0.003, 0.0, 0.0011, 0.005, 0.0099}) {
    // Straight down and oblique, origin chosen so the ray crosses z = 0 exactly at (s, s).
    for (const Eigen::Vector3d& dir :
         {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0.3, -0.2, -1).normalized()}) {
      const Eigen::Vector3d origin = Eigen::Vector3d(s, s, 0.0) - 0.02 * dir;
      const auto ref = cast_brute_force(square, origin, dir);
      ASSERT_TRUE(ref) << "brute force, s = " << s;
      EXPECT_NEAR(ref->t, 0.02, 1e-15);
      const auto hit = caster.cast(origin, dir);
      ASSERT_TRUE(hit) << "caster, s = " << s;
      EXPECT_NEAR(hit->t, 0.02, 1e-15);
      EXPECT_NEAR(hit->normal.z(), 1.0, 1e-15);
      EXPECT_TRUE(caster.occluded(origin, dir, 1.0));
    }
  }
}

TEST(RayCaster, RayThroughSharedVertexOfIcosphereHits) {
  const Mesh sphere = make_icosphere(0.05, 3);
  const RayCaster caster(sphere);
  int tested = 0;
  for (std::size_t i = 0; i < sphere.vertices.size(); i += 7) {
    const Eigen::Vector3d& v = sphere.vertices[i];
    const Eigen::Vector3d dir = -v.normalized();
    const Eigen::Vector3d origin = v - 0.1 * dir;  // outside, aimed through the vertex at the centre
    const auto ref = cast_brute_force(sphere, origin, dir);
    ASSERT_TRUE(ref) << "brute force, vertex " << i;
    EXPECT_NEAR(ref->t, 0.1, 1e-12);
    const auto hit = caster.cast(origin, dir);
    ASSERT_TRUE(hit) << "caster, vertex " << i;
    EXPECT_NEAR(hit->t, ref->t, 1e-12) << "vertex " << i;
    const Eigen::Vector3i& f = sphere.triangles[static_cast<std::size_t>(hit->triangle)];
    EXPECT_TRUE(f[0] == static_cast<int>(i) || f[1] == static_cast<int>(i) || f[2] == static_cast<int>(i))
        << "vertex " << i << " hit triangle " << hit->triangle << " not in its fan";
    ++tested;
  }
  EXPECT_GT(tested, 50);
}

TEST(RayCaster, SenselGridOnTwoTrianglePlaneAllHitAtSameT) {
  // 27 x 12 parallel rays (a pad's sensels, 1.25 mm pitch) onto a 2-triangle plane whose diagonal
  // x == y passes exactly through the 12 sensels with i == j.
  const double pitch = 1.25e-3;
  const Mesh plane = [&] {
    Mesh m;
    const double lo = -pitch, hi = 30 * pitch;
    m.vertices = {{lo, lo, 0.0}, {hi, lo, 0.0}, {hi, hi, 0.0}, {lo, hi, 0.0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
  }();
  const RayCaster caster(plane);
  const Eigen::Vector3d dir(0, 0, -1);
  double t_lo = INFINITY, t_hi = -INFINITY;
  int on_diagonal = 0;
  for (int i = 0; i < 27; ++i) {
    for (int j = 0; j < 12; ++j) {
      const Eigen::Vector3d origin(i * pitch, j * pitch, 0.004);
      const auto hit = caster.cast(origin, dir);
      ASSERT_TRUE(hit) << "sensel " << i << "," << j;
      ASSERT_TRUE(cast_brute_force(plane, origin, dir)) << "brute force, sensel " << i << "," << j;
      t_lo = std::min(t_lo, hit->t);
      t_hi = std::max(t_hi, hit->t);
      on_diagonal += i == j;
    }
  }
  EXPECT_EQ(on_diagonal, 12);
  EXPECT_NEAR(t_lo, 0.004, 1e-15);
  EXPECT_LE(t_hi - t_lo, 1e-15);
}

TEST(RayCaster, IntervalEndsAreExactInDouble) {
  // Embree works in float; the refined t decides the interval (t_min, t_max] in double.
  const RayCaster caster(make_box(Eigen::Vector3d(0.2, 0.2, 0.2)));
  const Eigen::Vector3d o(0.013, -0.027, 1.0), d(0, 0, -1);
  const double t = 1.0 - 0.1;  // the top face, as the brute force computes it
  ASSERT_EQ(cast_brute_force(caster.mesh(), o, d)->t, t);
  EXPECT_TRUE(caster.cast(o, d, t));
  EXPECT_TRUE(caster.occluded(o, d, t));
  EXPECT_FALSE(caster.cast(o, d, std::nextafter(t, 0.0)));
  EXPECT_FALSE(caster.occluded(o, d, std::nextafter(t, 0.0)));
  const auto past = caster.cast(o, d, 10.0, t);  // exclusive: the bottom face
  ASSERT_TRUE(past);
  EXPECT_NEAR(past->t, 1.1, 1e-15);
  const auto at = caster.cast(o, d, 10.0, std::nextafter(t, 0.0));
  ASSERT_TRUE(at);
  EXPECT_EQ(at->t, t);
  EXPECT_FALSE(caster.occluded(o, d, 1.05, t));
  EXPECT_TRUE(caster.occluded(o, d, 1.05, std::nextafter(t, 0.0)));
}

TEST(RayCaster, DegenerateTrianglesAreSkipped) {
  Mesh m = two_triangle_square(0.01);
  m.vertices.emplace_back(0.0, 0.0, 0.005);
  m.triangles.emplace_back(4, 4, 4);  // a point above the square
  m.triangles.emplace_back(0, 2, 0);  // a segment on the diagonal
  m.triangles.emplace_back(0, 1, 2);
  const RayCaster caster(m);
  const auto hit = caster.cast(Eigen::Vector3d(0.002, -0.004, 0.01), Eigen::Vector3d(0, 0, -1));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.01, 1e-15);
  EXPECT_TRUE(hit->triangle == 0 || hit->triangle == 4);
  EXPECT_FALSE(caster.cast(Eigen::Vector3d(0.0, 0.0, 0.001), Eigen::Vector3d(0, 0, 1)));  // the point
  const RayCaster only_degenerate(Mesh{{{0, 0, 0}, {1, 0, 0}}, {{0, 1, 1}}});
  EXPECT_FALSE(only_degenerate.cast(Eigen::Vector3d(0.5, 0, 1), Eigen::Vector3d(0, 0, -1)));
  EXPECT_FALSE(only_degenerate.occluded(Eigen::Vector3d(0.5, 0, 1), Eigen::Vector3d(0, 0, -1), 2.0));
}

TEST(RayCaster, ConcurrentConstQueriesMatchSerial) {
  const Mesh sphere = make_icosphere(0.05, 4);
  const RayCaster caster(sphere);
  Rng rng(99);
  std::vector<Eigen::Vector3d> origins, dirs;
  for (int i = 0; i < 2000; ++i) {
    origins.push_back(0.3 * random_unit(rng));
    dirs.push_back((0.04 * random_unit(rng) - origins.back()).normalized());
  }
  std::vector<double> serial(origins.size());
  for (std::size_t i = 0; i < origins.size(); ++i) {
    const auto hit = caster.cast(origins[i], dirs[i]);
    serial[i] = hit ? hit->t : -1.0;
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      for (std::size_t i = 0; i < origins.size(); ++i) {
        const auto hit = caster.cast(origins[i], dirs[i]);
        if ((hit ? hit->t : -1.0) != serial[i]) ++mismatches[static_cast<std::size_t>(k)];
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) EXPECT_EQ(mismatches[static_cast<std::size_t>(k)], 0) << "thread " << k;
}

TEST(RayCaster, MovedCasterKeepsMesh) {
  RayCaster a(make_icosphere(0.05, 2));
  const RayCaster b(std::move(a));
  EXPECT_EQ(b.mesh().triangles.size(), 320u);
  EXPECT_TRUE(b.cast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)));
  RayCaster c(make_box(Eigen::Vector3d(0.1, 0.1, 0.1)));
  c = RayCaster(make_icosphere(0.05, 1));
  EXPECT_EQ(c.mesh().triangles.size(), 80u);
  const auto hit = c.cast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.95, 1e-3);
}

}  // namespace
}  // namespace haptoscope::sim
