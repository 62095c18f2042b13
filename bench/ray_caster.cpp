// Ray casting throughput on one core. Budget: >= 2M rays/s on one core for a ~100k-triangle mesh.
// - RayCaster::cast / ::occluded (Embree 3 + double refinement) on an ~82k-triangle mesh;
// - baseline in the same run: raw Embree rtcIntersect1 / rtcOccluded1 on the same scene settings
//   (robust, high build quality) and the same rays, so the ratio is the wrapper's overhead;
// - brute force vs RayCaster on a small mesh (~1.3k triangles).
// Rays start at random points on a sphere of radius 2x the object size and aim at random points
// inside the bounding box. A summary with the ratios is printed after the table.

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/common/rng.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "core/sim/ray_caster.hpp"

namespace {

using haptoscope::Rng;
using haptoscope::sim::Mesh;

constexpr double kBudgetRaysPerSecond = 2e6;

struct Rays {
  std::vector<Eigen::Vector3d> origins, directions;
};

// A lumpy ~82k-triangle object: an icosphere (81920 triangles) with radial bumps plus a box, so the
// BVH sees both curved and flat regions and uneven triangle sizes.
Mesh bench_mesh(int subdivisions) {
  Mesh m = haptoscope::sim::make_icosphere(0.06, subdivisions);
  for (auto& v : m.vertices) {
    const Eigen::Vector3d u = v.normalized();
    v *= 1.0 + 0.15 * std::sin(7 * u.x()) * std::cos(5 * u.y()) + 0.05 * std::sin(13 * u.z());
  }
  Mesh box = haptoscope::sim::make_box(Eigen::Vector3d(0.2, 0.03, 0.03));
  haptoscope::sim::append_mesh(m, box);
  return m;
}

Rays make_rays(const Mesh& mesh, std::size_t count) {
  const haptoscope::sim::Aabb box = haptoscope::sim::bounding_box(mesh);
  const double size = (box.hi - box.lo).maxCoeff();
  const Eigen::Vector3d centre = (box.hi + box.lo) / 2;
  Rng rng(1234);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Rays r;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d o = centre + 2.0 * size * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d target =
        box.lo + (box.hi - box.lo).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    r.origins.push_back(o);
    r.directions.push_back((target - o).normalized());
  }
  return r;
}

const Mesh& big_mesh() {
  static const Mesh m = bench_mesh(6);
  return m;
}
const Rays& big_rays() {
  static const Rays r = make_rays(big_mesh(), 1 << 16);
  return r;
}
const Mesh& small_mesh() {
  static const Mesh m = bench_mesh(3);
  return m;
}
const Rays& small_rays() {
  static const Rays r = make_rays(small_mesh(), 1 << 12);
  return r;
}

constexpr double kOccludedTMax = 1.0;

void set_counters(benchmark::State& state, const Mesh& mesh) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
}

void BM_RayCaster_Cast(benchmark::State& state) {
  const haptoscope::sim::RayCaster caster(big_mesh());
  const Rays& rays = big_rays();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto hit = caster.cast(rays.origins[i], rays.directions[i]);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
    i = (i + 1) & (rays.origins.size() - 1);
  }
  set_counters(state, big_mesh());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RayCaster_Cast);

void BM_RayCaster_Occluded(benchmark::State& state) {
  const haptoscope::sim::RayCaster caster(big_mesh());
  const Rays& rays = big_rays();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const bool occluded = caster.occluded(rays.origins[i], rays.directions[i], kOccludedTMax);
    hits += occluded;
    benchmark::DoNotOptimize(occluded);
    i = (i + 1) & (rays.origins.size() - 1);
  }
  set_counters(state, big_mesh());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RayCaster_Occluded);

void BM_RayCaster_Build(benchmark::State& state) {
  for (auto _ : state) {
    const haptoscope::sim::RayCaster caster(big_mesh());
    benchmark::DoNotOptimize(&caster);
  }
  state.counters["triangles"] = static_cast<double>(big_mesh().triangles.size());
}
BENCHMARK(BM_RayCaster_Build)->Unit(benchmark::kMillisecond);

// Raw Embree: same scene settings as RayCaster (robust, high quality), own single-thread device.
struct RawScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  explicit RawScene(const Mesh& m) {
    device = rtcNewDevice("threads=1");
    scene = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.vertices.size()));
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k)
        v[3 * i + static_cast<std::size_t>(k)] = static_cast<float>(m.vertices[i][k]);
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        idx[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(m.triangles[i][k]);
      }
    }
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geom);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
  }
  ~RawScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  RawScene(const RawScene&) = delete;
  RawScene& operator=(const RawScene&) = delete;
};

RTCRay make_ray(const Eigen::Vector3d& o, const Eigen::Vector3d& d, float tfar) {
  RTCRay ray{};
  ray.org_x = static_cast<float>(o.x());
  ray.org_y = static_cast<float>(o.y());
  ray.org_z = static_cast<float>(o.z());
  ray.dir_x = static_cast<float>(d.x());
  ray.dir_y = static_cast<float>(d.y());
  ray.dir_z = static_cast<float>(d.z());
  ray.tnear = 0.0f;
  ray.tfar = tfar;
  ray.mask = ~0u;
  return ray;
}

void BM_Embree_Intersect1(benchmark::State& state) {
  const RawScene raw(big_mesh());
  const Rays& rays = big_rays();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray = make_ray(rays.origins[i], rays.directions[i], std::numeric_limits<float>::infinity());
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(raw.scene, &context, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    benchmark::DoNotOptimize(rh);
    i = (i + 1) & (rays.origins.size() - 1);
  }
  set_counters(state, big_mesh());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Embree_Intersect1);

void BM_Embree_Occluded1(benchmark::State& state) {
  const RawScene raw(big_mesh());
  const Rays& rays = big_rays();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray = make_ray(rays.origins[i], rays.directions[i], static_cast<float>(kOccludedTMax));
    rtcOccluded1(raw.scene, &context, &ray);
    hits += ray.tfar == -std::numeric_limits<float>::infinity();
    benchmark::DoNotOptimize(ray);
    i = (i + 1) & (rays.origins.size() - 1);
  }
  set_counters(state, big_mesh());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Embree_Occluded1);

// Small mesh (1280 + 12 triangles): RayCaster vs brute force.
void BM_Small_RayCaster(benchmark::State& state) {
  const haptoscope::sim::RayCaster caster(small_mesh());
  const Rays& rays = small_rays();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(caster.cast(rays.origins[i], rays.directions[i]));
    i = (i + 1) & (rays.origins.size() - 1);
  }
  set_counters(state, small_mesh());
}
BENCHMARK(BM_Small_RayCaster);

void BM_Small_BruteForce(benchmark::State& state) {
  const Rays& rays = small_rays();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        haptoscope::sim::cast_brute_force(small_mesh(), rays.origins[i], rays.directions[i]));
    i = (i + 1) & (rays.origins.size() - 1);
  }
  set_counters(state, small_mesh());
}
BENCHMARK(BM_Small_BruteForce);

// Console table plus a summary of the ratios (rays/s from items_per_second).
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const auto it = run.counters.find("items_per_second");
      if (run.run_type == Run::RT_Iteration && it != run.counters.end()) {
        rate_[run.benchmark_name()] = it->second.value;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Summary() const {
    std::printf("\nSummary (one core, %.0fk-triangle mesh; budget %.1fM rays/s):\n",
                static_cast<double>(big_mesh().triangles.size()) / 1e3, kBudgetRaysPerSecond / 1e6);
    line("RayCaster::cast", "BM_RayCaster_Cast", "BM_Embree_Intersect1", "raw rtcIntersect1");
    line("RayCaster::occluded", "BM_RayCaster_Occluded", "BM_Embree_Occluded1", "raw rtcOccluded1");
    const double small = get("BM_Small_RayCaster"), brute = get("BM_Small_BruteForce");
    if (small > 0 && brute > 0) {
      std::printf("  small mesh: RayCaster %.2fM rays/s, brute force %.3fM rays/s (%.0fx)\n", small / 1e6,
                  brute / 1e6, small / brute);
    }
  }

 private:
  [[nodiscard]] double get(const std::string& name) const {
    const auto it = rate_.find(name);
    return it == rate_.end() ? 0.0 : it->second;
  }
  void line(const char* label, const std::string& ours, const std::string& raw, const char* raw_label) const {
    const double a = get(ours), b = get(raw);
    if (a <= 0) return;
    std::printf("  %-20s %.2fM rays/s = %.2fx budget", label, a / 1e6, a / kBudgetRaysPerSecond);
    if (b > 0) std::printf(", %.2fx %s (%.2fM rays/s)", a / b, raw_label, b / 1e6);
    std::printf("\n");
  }
  std::map<std::string, double> rate_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.Summary();
  benchmark::Shutdown();
  return 0;
}
