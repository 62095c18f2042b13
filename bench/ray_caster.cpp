// Ray casting throughput on one core: our BVH vs brute force (small mesh) vs Embree 3 (same rays).
// Rays start at random points on a sphere of radius 2x the object size and aim at random points
// inside the bounding box. Budget: >= 2M rays/s on one core for a ~100k-triangle mesh.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "core/common/rng.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "core/sim/ray_caster.hpp"

#ifdef HAPTOSCOPE_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace {

using haptoscope::Rng;
using haptoscope::sim::Mesh;

struct Rays {
  std::vector<Eigen::Vector3d> origins, directions;
};

// A lumpy ~100k-triangle object: an icosphere (81920 triangles) with radial bumps plus a box, so the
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

void BM_Bvh_Cast(benchmark::State& state) {
  const haptoscope::sim::RayCaster caster(big_mesh());
  const Rays& rays = big_rays();
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto hit = caster.cast(rays.origins[i], rays.directions[i]);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
    i = (i + 1) & (rays.origins.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["triangles"] = static_cast<double>(big_mesh().triangles.size());
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Bvh_Cast);

void BM_Bvh_Occluded(benchmark::State& state) {
  const haptoscope::sim::RayCaster caster(big_mesh());
  const Rays& rays = big_rays();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(caster.occluded(rays.origins[i], rays.directions[i], 1.0));
    i = (i + 1) & (rays.origins.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Bvh_Occluded);

void BM_Bvh_Build(benchmark::State& state) {
  for (auto _ : state) {
    const haptoscope::sim::RayCaster caster(big_mesh());
    benchmark::DoNotOptimize(&caster);
  }
  state.counters["triangles"] = static_cast<double>(big_mesh().triangles.size());
}
BENCHMARK(BM_Bvh_Build)->Unit(benchmark::kMillisecond);

// Small mesh (1280 triangles): BVH vs brute force.
void BM_Small_Bvh(benchmark::State& state) {
  static const Mesh m = bench_mesh(3);
  static const Rays rays = make_rays(m, 1 << 12);
  const haptoscope::sim::RayCaster caster(m);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(caster.cast(rays.origins[i], rays.directions[i]));
    i = (i + 1) & (rays.origins.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}
BENCHMARK(BM_Small_Bvh);

void BM_Small_BruteForce(benchmark::State& state) {
  static const Mesh m = bench_mesh(3);
  static const Rays rays = make_rays(m, 1 << 12);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(haptoscope::sim::cast_brute_force(m, rays.origins[i], rays.directions[i]));
    i = (i + 1) & (rays.origins.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
}
BENCHMARK(BM_Small_BruteForce);

#ifdef HAPTOSCOPE_HAVE_EMBREE
// Embree 3 on the same mesh and rays, single thread (threads=1), rtcIntersect1 one ray at a time.
void BM_Embree_Intersect1(benchmark::State& state) {
  const Mesh& m = big_mesh();
  const Rays& rays = big_rays();
  RTCDevice device = rtcNewDevice("threads=1");
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), m.vertices.size()));
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + static_cast<std::size_t>(k)] = static_cast<float>(m.vertices[i][k]);
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), m.triangles.size()));
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      idx[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(m.triangles[i][k]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  rtcCommitScene(scene);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(rays.origins[i].x());
    rh.ray.org_y = static_cast<float>(rays.origins[i].y());
    rh.ray.org_z = static_cast<float>(rays.origins[i].z());
    rh.ray.dir_x = static_cast<float>(rays.directions[i].x());
    rh.ray.dir_y = static_cast<float>(rays.directions[i].y());
    rh.ray.dir_z = static_cast<float>(rays.directions[i].z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    benchmark::DoNotOptimize(rh);
    i = (i + 1) & (rays.origins.size() - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
}
BENCHMARK(BM_Embree_Intersect1);
#endif

}  // namespace

BENCHMARK_MAIN();
