// The region filters' geometric search (core/parts/part_ransac.hpp): point-pair angles, the sparse
// normals a part database gets from its objects, recovery of a known part pose from its own points
// against a confusable flat part, determinism, and the parts' `--set` names.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/parts/part_database.hpp"
#include "core/parts/part_ransac.hpp"
#include "core/parts/region_truth.hpp"

namespace haptoscope::parts {
namespace {

constexpr double kPi = std::numbers::pi;

// Points of a plane patch every `step`: origin + i u + j v for i, j in [0, n), with normal `n`.
void add_patch(geometry::Cloud& points, std::vector<Eigen::Vector3d>& normals, const Eigen::Vector3d& origin,
               const Eigen::Vector3d& u, const Eigen::Vector3d& v, int nu, int nv, double step,
               const Eigen::Vector3d& n) {
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      points.push_back(origin + step * i * u + step * j * v);
      normals.push_back(n);
    }
}

// An object as the object database holds it: fine (2 mm) and coarse (5 mm) clouds with normals.
using PatchFn = void (*)(geometry::Cloud&, std::vector<Eigen::Vector3d>&, double);
database::DatabaseObject make_object(const std::string& name, PatchFn patches) {
  database::DatabaseObject o;
  o.info.name = name;
  patches(o.model.fine_points, o.model.fine_normals, 0.002);
  patches(o.model.coarse_points, o.model.coarse_normals, 0.005);
  o.model.features.assign(o.model.coarse_points.size(), features::Fpfh{});
  o.info.fine_count = o.model.fine_points.size();
  o.info.coarse_count = o.model.coarse_points.size();
  o.fine_tree = geometry::KdTree(o.model.fine_points);
  return o;
}

// A 90-degree edge: the top face z = 0 (x in [0, 4 cm], normal +z) and the side face x = 0 (z in
// [-4 cm, 0], normal -x), both 4 cm along y.
void corner_patches(geometry::Cloud& p, std::vector<Eigen::Vector3d>& n, double step) {
  const int k = static_cast<int>(std::lround(0.04 / step)) + 1;
  add_patch(p, n, {0, 0, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), k, k, step,
            Eigen::Vector3d::UnitZ());
  add_patch(p, n, {0, 0, -step}, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), k - 1, k, step,
            -Eigen::Vector3d::UnitX());
}
// A flat 8 x 8 cm plate (normal +z): explains the top face of the corner anywhere, not its side.
void flat_patches(geometry::Cloud& p, std::vector<Eigen::Vector3d>& n, double step) {
  const int k = static_cast<int>(std::lround(0.08 / step)) + 1;
  add_patch(p, n, {0, 0, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), k, k, step,
            Eigen::Vector3d::UnitZ());
}

// The object database of the two objects and one part per object: the whole object, at a
// non-identity T_object_part (so the normals must be rotated into the part frame).
struct Scene {
  database::Database objects;
  PartDatabase parts;
  geometry::Pose T_object_part = geometry::Pose::Identity();
};

Scene make_scene() {
  Scene s;
  s.objects.objects.push_back(make_object("corner", corner_patches));
  s.objects.objects.push_back(make_object("flat", flat_patches));
  for (const auto& o : s.objects.objects) s.objects.info.objects.push_back(o.info);
  s.T_object_part.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.T_object_part.translation() = Eigen::Vector3d(0.01, -0.02, 0.005);
  const geometry::Pose T_part_object = s.T_object_part.inverse(Eigen::Isometry);
  std::vector<database::PartRecord> records;
  for (const auto& o : s.objects.objects) {
    database::PartRecord r;
    r.object_name = o.info.name;
    r.T_object_part = s.T_object_part;
    for (const auto& p : o.model.fine_points) r.dense_points.push_back(T_part_object * p);
    for (const auto& p : o.model.coarse_points) r.sparse_points.push_back(T_part_object * p);
    r.edge_points.push_back(r.sparse_points.front());
    r.features = o.model.features;
    records.push_back(std::move(r));
  }
  auto parts = make_part_database(s.objects, std::move(records));
  EXPECT_TRUE(parts.ok());
  s.parts = std::move(*parts);
  return s;
}

recognition::RecognitionParams search_params() {
  recognition::RecognitionParams p = PartsParams{}.filter;
  p.use_free_space = false;
  return p;
}

TEST(PartRansac, PairAnglesAreTheAnalyticAngles) {
  const auto a = pair_angles({0, 0, 0}, Eigen::Vector3d::UnitZ(), {0.02, 0, 0}, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(a[0], kPi / 2, 1e-12);  // n_a . n_b = 0
  EXPECT_NEAR(a[1], kPi / 2, 1e-12);  // n_a . u = 0
  EXPECT_NEAR(a[2], 0.0, 1e-12);      // n_b along u
  const Eigen::Vector3d n45 = Eigen::Vector3d(1, 0, 1).normalized();
  const auto b = pair_angles({0, 0, 0}, n45, {0, 0, -0.03}, -Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(b[0], 3 * kPi / 4, 1e-12);
  EXPECT_NEAR(b[1], 3 * kPi / 4, 1e-12);  // u = -z
  EXPECT_NEAR(b[2], 0.0, 1e-12);
}

TEST(PartRansac, PartsGetTheirObjectsCoarseNormalsInThePartFrame) {
  const Scene s = make_scene();
  ASSERT_EQ(s.parts.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& part = s.parts.parts.objects[k].model;
    const auto& object = s.objects.objects[k].model;
    ASSERT_EQ(part.coarse_normals.size(), part.coarse_points.size());
    for (std::size_t i = 0; i < part.coarse_points.size(); ++i) {
      // Sparse point i is the object's coarse point i (built so): its normal, rotated into the part frame.
      const Eigen::Vector3d expected = s.T_object_part.linear().transpose() * object.coarse_normals[i];
      EXPECT_LT((part.coarse_normals[i] - expected).norm(), 1e-12) << "part " << k << " point " << i;
    }
  }
}

TEST(PartRansac, RecoversAKnownPartPoseAgainstAConfusablePart) {
  const Scene s = make_scene();
  // The region: the corner's coarse points at a known pose, with their normals (the pads' normals).
  geometry::Pose T_world_object = geometry::Pose::Identity();
  T_world_object.linear() =
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  T_world_object.translation() = Eigen::Vector3d(0.1, 0.05, 0.3);
  geometry::Cloud region;
  std::vector<Eigen::Vector3d> normals;
  const auto& corner = s.objects.objects[0].model;
  for (std::size_t i = 0; i < corner.coarse_points.size(); ++i) {
    region.push_back(T_world_object * corner.coarse_points[i]);
    normals.push_back(T_world_object.linear() * corner.coarse_normals[i]);
  }
  const geometry::Cloud no_free;
  PartRansacStats stats;
  const auto hyps = part_ransac({region, normals, no_free, 50}, s.parts.parts, search_params(),
                                PartSearchParams{}, 7, nullptr, &stats);
  ASSERT_FALSE(hyps.empty());
  EXPECT_EQ(stats.triplets, search_params().num_triplets);
  EXPECT_LE(hyps.size(), 50u);
  for (std::size_t i = 1; i < hyps.size(); ++i)
    EXPECT_GE(hyps[i - 1].evaluation.log_weight, hyps[i].evaluation.log_weight);  // best first
  // The top registration is the corner near its true pose: within the search's resolution (candidate
  // pairs match within triplet_dist_tol = 5 mm on a 5 mm grid, so a neighbour of the exact
  // correspondence may win; ICP refines it in the filter). The L has no symmetry, so the rigid pose is
  // compared too.
  EXPECT_EQ(hyps.front().object, 0);
  const geometry::Pose T_true_part = T_world_object * s.T_object_part;
  EXPECT_LT(part_pose_error(s.parts, 0, hyps.front().T_world_object, T_true_part, 1), 0.003);
  const geometry::Pose D = T_true_part.inverse(Eigen::Isometry) * hyps.front().T_world_object;
  EXPECT_LT(D.translation().norm(), 0.006);
  EXPECT_LT(geometry::rotation_angle(D.linear()), 0.15);
  // The flat part's best registration explains the region worse than the corner at the true pose.
  const auto flat = std::find_if(hyps.begin(), hyps.end(), [](const auto& h) { return h.object == 1; });
  if (flat != hyps.end()) {
    EXPECT_LT(flat->evaluation.log_weight, hyps.front().evaluation.log_weight);
  }
}

TEST(PartRansac, SameSeedSameResultOtherSeedOtherDraws) {
  const Scene s = make_scene();
  geometry::Cloud region;
  std::vector<Eigen::Vector3d> normals;
  const auto& corner = s.objects.objects[0].model;
  for (std::size_t i = 0; i < corner.coarse_points.size(); ++i) {
    region.push_back(corner.coarse_points[i] + Eigen::Vector3d(0.0, 0.0, 0.2));
    normals.push_back(corner.coarse_normals[i]);
  }
  const geometry::Cloud no_free;
  const auto a = part_ransac({region, normals, no_free, 0}, s.parts.parts, search_params(), {}, 11);
  const auto b = part_ransac({region, normals, no_free, 0}, s.parts.parts, search_params(), {}, 11);
  const auto c = part_ransac({region, normals, no_free, 0}, s.parts.parts, search_params(), {}, 12);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].object, b[i].object);
    EXPECT_TRUE(a[i].T_world_object.isApprox(b[i].T_world_object, 0.0));
  }
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i)
    differs = !a[i].T_world_object.isApprox(c[i].T_world_object);
  EXPECT_TRUE(differs);
}

TEST(PartRansac, NoNormalsOrTooFewPointsGiveNothing) {
  const Scene s = make_scene();
  const geometry::Cloud no_free;
  const geometry::Cloud two{{0, 0, 0}, {0.05, 0, 0}};
  const std::vector<Eigen::Vector3d> two_n(2, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(part_ransac({two, two_n, no_free, 0}, s.parts.parts, search_params(), {}, 1).empty());
  const geometry::Cloud three{{0, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0}};
  const std::vector<Eigen::Vector3d> zero(3, Eigen::Vector3d::Zero());
  EXPECT_TRUE(part_ransac({three, zero, no_free, 0}, s.parts.parts, search_params(), {}, 1).empty());
}

TEST(PartsParams, SetPartsParamNamesTheSearchAndFallsBackToTheFilter) {
  PartsParams p;
  EXPECT_FALSE(p.search.feature_pruning);
  EXPECT_DOUBLE_EQ(p.filter.d_outlier, 0.01);
  ASSERT_TRUE(set_parts_param(p, "part_feature_pruning=1").ok());
  EXPECT_TRUE(p.search.feature_pruning);
  ASSERT_TRUE(set_parts_param(p, "part_normal_tolerance=0.2").ok());
  EXPECT_DOUBLE_EQ(p.search.normal_tolerance, 0.2);
  ASSERT_TRUE(set_parts_param(p, "d_outlier=0.2").ok());
  EXPECT_DOUBLE_EQ(p.filter.d_outlier, 0.2);
  const PartsParams before = p;
  const auto bad_bool = set_parts_param(p, "part_feature_pruning=maybe");
  ASSERT_FALSE(bad_bool.ok());
  EXPECT_NE(bad_bool.error().message.find("part_feature_pruning"), std::string::npos);
  const auto bad_tol = set_parts_param(p, "part_normal_tolerance=-1");
  ASSERT_FALSE(bad_tol.ok());
  EXPECT_NE(bad_tol.error().message.find("part_normal_tolerance"), std::string::npos);
  EXPECT_FALSE(set_parts_param(p, "part_normal_tolerance=0.2x").ok());
  EXPECT_FALSE(set_parts_param(p, "no_such_parameter=1").ok());
  EXPECT_FALSE(set_parts_param(p, "d_outlier").ok());
  EXPECT_EQ(p.search.feature_pruning, before.search.feature_pruning);
  EXPECT_EQ(p.search.normal_tolerance, before.search.normal_tolerance);
  EXPECT_EQ(p.filter.d_outlier, before.filter.d_outlier);
}

}  // namespace
}  // namespace haptoscope::parts
