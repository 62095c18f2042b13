// Fusion (Eq 3.3, METHOD.md §2): the cumulative cloud against a brute-force voxel filter, earliest
// acquisition step per voxel, invalid steps, pads not used for contact.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

#include "core/geometry/voxel_grid.hpp"
#include "core/mapping/contact_map.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/sensor/sensor_layouts.hpp"

namespace haptoscope::mapping {
namespace {

using geometry::Cloud;
using geometry::Vec3;

bool vec_less(const Vec3& a, const Vec3& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

Cloud sorted(Cloud c) {
  std::sort(c.begin(), c.end(), vec_less);
  return c;
}

TEST(ContactMap, MatchesBruteForceVoxelFilterOfAllRawPoints) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  ContactMap map(0.002);
  Cloud raw;
  // Brute-force earliest step per voxel key.
  std::map<std::tuple<long, long, long>, int> first_step;
  for (int step = 0; step < 6; ++step) {
    Cloud points;
    for (int i = 0; i < 400; ++i) points.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    map.add(points, step);
    raw.insert(raw.end(), points.begin(), points.end());
    for (const Vec3& p : points)
      first_step.try_emplace(
          {static_cast<long>(std::floor(p.x() / 0.002)), static_cast<long>(std::floor(p.y() / 0.002)),
           static_cast<long>(std::floor(p.z() / 0.002))},
          step);
    const Cloud expected = geometry::voxel_grid_filter(raw, 0.002);
    ASSERT_EQ(map.size(), expected.size()) << "step " << step;
    const Cloud got = sorted(map.cloud());
    const Cloud want = sorted(expected);
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_LT((got[i] - want[i]).norm(), 1e-12) << i;
  }
  EXPECT_EQ(map.raw_points(), raw.size());
  ASSERT_EQ(map.acquired_step().size(), map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Vec3& p = map.cloud()[i];
    const auto key = std::make_tuple(static_cast<long>(std::floor(p.x() / 0.002)),
                                     static_cast<long>(std::floor(p.y() / 0.002)),
                                     static_cast<long>(std::floor(p.z() / 0.002)));
    ASSERT_EQ(map.acquired_step()[i], first_step.at(key));
  }
  EXPECT_TRUE(std::is_sorted(map.acquired_step().begin(), map.acquired_step().end()));
}

TEST(ContactMap, PointsInOneVoxelMergeAndKeepTheEarliestStep) {
  ContactMap map(0.01);
  EXPECT_EQ(map.add({Vec3(0.001, 0.001, 0.001), Vec3(0.025, 0.0, 0.0)}, 3), 2);
  EXPECT_EQ(map.add({Vec3(0.009, 0.009, 0.009), Vec3(0.055, 0.0, 0.0)}, 4), 1);
  ASSERT_EQ(map.size(), 3u);
  EXPECT_LT((map.cloud()[0] - Vec3(0.005, 0.005, 0.005)).norm(), 1e-12);  // centroid of both
  EXPECT_EQ(map.acquired_step(), (std::vector<int>{3, 3, 4}));
  // Non-finite points are ignored.
  EXPECT_EQ(map.add({Vec3(std::nan(""), 0.0, 0.0)}, 5), 0);
  EXPECT_EQ(map.size(), 3u);
}

// A 2 x 2 pad at the origin whose sensels all read half compression (contact at z = 2 mm).
session::SensorLayout small_pad(int id, bool used_for_contact) {
  session::SensorLayout l;
  l.id = id;
  l.name = "pad" + std::to_string(id);
  l.rows = 2;
  l.cols = 2;
  l.pitch_row = l.pitch_col = 0.005;
  l.sensel_xy = {{0.0, 0.0}, {0.0, 0.005}, {0.005, 0.0}, {0.005, 0.005}};
  l.gain.assign(4, 1.0);
  l.curve.compression = {0.0, 0.8, 1.0};
  l.curve.signal = {0.0, 0.8, 0.55};
  l.used_for_contact = used_for_contact;
  return l;
}

session::Step touching_step(int index, const Vec3& at, bool valid) {
  session::Step step;
  step.index = index;
  step.valid = valid;
  for (int id = 0; id < 2; ++id) {
    sensor::TactileImage image;
    image.sensor_id = id;
    image.signals.assign(4, 0.5f);
    image.T_world_sensor = geometry::Pose::Identity();
    image.T_world_sensor.translation() = at + Vec3(0.1 * id, 0.0, 0.0);
    step.images.push_back(image);
  }
  step.free_space.points = {Eigen::Vector3f(at.cast<float>() + Eigen::Vector3f(0.0025f, 0.0025f, -0.0475f))};
  return step;
}

TEST(StepContacts, Eq33UsesTheBelievedPadPoseAndOnlyPadsUsedForContact) {
  const std::vector<session::SensorLayout> sensors{small_pad(0, true), small_pad(1, false)};
  const session::Step step = touching_step(0, Vec3(0.1, 0.2, 0.3), true);
  const Cloud contact = step_contact_points(step, sensors, MappingParams{});
  ASSERT_EQ(contact.size(), 4u);
  EXPECT_LT((contact[0] - Vec3(0.1, 0.2, 0.302)).norm(), 1e-9);
  EXPECT_LT((contact[3] - Vec3(0.105, 0.205, 0.302)).norm(), 1e-9);
  EXPECT_EQ(step_contact_points(step, sensors, MappingParams{}, false).size(), 8u);
  MappingParams strict;
  strict.contact_threshold = 0.6;  // 0.5 is no longer a contact
  EXPECT_TRUE(step_contact_points(step, sensors, strict).empty());
}

TEST(SessionMapper, InvalidStepsChangeNoMap) {
  const std::vector<session::SensorLayout> sensors{small_pad(0, true), small_pad(1, false)};
  SessionMapper mapper(sensors);
  const StepMaps s0 = mapper.add(touching_step(0, Vec3(0.0, 0.0, 0.0), true));
  EXPECT_EQ(s0.new_contact_points, 4);
  EXPECT_EQ(s0.cumulative_cloud.size(), 4u);
  const std::size_t leaves = mapper.free_space().leaf_count();
  const StepMaps s1 = mapper.add(touching_step(1, Vec3(0.05, 0.0, 0.0), false));
  EXPECT_FALSE(s1.valid);
  EXPECT_EQ(s1.new_contact_points, 0);
  EXPECT_EQ(s1.cumulative_cloud, s0.cumulative_cloud);
  EXPECT_EQ(s1.free_space_cloud, s0.free_space_cloud);
  EXPECT_EQ(mapper.free_space().leaf_count(), leaves);
  EXPECT_FALSE(mapper.free_space().is_known(Vec3(0.0525, 0.0025, -0.0475)));
  const StepMaps s2 = mapper.add(touching_step(2, Vec3(0.05, 0.0, 0.0), true));
  EXPECT_EQ(s2.cumulative_cloud.size(), 8u);
  EXPECT_EQ(s2.acquired_step, (std::vector<int>{0, 0, 0, 0, 2, 2, 2, 2}));
  EXPECT_TRUE(mapper.free_space().is_free(Vec3(0.0525, 0.0025, -0.0475)));
  // The pad not used for contact still marks its touches occupied.
  EXPECT_TRUE(mapper.free_space().is_occupied(Vec3(0.15, 0.0, 0.002)));

  MappingParams keep_free;
  keep_free.free_space_from_invalid_steps = true;
  SessionMapper other(sensors, keep_free);
  (void)other.add(touching_step(0, Vec3(0.05, 0.0, 0.0), false));
  EXPECT_TRUE(other.contacts().cloud().empty());
  EXPECT_TRUE(other.free_space().is_free(Vec3(0.0525, 0.0025, -0.0475)));
}

}  // namespace
}  // namespace haptoscope::mapping
