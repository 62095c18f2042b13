// Features and geometry look-ups (METHOD.md §3-§5), each against a baseline in the same run:
//  - FPFH (normals + features, PCL OMP) per 1k points, threads 1 and 2;
//  - DistanceField build for a 20 cm object at 2 mm (131^3 nodes), threads 1 and 2;
//  - DistanceField::distance() vs KdTree::nearest() queries/s (the exact baseline);
//  - FeatureIndex W = 3000 over 45 objects x 2000 FPFH (90k) vs a naive brute force and a nanoflann
//    33-d k-d tree (the structure FeatureIndex decided against).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <nanoflann.hpp>
#include <numbers>
#include <random>

#include "core/features/feature_index.hpp"
#include "core/features/fpfh.hpp"
#include "core/geometry/distance_field.hpp"
#include "core/geometry/kd_tree.hpp"

namespace {

using namespace haptoscope;
using geometry::Cloud;
using geometry::Vec3;

// Ellipsoid surface, Fibonacci-sampled at about `spacing` (semi-axes a, b, c in m).
Cloud ellipsoid(double a, double b, double c, double spacing) {
  const double p = 1.6075;  // Knud Thomsen's surface-area approximation
  const double area = 4.0 * std::numbers::pi *
                      std::pow((std::pow(a * b, p) + std::pow(a * c, p) + std::pow(b * c, p)) / 3.0, 1.0 / p);
  const int n = std::max(100, static_cast<int>(area / (spacing * spacing)));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  Cloud out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    out.emplace_back(a * r * std::cos(golden * i), b * r * std::sin(golden * i), c * z);
  }
  return out;
}

// A 20 cm object: sphere of diameter 20 cm at 2 mm (~31k points, box 26 cm with the 3 cm margin).
const Cloud& object_20cm() {
  static const Cloud c = ellipsoid(0.1, 0.1, 0.1, 0.002);
  return c;
}

// ------------------------------------------------------------------------------------------ FPFH
void set_ms_per_1k(benchmark::State& state, std::chrono::steady_clock::time_point start, std::size_t points) {
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  state.counters["ms_per_1k_points"] =
      ms / static_cast<double>(state.iterations()) / (static_cast<double>(points) / 1000.0);
  state.counters["points"] = static_cast<double>(points);
}

void BM_Fpfh(benchmark::State& state) {
  const Cloud cloud = ellipsoid(0.05, 0.035, 0.025, 0.002);  // ~2.5k points, coarse-cloud density
  features::FeatureParams params;
  params.threads = static_cast<int>(state.range(0));
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(features::compute_fpfh(cloud, params));
  set_ms_per_1k(state, start, cloud.size());
}
BENCHMARK(BM_Fpfh)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_NormalsOnly(benchmark::State& state) {
  const Cloud cloud = ellipsoid(0.05, 0.035, 0.025, 0.002);
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    benchmark::DoNotOptimize(features::estimate_normals(cloud, 0.007, {}, static_cast<int>(state.range(0))));
  }
  set_ms_per_1k(state, start, cloud.size());
}
BENCHMARK(BM_NormalsOnly)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// -------------------------------------------------------------------------------- distance field
// range(1): 0 = sphere of diameter 20 cm (worst case: interior nodes are nearly equidistant to the whole
// surface), 1 = ellipsoid 20 x 12 x 8 cm.
void BM_DistanceFieldBuild(benchmark::State& state) {
  const geometry::KdTree tree(state.range(1) == 0 ? object_20cm() : ellipsoid(0.1, 0.06, 0.04, 0.002));
  geometry::DistanceFieldParams params;
  params.threads = static_cast<int>(state.range(0));
  double nodes = 0.0, bytes = 0.0;
  for (auto _ : state) {
    const geometry::DistanceField field(tree, params);
    nodes = field.dims().cast<double>().prod();
    bytes = static_cast<double>(field.values().size() * sizeof(std::uint16_t));
    benchmark::DoNotOptimize(field.values().data());
  }
  state.counters["nodes"] = nodes;
  state.counters["MB"] = bytes / 1e6;
  state.counters["cloud_points"] = static_cast<double>(tree.size());
}
BENCHMARK(BM_DistanceFieldBuild)
    ->ArgNames({"threads", "ellipsoid"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

std::vector<Vec3> queries_in_box(const Vec3& lo, const Vec3& hi, std::size_t n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> q(n);
  for (Vec3& p : q) p = lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
  return q;
}

const geometry::DistanceField& field_20cm() {
  static const geometry::DistanceField f(object_20cm(), geometry::DistanceFieldParams{});
  return f;
}

void BM_DistanceFieldQuery(benchmark::State& state) {
  const auto& field = field_20cm();
  const auto q = queries_in_box(field.origin(), field.box_max(), 1 << 16);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.distance(q[i]));
    i = (i + 1) & (q.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DistanceFieldQuery);

void BM_KdTreeNearestBaseline(benchmark::State& state) {
  static const geometry::KdTree tree(object_20cm());
  const auto& field = field_20cm();
  const auto q = queries_in_box(field.origin(), field.box_max(), 1 << 16);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tree.nearest(q[i]));
    i = (i + 1) & (q.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KdTreeNearestBaseline);

// Near-surface queries (within 1 cm), the common case of Eq 4.1 for good hypotheses.
void BM_KdTreeNearestNearSurface(benchmark::State& state) {
  static const geometry::KdTree tree(object_20cm());
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  std::vector<Vec3> q;
  for (std::size_t i = 0; i < (1u << 16); ++i)
    q.push_back(object_20cm()[i % object_20cm().size()] + Vec3(u(rng), u(rng), u(rng)));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tree.nearest(q[i]));
    i = (i + 1) & (q.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KdTreeNearestNearSurface);

// --------------------------------------------------------------------------------- feature index
struct FeatureDb {
  std::vector<features::Fpfh> features;
  std::vector<features::FeatureRef> refs;
  std::vector<features::Fpfh> queries;
};

// 45 objects (ellipsoids of random semi-axes 2-10 cm) x 2000 real FPFH each, and 64 queries: features
// of the same objects sampled differently (what Batch RANSAC sees).
const FeatureDb& feature_db() {
  static const FeatureDb db = [] {
    FeatureDb d;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> axis(0.02, 0.10);
    features::FeatureParams params;
    params.threads = 2;
    for (int o = 0; o < 45; ++o) {
      const double a = axis(rng), b = axis(rng), c = axis(rng);
      const Cloud cloud = ellipsoid(a, b, c, 0.002);
      std::vector<int> idx(2000);
      for (int k = 0; k < 2000; ++k)
        idx[static_cast<std::size_t>(k)] = static_cast<int>(k * cloud.size() / 2000);
      const auto f = features::compute_fpfh(cloud, params, {}, idx);
      for (int k = 0; k < 2000; ++k) {
        d.features.push_back(f[static_cast<std::size_t>(k)]);
        d.refs.push_back({o, idx[static_cast<std::size_t>(k)]});
      }
      if (o % 3 == 0) {
        const Cloud other = ellipsoid(a, b, c, 0.0023);
        const auto fq =
            features::compute_fpfh(other, params, {},
                                   {0, static_cast<int>(other.size() / 3), static_cast<int>(other.size() / 2),
                                    static_cast<int>(other.size() * 3 / 4)});
        d.queries.insert(d.queries.end(), fq.begin(), fq.end());
      }
    }
    return d;
  }();
  return db;
}

constexpr int kW = 3000;

void BM_FeatureIndexW3000(benchmark::State& state) {
  const FeatureDb& db = feature_db();
  const features::FeatureIndex index(db.features, db.refs);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(index.nearest(db.queries[i], kW));
    i = (i + 1) % db.queries.size();
  }
  state.counters["features"] = static_cast<double>(index.size());
}
BENCHMARK(BM_FeatureIndexW3000)->Unit(benchmark::kMillisecond);

// Baseline: naive scan, double distances, partial_sort.
void BM_NaiveBruteForceW3000(benchmark::State& state) {
  const FeatureDb& db = feature_db();
  std::vector<std::pair<double, std::uint32_t>> all(db.features.size());
  std::size_t i = 0;
  for (auto _ : state) {
    const features::Fpfh& q = db.queries[i];
    for (std::size_t k = 0; k < db.features.size(); ++k) {
      all[k] = {features::feature_distance(db.features[k], q), static_cast<std::uint32_t>(k)};
    }
    std::partial_sort(all.begin(), all.begin() + kW, all.end());
    benchmark::DoNotOptimize(all.data());
    i = (i + 1) % db.queries.size();
  }
}
BENCHMARK(BM_NaiveBruteForceW3000)->Unit(benchmark::kMillisecond);

// Alternative: nanoflann k-d tree in 33-d (float), exact knn.
struct FeatureAdaptor {
  const std::vector<features::Fpfh>* f;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return f->size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*f)[i][d]; }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};
using FeatureTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FeatureAdaptor>,
                                                        FeatureAdaptor, features::kFpfhSize, std::uint32_t>;

void BM_NanoflannKdTree33dW3000(benchmark::State& state) {
  const FeatureDb& db = feature_db();
  const FeatureAdaptor adaptor{&db.features};
  FeatureTree tree(features::kFpfhSize, adaptor,
                   nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<std::size_t>(state.range(0))));
  tree.buildIndex();
  std::vector<std::uint32_t> idx(kW);
  std::vector<float> dist(kW);
  std::size_t i = 0;
  for (auto _ : state) {
    nanoflann::KNNResultSet<float, std::uint32_t> result(kW);
    result.init(idx.data(), dist.data());
    tree.findNeighbors(result, db.queries[i].data(), nanoflann::SearchParams());
    benchmark::DoNotOptimize(dist.data());
    i = (i + 1) % db.queries.size();
  }
}
BENCHMARK(BM_NanoflannKdTree33dW3000)->ArgName("leaf")->Arg(10)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
