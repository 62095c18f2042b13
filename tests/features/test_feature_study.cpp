// Thesis §4.1 feature study: distance matrices, descriptor sizes, FPFH's separation of curvatures,
// determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "core/features/descriptors.hpp"
#include "core/features/feature_study.hpp"

namespace haptoscope::features {
namespace {

// Axis-aligned cube of side s centred at the origin, outward-wound.
SurfaceMesh cube(double s) {
  SurfaceMesh m;
  const double h = 0.5 * s;
  for (int a = 0; a < 3; ++a) {
    for (double sign : {1.0, -1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
      n[a] = sign;
      u[(a + 1) % 3] = 1.0;
      v[(a + 2) % 3] = 1.0;
      if (sign < 0) std::swap(u, v);  // u x v = n: counter-clockwise seen from outside
      const int base = static_cast<int>(m.vertices.size());
      for (const auto& [du, dv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
        m.vertices.push_back(h * (n + du * u + dv * v));
      m.triangles.emplace_back(base, base + 1, base + 2);
      m.triangles.emplace_back(base, base + 2, base + 3);
    }
  }
  return m;
}

// UV sphere of radius r centred at the origin, outward-wound.
SurfaceMesh sphere(double r, int rings = 90, int segments = 180) {
  SurfaceMesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / segments;
      m.vertices.push_back(r * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                               std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  const auto at = [&](int i, int j) { return i * segments + (j % segments); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return m;
}

std::vector<StudyObject> small_set() {
  return {{"cube_5cm", Primitive::cube, cube(0.05)},
          {"sphere_r3", Primitive::sphere, sphere(0.03)},
          {"sphere_r5", Primitive::sphere, sphere(0.05)}};
}

FeatureStudyParams quick_params() {
  FeatureStudyParams p;
  p.points_per_region = 3;
  p.sample_spacing = 0.0015;  // coarser than the study's 1 mm: ~300 neighbours per feature radius
  p.threads = 1;
  return p;
}

std::size_t index_of(const std::vector<StudyRegion>& regions, const std::string& name) {
  for (std::size_t i = 0; i < regions.size(); ++i)
    if (regions[i].name == name) return i;
  ADD_FAILURE() << "no region " << name;
  return 0;
}

const FeatureStudyResult& study_of_small_set() {
  static const FeatureStudyResult result = [] {
    auto r = run_feature_study(small_set(), quick_params());
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? *r : FeatureStudyResult{};
  }();
  return result;
}

TEST(DistanceMatrix, SymmetricWithZeroDiagonalAndEuclidean) {
  const std::vector<std::vector<double>> v = {{0, 0, 0}, {3, 4, 0}, {1, 2, 2}};
  const Eigen::MatrixXd d = distance_matrix(v);
  ASSERT_EQ(d.rows(), 3);
  ASSERT_EQ(d.cols(), 3);
  EXPECT_DOUBLE_EQ(d(0, 1), 5.0);
  EXPECT_DOUBLE_EQ(d(0, 2), 3.0);
  EXPECT_DOUBLE_EQ(d(1, 2), std::sqrt(4.0 + 4.0 + 4.0));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(d(i, i), 0.0);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(d(i, j), d(j, i));
  }
  EXPECT_EQ(nearest_other(d, 0), 2u);
  EXPECT_THROW((void)distance_matrix({{1.0, 2.0}, {1.0}}), std::invalid_argument);
}

TEST(FeatureStudy, RegionsOfTheSmallSet) {
  const FeatureStudyResult& r = study_of_small_set();
  ASSERT_EQ(r.regions.size(), 5u);  // cube face, edge, vertex; two spheres
  EXPECT_EQ(r.regions[0].name, "cube 5cm face");
  EXPECT_EQ(r.regions[1].name, "cube 5cm edge");
  EXPECT_EQ(r.regions[2].name, "cube 5cm vertex");
  EXPECT_EQ(r.regions[3].name, "sphere r3cm");
  EXPECT_EQ(r.regions[4].name, "sphere r5cm");
  for (const StudyRegion& region : r.regions) EXPECT_EQ(region.anchors.size(), 3u) << region.name;
  ASSERT_EQ(r.descriptors.size(), 4u);
}

TEST(FeatureStudy, EveryDistanceMatrixIsSymmetricWithZeroDiagonal) {
  const FeatureStudyResult& r = study_of_small_set();
  for (const DescriptorStudy& s : r.descriptors) {
    const auto n = static_cast<Eigen::Index>(r.regions.size());
    ASSERT_EQ(s.distances.rows(), n);
    ASSERT_EQ(s.distances.cols(), n);
    for (Eigen::Index i = 0; i < n; ++i) {
      EXPECT_EQ(s.distances(i, i), 0.0) << descriptor_name(s.descriptor);
      for (Eigen::Index j = 0; j < n; ++j) {
        EXPECT_EQ(s.distances(i, j), s.distances(j, i)) << descriptor_name(s.descriptor);
        if (i != j) {
          EXPECT_GT(s.distances(i, j), 0.0) << descriptor_name(s.descriptor) << " " << i << "," << j;
        }
      }
    }
  }
}

TEST(FeatureStudy, FpfhSeparatesASmallSphereFromAPlaneMoreThanFromALargerSphere) {
  const FeatureStudyResult& r = study_of_small_set();
  ASSERT_FALSE(r.descriptors.empty());
  const DescriptorStudy& fpfh = r.descriptors[0];
  ASSERT_EQ(fpfh.descriptor, Descriptor::fpfh);
  const auto face = static_cast<Eigen::Index>(index_of(r.regions, "cube 5cm face"));
  const auto s3 = static_cast<Eigen::Index>(index_of(r.regions, "sphere r3cm"));
  const auto s5 = static_cast<Eigen::Index>(index_of(r.regions, "sphere r5cm"));
  EXPECT_GT(fpfh.distances(s3, face), 1.5 * fpfh.distances(s3, s5));
  // The two spheres differ by more than the noise between samples of one sphere.
  EXPECT_GT(fpfh.distances(s3, s5), fpfh.region_spread[static_cast<std::size_t>(s3)]);
}

TEST(FeatureStudy, SameSeedSameMatricesOtherSeedOtherSamples) {
  const FeatureStudyResult& first = study_of_small_set();
  auto again = run_feature_study(small_set(), quick_params());
  ASSERT_TRUE(again.ok());
  FeatureStudyParams other = quick_params();
  other.seed = 2;
  other.threads = 2;
  auto reseeded = run_feature_study(small_set(), other);
  ASSERT_TRUE(reseeded.ok());
  ASSERT_EQ(again->descriptors.size(), first.descriptors.size());
  for (std::size_t d = 0; d < first.descriptors.size(); ++d) {
    EXPECT_EQ(again->descriptors[d].distances, first.descriptors[d].distances)
        << descriptor_name(first.descriptors[d].descriptor);
    EXPECT_EQ(again->descriptors[d].region_means, first.descriptors[d].region_means);
    EXPECT_NE(reseeded->descriptors[d].distances, first.descriptors[d].distances);
  }
  EXPECT_EQ(again->support_points, first.support_points);
}

TEST(FeatureStudy, RejectsAMeshThatIsNotItsPrimitive) {
  SurfaceMesh box = cube(0.05);
  for (Eigen::Vector3d& v : box.vertices) v.z() *= 2.0;
  auto r = run_feature_study({{"tall_box", Primitive::cube, box}}, quick_params());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("tall_box: not a cube"), std::string::npos) << r.error().message;
  auto s = run_feature_study({{"egg", Primitive::sphere, box}}, quick_params());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("egg: not a sphere"), std::string::npos) << s.error().message;
}

TEST(FeatureStudy, CylinderRegionsLieOnTheSurface) {
  // A 48-sided prism standing in for a cylinder of radius 3 cm and height 5 cm.
  SurfaceMesh m;
  const int n = 48;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    m.vertices.emplace_back(0.03 * std::cos(a), 0.03 * std::sin(a), -0.025);
    m.vertices.emplace_back(0.03 * std::cos(a), 0.03 * std::sin(a), 0.025);
  }
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k, b = 2 * ((k + 1) % n);
    m.triangles.emplace_back(a, b, b + 1);
    m.triangles.emplace_back(a, b + 1, a + 1);
  }
  auto regions = study_regions({"cyl", Primitive::cylinder, m}, 7, FeatureStudyParams{});
  ASSERT_TRUE(regions.ok()) << regions.error().message;
  ASSERT_EQ(regions->size(), 3u);
  EXPECT_EQ((*regions)[0].name, "cyl r3cm curved");
  EXPECT_EQ((*regions)[1].name, "cyl r3cm planar");
  EXPECT_EQ((*regions)[2].name, "cyl r3cm edge");
  for (const StudyRegion& r : *regions) {
    EXPECT_EQ(r.object, 7u);
    ASSERT_EQ(r.anchors.size(), 5u);
    for (std::size_t k = 0; k < r.anchors.size(); ++k) {
      const Eigen::Vector3d& p = r.anchors[k];
      const double radial = std::hypot(p.x(), p.y());
      if (r.kind == RegionKind::cylinder_curved) {
        EXPECT_NEAR(radial, 0.03, 1e-4);
        EXPECT_NEAR(p.z(), 0.0, 1e-9);
      } else if (r.kind == RegionKind::cylinder_planar) {
        EXPECT_NEAR(std::abs(p.z()), 0.025, 1e-9);
        EXPECT_LE(radial, 0.03 - 0.015);  // a feature radius away from the rim
      } else {
        EXPECT_NEAR(radial, 0.03, 1e-4);
        EXPECT_NEAR(std::abs(p.z()), 0.025, 1e-9);
      }
      EXPECT_GT(r.outward[k].dot(p), 0.0);
      EXPECT_NEAR(r.outward[k].norm(), 1.0, 1e-12);
    }
  }
}

TEST(Descriptors, DocumentedSizesAndNonTrivialValues) {
  // A dense sphere patch with outward normals; the query is its north pole.
  geometry::Cloud points;
  std::vector<Eigen::Vector3d> normals;
  const int n = 20000;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d d(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    points.push_back(0.05 * d);
    normals.push_back(d);
  }
  const std::vector<int> queries = {0, n / 2};
  EXPECT_EQ(descriptor_size(Descriptor::fpfh), 33);
  EXPECT_EQ(descriptor_size(Descriptor::pfh), 125);
  EXPECT_EQ(descriptor_size(Descriptor::shot), 352);
  EXPECT_EQ(descriptor_size(Descriptor::spin_image), 153);
  for (Descriptor d : kAllDescriptors) {
    const auto f = compute_descriptor(d, points, normals, 0.015, queries, 2);
    ASSERT_EQ(f.size(), queries.size()) << descriptor_name(d);
    for (const auto& v : f) {
      ASSERT_EQ(static_cast<int>(v.size()), descriptor_size(d)) << descriptor_name(d);
      const double sum = std::accumulate(v.begin(), v.end(), 0.0);
      EXPECT_GT(sum, 0.0) << descriptor_name(d);
      if (d == Descriptor::spin_image) {
        EXPECT_NEAR(sum, 1.0, 1e-4);  // PCL normalises the image
      }
      if (d == Descriptor::fpfh) {
        EXPECT_NEAR(sum, 300.0, 0.5);  // three 100 % histograms
      }
    }
  }
  // A query without a valid normal gets zeros, not garbage.
  normals[0] = Eigen::Vector3d::Zero();
  for (Descriptor d : kAllDescriptors) {
    const auto f = compute_descriptor(d, points, normals, 0.015, {0}, 1);
    ASSERT_EQ(f.size(), 1u);
    for (float x : f[0]) EXPECT_EQ(x, 0.0f) << descriptor_name(d);
  }
  EXPECT_THROW((void)compute_descriptor(Descriptor::shot, points, normals, 0.015, {n}),
               std::invalid_argument);
}

TEST(ThesisComparisons, MeansOverTheNamedPairsOverTheMaximum) {
  std::vector<StudyRegion> regions(4);
  regions[0].kind = RegionKind::sphere;
  regions[0].size = 0.03;
  regions[1].kind = RegionKind::sphere;
  regions[1].size = 0.15;
  regions[2].kind = RegionKind::cube_face;
  regions[3].kind = RegionKind::cylinder_planar;
  DescriptorStudy s;
  s.distances = Eigen::MatrixXd::Zero(4, 4);
  const auto set = [&](int i, int j, double v) { s.distances(i, j) = s.distances(j, i) = v; };
  set(0, 1, 2.0);
  set(0, 2, 4.0);
  set(0, 3, 4.0);
  set(1, 2, 1.0);
  set(1, 3, 3.0);
  set(2, 3, 0.5);
  s.region_spread = {0.4, 0.4, 0.4, 0.4};
  const ThesisComparisons c = thesis_comparisons(regions, s);
  EXPECT_DOUBLE_EQ(c.sphere_radii, 0.5);
  EXPECT_DOUBLE_EQ(c.large_sphere_vs_plane, 0.5);  // (1 + 3) / 2 / 4
  EXPECT_DOUBLE_EQ(c.within_region, 0.1);
  EXPECT_TRUE(std::isnan(c.cylinder_edge_radii));
  EXPECT_NEAR(matrix_correlation(s.distances, 3.0 * s.distances), 1.0, 1e-12);
}

}  // namespace
}  // namespace haptoscope::features
