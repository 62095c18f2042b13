// Reachable and raw coverage on meshes with known hidden surface, against the analytic area shares
// (docs/database.md, "Coverage"): a thick-walled cup whose inner walls and floor are visible only
// through its opening, with a closed box buried in its floor; and a box with a second shell 1.5 mm
// under its faces (a doubled wall, as in several Sweet Home 3D meshes).

#include <gtest/gtest.h>

#include <cmath>

#include "core/database/autonomous_scan.hpp"
#include "core/database/coverage.hpp"
#include "core/database/object_model.hpp"
#include "core/database/reachability.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::database {
namespace {

constexpr double cm = 0.01;

// Two triangles a-b-c, a-c-d.
void add_quad(sim::Mesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
              const Eigen::Vector3d& d) {
  const auto i = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {a, b, c, d});
  m.triangles.emplace_back(i, i + 1, i + 2);
  m.triangles.emplace_back(i, i + 2, i + 3);
}

// Axis-aligned rectangle at coordinate `at` on axis `axis`, spanning [lo, hi] on the other two axes.
void add_rect(sim::Mesh& m, int axis, double at, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const auto corner = [&](double a, double b) {
    Eigen::Vector3d p;
    p[axis] = at;
    p[u] = a;
    p[v] = b;
    return p;
  };
  add_quad(m, corner(lo.x(), lo.y()), corner(hi.x(), lo.y()), corner(hi.x(), hi.y()), corner(lo.x(), hi.y()));
}

void append(sim::Mesh& m, const sim::Mesh& part, const Eigen::Vector3d& offset) {
  const auto base = static_cast<int>(m.vertices.size());
  for (const auto& v : part.vertices) m.vertices.push_back(v + offset);
  for (const auto& t : part.triangles) m.triangles.emplace_back(t[0] + base, t[1] + base, t[2] + base);
}

// A closed 8 cm cube-shaped cup: outer faces |x|, |y|, |z| <= 4 cm without the top; a 6 x 6 cm cavity
// from z = 0 up to the open top (depth 4 cm) with a 1 cm rim; the floor is 4 cm thick and holds a
// closed 3 cm box (z from -3.5 to -0.5 cm, 5 mm under the inner floor) that no view can reach.
// Areas (cm^2): outer 5 x 64 = 320, rim 64 - 36 = 28, inner walls 4 x 6 x 4 = 96, inner floor 36
// (480 reachable); buried box 6 x 9 = 54. Reachable share 480 / 534.
sim::Mesh cup_with_buried_box() {
  sim::Mesh m;
  const Eigen::Vector2d o_lo(-4 * cm, -4 * cm), o_hi(4 * cm, 4 * cm);
  add_rect(m, 2, -4 * cm, o_lo, o_hi);  // bottom
  for (int axis : {0, 1})
    for (double s : {-1.0, 1.0}) add_rect(m, axis, s * 4 * cm, o_lo, o_hi);  // outer sides
  // Rim at z = 4 cm: the ring between the outer square and the 6 cm opening.
  add_rect(m, 2, 4 * cm, {-4 * cm, 3 * cm}, {4 * cm, 4 * cm});
  add_rect(m, 2, 4 * cm, {-4 * cm, -4 * cm}, {4 * cm, -3 * cm});
  add_rect(m, 2, 4 * cm, {-4 * cm, -3 * cm}, {-3 * cm, 3 * cm});
  add_rect(m, 2, 4 * cm, {3 * cm, -3 * cm}, {4 * cm, 3 * cm});
  // Inner walls (x = +-3 cm spans (y, z); y = +-3 cm spans (z, x)) and the inner floor.
  for (double s : {-1.0, 1.0}) {
    add_rect(m, 0, s * 3 * cm, {-3 * cm, 0.0}, {3 * cm, 4 * cm});
    add_rect(m, 1, s * 3 * cm, {0.0, -3 * cm}, {4 * cm, 3 * cm});
  }
  add_rect(m, 2, 0.0, {-3 * cm, -3 * cm}, {3 * cm, 3 * cm});
  append(m, sim::make_box({3 * cm, 3 * cm, 3 * cm}), {0.0, 0.0, -2 * cm});
  return m;
}

enum class Region { outside, inner, buried };

Region region_of(const Eigen::Vector3d& p) {
  const double r = std::max(std::abs(p.x()), std::abs(p.y()));
  if (r <= 1.5 * cm + 1e-9 && p.z() < -0.4 * cm && p.z() > -3.6 * cm) return Region::buried;
  if (r <= 3 * cm + 1e-9 && p.z() > -1e-9 && p.z() < 4 * cm - 1e-9) return Region::inner;
  return Region::outside;
}

struct RegionShares {
  double all = 0.0, outside = 0.0, inner = 0.0, buried = 0.0;
};

// Share of the samples of each region with flag 1.
RegionShares shares(const geometry::Cloud& samples, const std::vector<std::uint8_t>& flags) {
  std::size_t n[3] = {0, 0, 0}, hit[3] = {0, 0, 0}, total = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto r = static_cast<std::size_t>(region_of(samples[i]));
    ++n[r];
    hit[r] += flags[i];
    total += flags[i];
  }
  const auto share = [&](std::size_t r) { return n[r] == 0 ? -1.0 : static_cast<double>(hit[r]) / n[r]; };
  return {static_cast<double>(total) / static_cast<double>(samples.size()), share(0), share(1), share(2)};
}

TEST(HiddenSurface, CupInnerWallsAreReachableThroughTheOpeningAndTheBuriedBoxIsNot) {
  const sim::Mesh cup = cup_with_buried_box();
  const DatabaseParams p;
  const std::vector<sim::SurfaceSample> surface = coverage_surface_samples(cup, 20000, 3);
  geometry::Cloud samples;
  for (const auto& s : surface) samples.push_back(s.point);
  const sim::RayCaster caster(cup);
  const Reachability reach(caster, surface, scan_sphere(cup, p.scan), p.reach_viewpoints,
                           p.reach_coarse_viewpoints, p.reach_local_viewpoints, p.reach_tolerance,
                           p.reach_grow_radius);
  const RegionShares s = shares(samples, reach.mask());
  EXPECT_NEAR(s.all, 480.0 / 534.0, 0.01);  // analytic area share
  EXPECT_GE(s.outside, 0.995);
  EXPECT_GE(s.inner, 0.99) << "inner walls and floor, visible only through the opening";
  EXPECT_EQ(s.buried, 0.0);
}

TEST(HiddenSurface, FullScanOfTheCupCoversTheReachableSurfaceAndTheRawFigureIsCapped) {
  const sim::Mesh cup = cup_with_buried_box();
  DatabaseParams p;
  p.coverage_samples = 20000;
  const ObjectModel m = build_object_model(cup, p, 7);
  EXPECT_NEAR(m.reachable, 480.0 / 534.0, 0.01);
  EXPECT_GE(m.coverage_of_reachable, 0.98) << "after " << m.scan_iterations << " scans";
  // The buried box lies >= 5 mm from any visible surface: the raw figure is the reachable share
  // times the coverage of the reachable surface, never more than the reachable share.
  EXPECT_NEAR(m.coverage, m.reachable * m.coverage_of_reachable, 0.005);
  EXPECT_LE(m.coverage, 480.0 / 534.0 + 0.01);
  // Per region, on independent samples against the stored fine cloud.
  const geometry::Cloud samples = coverage_samples(cup, 20000, 99);
  const RegionShares c = shares(samples, covered_samples(samples, geometry::KdTree(m.fine_points), 0.002));
  EXPECT_GE(c.inner, 0.98) << "the inside of the cup, scanned through the opening";
  EXPECT_GE(c.outside, 0.98);
  EXPECT_EQ(c.buried, 0.0);
}

TEST(HiddenSurface, ADoubledWallIsNotReachableButCountsInTheRawFigure) {
  // An 8 cm box with a second closed shell 1.5 mm under its faces (7.7 cm): the inner shell is
  // hidden, however shallow. Analytic reachable share 8^2 / (8^2 + 7.7^2) = 0.5191.
  sim::Mesh m = sim::make_box({8 * cm, 8 * cm, 8 * cm});
  append(m, sim::make_box({7.7 * cm, 7.7 * cm, 7.7 * cm}), Eigen::Vector3d::Zero());
  DatabaseParams p;
  p.coverage_samples = 20000;
  const ObjectModel model = build_object_model(m, p, 5);
  EXPECT_NEAR(model.reachable, 64.0 / (64.0 + 7.7 * 7.7), 0.01);
  EXPECT_GE(model.coverage_of_reachable, 0.98);
  // The inner shell lies within 2 mm of most outer scan points, so the raw figure counts much of it.
  EXPECT_GT(model.coverage, model.reachable + 0.2);
}

}  // namespace
}  // namespace haptoscope::database
