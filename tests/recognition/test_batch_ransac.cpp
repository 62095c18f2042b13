// Batch RANSAC (METHOD.md §4): object and pose on noiseless inputs, partial inputs, determinism,
// cancellation, degenerate inputs. A three-object database is built once per suite in memory.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <future>
#include <numbers>
#include <random>
#include <set>

#include "core/database/object_model.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/icp.hpp"
#include "core/sim/mesh_primitives.hpp"

namespace haptoscope::recognition {
namespace {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

sim::Mesh translated(sim::Mesh m, const Vec3& t) {
  for (auto& v : m.vertices) v += t;
  return m;
}

// Three boxes along x, y and z of different lengths: no rotational symmetry, so the pose is unique.
sim::Mesh make_blocks() {
  sim::Mesh m = sim::make_box({0.08, 0.03, 0.03});
  sim::append_mesh(m, translated(sim::make_box({0.03, 0.05, 0.03}), {-0.025, 0.04, 0.0}));
  sim::append_mesh(m, translated(sim::make_box({0.03, 0.03, 0.035}), {0.025, 0.0, 0.0325}));
  return m;
}

// A closed cylinder (radius r, height h, axis z) with a box handle: a mug-like shape.
sim::Mesh make_mug(double r = 0.03, double h = 0.08, int segments = 32) {
  sim::Mesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), -h / 2);
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), h / 2);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, -h / 2);
  m.vertices.emplace_back(0.0, 0.0, h / 2);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    m.triangles.emplace_back(b0, b1, t1);
    m.triangles.emplace_back(b0, t1, t0);
    m.triangles.emplace_back(bottom, b1, b0);
    m.triangles.emplace_back(bottom + 1, t0, t1);
  }
  sim::append_mesh(m, translated(sim::make_box({0.03, 0.012, 0.05}), {r + 0.01, 0.0, 0.012}));
  return m;
}

double pose_error(const Cloud& object_points, const Pose& truth, const Pose& estimate) {  // METHOD.md §11
  double sum = 0.0;
  for (const Vec3& p : object_points) sum += (truth * p - estimate * p).norm();
  return sum / static_cast<double>(object_points.size());
}

Pose random_pose(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return geometry::pose_from_xyz_rpy(0.4 + 0.1 * u(rng), 0.1 * u(rng), 0.2 + 0.05 * u(rng), 3.0 * u(rng),
                                     1.5 * u(rng), 3.0 * u(rng));
}

Cloud transformed(const Cloud& c, const Pose& T) {
  Cloud out;
  out.reserve(c.size());
  for (const Vec3& p : c) out.push_back(T * p);
  return out;
}

RecognitionParams fast_params() {
  RecognitionParams p;
  p.num_triplets = 15;
  p.registrations_per_triplet = 50;
  return p;
}

class BatchRansacTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    database::DatabaseParams dp;
    dp.coverage_samples = 10000;
    dp.scan.max_iterations = 32;
    dp.distance_field.threads = 1;
    const std::vector<std::pair<std::string, sim::Mesh>> meshes = {
        {"blocks", make_blocks()}, {"mug", make_mug()}, {"sphere", sim::make_icosphere(0.04, 3)}};
    std::vector<std::future<database::ObjectModel>> models;
    for (std::size_t i = 0; i < meshes.size(); ++i)
      models.push_back(std::async(
          std::launch::async, [&, i] { return database::build_object_model(meshes[i].second, dp, 7 + i); }));
    db_ = new database::Database();
    std::vector<features::Fpfh> all;
    std::vector<features::FeatureRef> refs;
    for (std::size_t i = 0; i < meshes.size(); ++i) {
      database::DatabaseObject o;
      o.info.name = meshes[i].first;
      o.model = models[i].get();
      o.fine_tree = geometry::KdTree(o.model.fine_points);
      for (std::size_t k = 0; k < o.model.features.size(); ++k) {
        all.push_back(o.model.features[k]);
        refs.push_back({static_cast<int>(i), static_cast<int>(k)});
      }
      db_->objects.push_back(std::move(o));
    }
    db_->feature_index = features::FeatureIndex(all, std::move(refs));
  }
  static void TearDownTestSuite() {
    delete db_;
    db_ = nullptr;
  }
  static const database::Database& db() { return *db_; }
  static int index_of(const std::string& name) {
    for (std::size_t i = 0; i < db_->objects.size(); ++i)
      if (db_->objects[i].info.name == name) return static_cast<int>(i);
    return -1;
  }
  // The object's fine cloud at the PC_cum voxel leaf.
  static Cloud object_cloud(const std::string& name) {
    return geometry::voxel_grid_filter(db_->objects[index_of(name)].model.fine_points, 0.005);
  }

  static database::Database* db_;
};
database::Database* BatchRansacTest::db_ = nullptr;

// Batch RANSAC alone registers coarse (5 mm) database points, so its best pose is a few mm off
// (4-10 mm measured over seeds at N = 15, R = 200); "Batch RANSAC + ICP" (§6.1.3) closes the rest.
TEST_F(BatchRansacTest, FindsObjectAndPoseOnFullObjectInput) {
  const int blocks = index_of("blocks");
  const Cloud& model = db().objects[blocks].model.fine_points;
  for (const std::uint64_t seed : {11u, 2u, 3u}) {
    const Pose truth = random_pose(seed);
    const Cloud input = transformed(model, truth);
    const Cloud free;
    BatchRansacStats stats;
    RecognitionParams params = fast_params();
    params.registrations_per_triplet = 200;  // the thesis R: at R = 50 a near-miss pose can win
    const auto hyps = batch_ransac({input, free}, db(), params, seed, nullptr, &stats);
    ASSERT_FALSE(hyps.empty()) << stats.message;
    EXPECT_EQ(stats.triplets_sampled, 15);
    EXPECT_EQ(stats.triplets_processed, 15);
    EXPECT_EQ(stats.registrations + stats.failed_registrations, 15 * 200);
    EXPECT_EQ(static_cast<int>(hyps.size()), stats.registrations);
    for (std::size_t i = 1; i < hyps.size(); ++i) EXPECT_FALSE(ranks_before(hyps[i], hyps[i - 1]));

    const Hypothesis& best = hyps.front();
    ASSERT_EQ(best.object, blocks) << "seed " << seed;
    EXPECT_EQ(best.origin, HypothesisOrigin::ransac);
    EXPECT_EQ(best.id, static_cast<std::int64_t>(best.triplet) * 200 + best.sample);
    EXPECT_LT(pose_error(model, truth, best.T_world_object), 0.015) << "seed " << seed;
    const IcpResult refined =
        align_icp(input, db().objects[blocks].fine_tree, best.T_world_object, icp_params(params));
    EXPECT_LT(pose_error(model, truth, refined.T_world_object), 0.005) << "seed " << seed;
  }
}

TEST_F(BatchRansacTest, FindsTheMugAmongTheObjects) {
  const Cloud input = transformed(db().objects[index_of("mug")].model.fine_points, random_pose(21));
  const Cloud free;
  for (const std::uint64_t seed : {1u, 2u}) {
    const auto hyps = batch_ransac({input, free}, db(), fast_params(), seed);
    ASSERT_FALSE(hyps.empty());
    EXPECT_EQ(hyps.front().object, index_of("mug")) << "seed " << seed;
  }
}

TEST_F(BatchRansacTest, PartialPatchRanksRightObjectInTopFew) {
  const Pose truth = random_pose(99);
  const Cloud full = object_cloud("blocks");
  // The points within 5 cm of a corner region: one side of the object, as a few touches would give.
  const Vec3 centre(-0.04, 0.0, 0.0);
  Cloud patch;
  for (const Vec3& p : full)
    if ((p - centre).norm() < 0.06) patch.push_back(truth * p);
  ASSERT_GT(patch.size(), 30u);
  const Cloud free;
  const auto hyps = batch_ransac({patch, free}, db(), fast_params(), 5);
  ASSERT_FALSE(hyps.empty());
  bool found = false;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, hyps.size()); ++i)
    found |= hyps[i].object == index_of("blocks");
  EXPECT_TRUE(found);
}

TEST_F(BatchRansacTest, DeterministicForASeedIndependentOfThreads) {
  const Cloud input = transformed(object_cloud("mug"), random_pose(3));
  const Cloud free;
  RecognitionParams p = fast_params();
  p.registrations_per_triplet = 20;
  const auto a = batch_ransac({input, free}, db(), p, 42, nullptr, nullptr, 2);
  const auto b = batch_ransac({input, free}, db(), p, 42, nullptr, nullptr, 1);
  const auto c = batch_ransac({input, free}, db(), p, 43, nullptr, nullptr, 2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].object, b[i].object);
    EXPECT_EQ(a[i].evaluation.log_weight, b[i].evaluation.log_weight);
    EXPECT_TRUE(a[i].T_world_object.matrix() == b[i].T_world_object.matrix());
  }
  std::set<std::int64_t> ids_a, ids_c;
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; i < std::min(a.size(), c.size()) && !differs; ++i)
    differs = !(a[i].T_world_object.matrix() == c[i].T_world_object.matrix());
  EXPECT_TRUE(differs);
}

TEST_F(BatchRansacTest, CancellationStopsEarly) {
  const Cloud input = transformed(object_cloud("blocks"), random_pose(4));
  const Cloud free;
  std::atomic<bool> cancel{true};
  BatchRansacStats stats;
  const auto hyps = batch_ransac({input, free}, db(), fast_params(), 1, &cancel, &stats);
  EXPECT_TRUE(hyps.empty());
  EXPECT_TRUE(stats.cancelled);
  EXPECT_EQ(stats.triplets_processed, 0);
  EXPECT_EQ(stats.triplets_sampled, 15);
}

TEST_F(BatchRansacTest, TooSmallInputGivesEmptyResult) {
  const Cloud free;
  const Cloud two = {Vec3(0, 0, 0), Vec3(0.05, 0, 0)};
  BatchRansacStats stats;
  EXPECT_TRUE(batch_ransac({two, free}, db(), fast_params(), 1, nullptr, &stats).empty());
  EXPECT_FALSE(stats.message.empty());
  // A 1 cm blob: no triplet pairwise 2 cm apart.
  Cloud blob;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) blob.emplace_back(0.0025 * i, 0.0025 * j, 0.0);
  EXPECT_TRUE(batch_ransac({blob, free}, db(), fast_params(), 1, nullptr, &stats).empty());
  EXPECT_EQ(stats.triplets_sampled, 0);
  EXPECT_FALSE(stats.message.empty());
  const Cloud none;
  EXPECT_TRUE(batch_ransac({none, free}, db(), fast_params(), 1).empty());
}

TEST_F(BatchRansacTest, BoundaryMaskExcludesTripletMembers) {
  const Cloud input = transformed(object_cloud("blocks"), random_pose(8));
  const Cloud free;
  const std::vector<std::uint8_t> all_boundary(input.size(), 1);
  BatchRansacInput in{input, free};
  in.boundary = &all_boundary;
  BatchRansacStats stats;
  EXPECT_TRUE(batch_ransac(in, db(), fast_params(), 1, nullptr, &stats).empty());
  EXPECT_EQ(stats.eligible_points, 0);
}

TEST_F(BatchRansacTest, FreeSpaceEntersTheWeight) {
  const Pose truth = random_pose(12);
  const Cloud input = transformed(object_cloud("blocks"), truth);
  const Cloud free = input;  // free space on the surface: the right pose is penalised (Eq 5.3, 5.4)
  RecognitionParams p = fast_params();
  p.registrations_per_triplet = 10;
  const auto with = batch_ransac({input, free}, db(), p, 2);
  ASSERT_FALSE(with.empty());
  EXPECT_GT(with.front().evaluation.free_points, 0);
  p.use_free_space = false;
  const auto without = batch_ransac({input, free}, db(), p, 2);
  ASSERT_FALSE(without.empty());
  for (const Hypothesis& h : without) EXPECT_EQ(h.evaluation.wt_free, 1.0);
}

}  // namespace
}  // namespace haptoscope::recognition
