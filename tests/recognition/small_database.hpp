#pragma once
// A small in-memory database of three objects (blocks, mug, sphere) for recognition tests, built once
// per test process on first use, and the helpers the tests share (METHOD.md §11 pose error, random
// poses, cloud transforms).

#include <cmath>
#include <future>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/database/database.hpp"
#include "core/database/object_model.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/sim/mesh_primitives.hpp"

namespace haptoscope::recognition::test_support {

using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

inline sim::Mesh translated(sim::Mesh m, const Vec3& t) {
  for (auto& v : m.vertices) v += t;
  return m;
}

// Three boxes along x, y and z of different lengths: no rotational symmetry, so the pose is unique.
inline sim::Mesh make_blocks() {
  sim::Mesh m = sim::make_box({0.08, 0.03, 0.03});
  sim::append_mesh(m, translated(sim::make_box({0.03, 0.05, 0.03}), {-0.025, 0.04, 0.0}));
  sim::append_mesh(m, translated(sim::make_box({0.03, 0.03, 0.035}), {0.025, 0.0, 0.0325}));
  return m;
}

// A closed cylinder (radius r, height h, axis z) with a box handle: a mug-like shape.
inline sim::Mesh make_mug(double r = 0.03, double h = 0.08, int segments = 32) {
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

// METHOD.md §11: mean distance between the object's points at the true and at the estimated pose.
inline double pose_error(const Cloud& object_points, const Pose& truth, const Pose& estimate) {
  double sum = 0.0;
  for (const Vec3& p : object_points) sum += (truth * p - estimate * p).norm();
  return sum / static_cast<double>(object_points.size());
}

inline Pose random_pose(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return geometry::pose_from_xyz_rpy(0.4 + 0.1 * u(rng), 0.1 * u(rng), 0.2 + 0.05 * u(rng), 3.0 * u(rng),
                                     1.5 * u(rng), 3.0 * u(rng));
}

inline Cloud transformed(const Cloud& c, const Pose& T) {
  Cloud out;
  out.reserve(c.size());
  for (const Vec3& p : c) out.push_back(T * p);
  return out;
}

inline RecognitionParams fast_params() {
  RecognitionParams p;
  p.num_triplets = 15;
  p.registrations_per_triplet = 50;
  return p;
}

// The movable method's suites: N = 15 triplets of 200 registrations, np = 20.
inline RecognitionParams movable_params() {
  RecognitionParams p = fast_params();
  p.num_triplets_movable = 15;
  p.registrations_per_triplet = 200;
  p.num_hypotheses = 20;
  return p;
}

// Built on first use (objects in parallel), then shared by every suite of the process.
inline const database::Database& small_database() {
  static const database::Database db = [] {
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
    database::Database out;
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
      out.objects.push_back(std::move(o));
    }
    out.feature_index = features::FeatureIndex(all, std::move(refs));
    return out;
  }();
  return db;
}

inline int index_of(const database::Database& db, const std::string& name) {
  for (std::size_t i = 0; i < db.objects.size(); ++i)
    if (db.objects[i].info.name == name) return static_cast<int>(i);
  return -1;
}

// The object's fine cloud at the PC_cum voxel leaf.
inline Cloud object_cloud(const database::Database& db, const std::string& name, double leaf = 0.005) {
  return geometry::voxel_grid_filter(
      db.objects[static_cast<std::size_t>(index_of(db, name))].model.fine_points, leaf);
}

}  // namespace haptoscope::recognition::test_support
