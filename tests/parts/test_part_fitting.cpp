// Part fitting (thesis Algorithms 2, 3; Eq 9.2; Eq 9.3 as decided in METHOD.md §9).

#include <gtest/gtest.h>

#include "core/parts/part_fitting.hpp"
#include "tests/parts/parts_test_util.hpp"

namespace haptoscope::parts {
namespace {

using testing::named_objects;
using testing::plane_patch;

database::PartRecord record(const std::string& object, int index, const geometry::Pose& T_object_part) {
  database::PartRecord r;
  r.object_name = object;
  r.part_index = index;
  r.T_object_part = T_object_part;
  r.dense_points = plane_patch(0.04, 0.02, 0.004);
  r.sparse_points = plane_patch(0.04, 0.02, 0.01);
  r.edge_points = {Eigen::Vector3d(-0.02, 0, 0), Eigen::Vector3d(0.02, 0, 0)};
  r.features.assign(r.sparse_points.size(), features::Fpfh{});
  return r;
}

PartDatabase two_objects() {
  static const database::Database objects = named_objects({"a", "b"});
  std::vector<database::PartRecord> records = {
      record("a", 0, geometry::pose_from_xyz_rpy(0.05, 0, 0, 0, 0, 0)),
      record("a", 1, geometry::pose_from_xyz_rpy(-0.05, 0.01, 0.02, 0.3, 0, 1.0)),
      record("b", 0, geometry::pose_from_xyz_rpy(0, 0.05, 0, 0, 0.5, 0)),
      record("b", 1, geometry::pose_from_xyz_rpy(0, -0.05, 0, 0, 0, 0)),
  };
  auto db = make_part_database(objects, std::move(records));
  EXPECT_TRUE(db) << (db ? "" : db.error().message);
  return std::move(*db);
}

TEST(PartFitting, PlacementErrorsFollowTheDecidedEq93) {
  FittingParams p;
  p.thresh_translation = 0.02;
  p.thresh_rotation = 0.2;
  const geometry::Pose E = geometry::pose_from_xyz_rpy(0.1, 0.2, 0.3, 0.1, 0.2, 0.3);
  EXPECT_DOUBLE_EQ(*placement_errors(E, E, p), 1.0);
  // 1 cm along the part's x: (1 - 0.01 / 0.02) = 0.5, every other factor 1.
  const geometry::Pose A = E * geometry::pose_from_xyz_rpy(0.01, 0, 0, 0, 0, 0);
  EXPECT_NEAR(*placement_errors(E, A, p), 0.5, 1e-9);
  // 0.05 rad about z and 0.005 m along y: (1 - 0.25)(1 - 0.25).
  const geometry::Pose B = E * geometry::pose_from_xyz_rpy(0, 0.005, 0, 0, 0, 0.05);
  EXPECT_NEAR(*placement_errors(E, B, p), 0.75 * 0.75, 1e-9);
  // A dof at or over its threshold: CheckPartPlacement fails.
  EXPECT_FALSE(placement_errors(E, E * geometry::pose_from_xyz_rpy(0, 0, 0.021, 0, 0, 0), p));
  EXPECT_FALSE(placement_errors(E, E * geometry::pose_from_xyz_rpy(0, 0, 0, 0.25, 0, 0), p));
}

TEST(PartFitting, WeightIsEq92) {
  const PartDatabase parts = two_objects();
  std::vector<RegionMatches> regions(2);
  regions[0].points = 100;
  regions[0].matches = {{0, geometry::Pose::Identity(), 1.0, 0.0},
                        {2, geometry::Pose::Identity(), 0.5, std::log(0.5)}};
  regions[1].points = 50;
  regions[1].matches = {{1, geometry::Pose::Identity(), 0.8, std::log(0.8)}};
  ObjectHypothesis h;
  h.object = 0;
  h.parts = {{0, 0, 1.0}, {1, 0, 0.6}};
  // W (relative to the region's best) * pts / max pts * Errors: 1 * 1 * 1 + 1 * 0.5 * 0.6.
  EXPECT_NEAR(hypothesis_weight(h, regions), 1.0 + 0.5 * 0.6, 1e-12);
  h.parts = {{0, 1, 1.0}};
  EXPECT_NEAR(hypothesis_weight(h, regions), 0.5, 1e-12);
}

TEST(PartFitting, RecoversAKnownObjectFromTwoExactParts) {
  const PartDatabase parts = two_objects();
  const geometry::Pose T_world_a = geometry::pose_from_xyz_rpy(0.3, -0.1, 0.2, 0.4, -0.2, 2.0);
  const geometry::Pose T_world_b_wrong = geometry::pose_from_xyz_rpy(-0.2, 0.1, 0.0, 1.0, 0.3, -1.0);
  // Region 0 sees part a#0, region 1 sees part a#1, both matched exactly; each region's list also
  // holds a confusable match of object b (as good or better), whose two parts do not fit together.
  std::vector<RegionMatches> regions(2);
  regions[0].region = 4;
  regions[0].points = 120;
  regions[0].matches = {
      {2, T_world_b_wrong * parts.info[2].T_object_part, 0.95, std::log(0.95)},
      {0, T_world_a * parts.info[0].T_object_part, 0.9, std::log(0.9)},
  };
  regions[1].region = 7;
  regions[1].points = 80;
  regions[1].matches = {
      {3, geometry::pose_from_xyz_rpy(0.5, 0.5, 0.5, 0, 0, 0), 0.92, std::log(0.92)},
      {1, T_world_a * parts.info[1].T_object_part, 0.85, std::log(0.85)},
  };
  const std::vector<ObjectHypothesis> S = fit_parts(regions, parts, FittingParams{}, 17);
  ASSERT_FALSE(S.empty());
  const ObjectHypothesis& top = S.front();
  EXPECT_EQ(top.object, 0);  // a
  ASSERT_EQ(top.parts.size(), 2u);
  const geometry::Pose D = T_world_a.inverse(Eigen::Isometry) * top.T_world_object;
  EXPECT_LT(D.translation().norm(), 1e-9);
  EXPECT_LT(geometry::rotation_angle(D.linear()), 1e-6);
  // Eq 9.2 of the two exact parts: W (0.9 / 0.95) * 1 * 1 + W (0.85 / 0.92) * (80 / 120) * 1.
  EXPECT_NEAR(top.weight, 0.9 / 0.95 + (0.85 / 0.92) * (80.0 / 120.0), 1e-9);
  // No hypothesis of b holds two parts (their poses disagree).
  for (const ObjectHypothesis& h : S)
    if (h.object == 1) {
      EXPECT_EQ(h.parts.size(), 1u);
    }
  // Deterministic in the seed.
  const std::vector<ObjectHypothesis> again = fit_parts(regions, parts, FittingParams{}, 17);
  ASSERT_EQ(again.size(), S.size());
  for (std::size_t i = 0; i < S.size(); ++i) EXPECT_EQ(again[i].weight, S[i].weight);
}

TEST(PartFitting, NextPointLiesOnAPartTheTopHypothesisLacks) {
  const PartDatabase parts = two_objects();
  const geometry::Pose T_world_a = geometry::pose_from_xyz_rpy(0.3, -0.1, 0.2, 0.4, -0.2, 2.0);
  std::vector<RegionMatches> regions(1);
  regions[0].points = 50;
  regions[0].matches = {{0, T_world_a * parts.info[0].T_object_part, 0.9, std::log(0.9)}};
  ObjectHypothesis top;
  top.object = 0;
  top.T_world_object = T_world_a;
  top.parts = {{0, 0, 1.0}};
  const auto p = next_point(top, regions, parts, 3);
  ASSERT_TRUE(p);
  // The point is on part a#1 at its expected place: in a#1's frame it lies on its plane patch.
  const Eigen::Vector3d local = (T_world_a * parts.info[1].T_object_part).inverse(Eigen::Isometry) * *p;
  EXPECT_NEAR(local.z(), 0.0, 1e-9);
  EXPECT_LE(std::abs(local.x()), 0.02 + 1e-9);
  // With both parts contained there is nothing left to explore.
  regions.push_back({1, 40, {{1, T_world_a * parts.info[1].T_object_part, 0.9, std::log(0.9)}}});
  top.parts.push_back({1, 0, 1.0});
  EXPECT_FALSE(next_point(top, regions, parts, 3));
}

}  // namespace
}  // namespace haptoscope::parts
