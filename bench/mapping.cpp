// Fusion and free space (METHOD.md §2) on the example session sessions/cuboid_underwater_random
// (40 steps): per-step cost of the incremental mapper (fusion, OctoMap update, Eq 3.4 free-space
// cloud), printed per stage, and in the same run a brute-force baseline: a std::unordered_set voxel
// hash of free / occupied cells (free = seen free, never occupied) with the free-space cloud made by
// visiting every cell of every res_free cube of B (wholly free cubes give their centre). Figures
// are printed; nothing is asserted.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unordered_set>
#include <vector>

#include "core/mapping/session_mapper.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/session/session_store.hpp"

namespace {

using namespace haptoscope;
using namespace haptoscope::mapping;
using geometry::Cloud;
using geometry::Vec3;
using Clock = std::chrono::steady_clock;

const session::Session& example() {
  static const session::Session s = [] {
    const std::string path =
        std::string(HAPTOSCOPE_SOURCE_DIR) + "/sessions/cuboid_underwater_random.hsession";
    auto r = session::read_session(path);
    if (!r.ok()) {
      std::fprintf(stderr, "%s\n", r.error().message.c_str());
      std::exit(1);
    }
    return std::move(r).value();
  }();
  return s;
}

// ---- brute-force baseline -------------------------------------------------------------------------
using Cell = std::array<int, 3>;
struct CellHash {
  std::size_t operator()(const Cell& c) const noexcept {
    return (static_cast<std::size_t>(static_cast<unsigned>(c[0])) * 73856093U) ^
           (static_cast<std::size_t>(static_cast<unsigned>(c[1])) * 19349663U) ^
           (static_cast<std::size_t>(static_cast<unsigned>(c[2])) * 83492791U);
  }
};

class VoxelHashFreeSpace {
 public:
  explicit VoxelHashFreeSpace(double res) : res_(res) {}
  void update(const Cloud& contacts, const session::FreeSpace& fs) {
    for (const Vec3& p : contacts) {
      occupied_.insert(cell(p));
      free_.erase(cell(p));
    }
    const auto mark = [&](const Vec3& p) {
      const Cell c = cell(p);
      if (!occupied_.contains(c)) free_.insert(c);
    };
    for (const auto& p : fs.points) mark(p.cast<double>());
    for (std::size_t i = 0; i < fs.ray_origins.size() && i < fs.ray_ends.size(); ++i) {
      const Vec3 o = fs.ray_origins[i].cast<double>();
      const Vec3 e = fs.ray_ends[i].cast<double>();
      const Cell end = cell(e);
      const int n = 1 + static_cast<int>((e - o).norm() / (0.125 * res_));
      for (int k = 0; k <= n; ++k) {
        const Vec3 p = o + (e - o) * (static_cast<double>(k) / n);
        if (cell(p) != end) mark(p);
      }
    }
  }
  // Every res_free cube whose centre lies in B and whose m^3 cells are all free: its centre.
  [[nodiscard]] Cloud free_space_cloud(const Box& box, int m) const {
    const double rf = m * res_;
    Cloud out;
    const auto lo = [&](int a) { return static_cast<int>(std::ceil(box.min()[a] / rf - 0.5)); };
    const auto hi = [&](int a) { return static_cast<int>(std::floor(box.max()[a] / rf - 0.5)); };
    for (int cx = lo(0); cx <= hi(0); ++cx)
      for (int cy = lo(1); cy <= hi(1); ++cy)
        for (int cz = lo(2); cz <= hi(2); ++cz) {
          bool all = true;
          for (int i = 0; i < m && all; ++i)
            for (int j = 0; j < m && all; ++j)
              for (int k = 0; k < m && all; ++k)
                all = free_.contains(Cell{cx * m + i, cy * m + j, cz * m + k});
          if (all) out.emplace_back((cx + 0.5) * rf, (cy + 0.5) * rf, (cz + 0.5) * rf);
        }
    return out;
  }

 private:
  [[nodiscard]] Cell cell(const Vec3& p) const {
    return {static_cast<int>(std::floor(p.x() / res_)), static_cast<int>(std::floor(p.y() / res_)),
            static_cast<int>(std::floor(p.z() / res_))};
  }
  double res_;
  std::unordered_set<Cell, CellHash> free_;
  std::unordered_set<Cell, CellHash> occupied_;
};

// ---- per-step figures -------------------------------------------------------------------------------
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Stats {
  double median, p95, max, total;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double total = 0.0;
  for (double x : v) total += x;
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
  };
  return {at(0.5), at(0.95), v.back(), total};
}

void print_per_step_figures() {
  const session::Session& s = example();
  const MappingParams params;
  const int repeats = 5;  // best of 5 per step, to keep scheduler noise out of a 2-core machine
  std::vector<double> fusion(s.steps.size(), 1e9), octo(s.steps.size(), 1e9), cloud(s.steps.size(), 1e9);
  std::vector<double> base_update(s.steps.size(), 1e9), base_cloud(s.steps.size(), 1e9);
  std::vector<StepMaps> last;
  std::size_t agree = 0, ours_n = 0, base_n = 0;
  for (int r = 0; r < repeats; ++r) {
    SessionMapper mapper(s.sensors, params);
    VoxelHashFreeSpace baseline(params.octomap_resolution);
    const int m = static_cast<int>(std::lround(params.res_free / params.octomap_resolution));
    agree = ours_n = base_n = 0;
    for (std::size_t t = 0; t < s.steps.size(); ++t) {
      StepMaps sm = mapper.add(s.steps[t]);
      fusion[t] = std::min(fusion[t], sm.fusion_ms);
      octo[t] = std::min(octo[t], sm.octomap_ms);
      cloud[t] = std::min(cloud[t], sm.free_cloud_ms);

      auto t0 = Clock::now();
      if (s.steps[t].valid)
        baseline.update(step_contact_points(s.steps[t], s.sensors, params, false), s.steps[t].free_space);
      base_update[t] = std::min(base_update[t], ms_since(t0));
      t0 = Clock::now();
      const Cloud b = sm.box.empty() ? Cloud{} : baseline.free_space_cloud(sm.box, m);
      base_cloud[t] = std::min(base_cloud[t], ms_since(t0));
      if (t + 1 == s.steps.size()) {
        ours_n = sm.free_space_cloud.size();
        base_n = b.size();
        for (const Vec3& p : sm.free_space_cloud)
          agree +=
              std::any_of(b.begin(), b.end(), [&](const Vec3& q) { return (p - q).norm() < 1e-9; }) ? 1 : 0;
      }
      if (r == 0) last.push_back(std::move(sm));
    }
  }
  const auto row = [](const char* name, const std::vector<double>& v) {
    const Stats st = stats(v);
    std::printf("  %-34s median %8.3f  p95 %8.3f  max %8.3f  total %8.2f ms\n", name, st.median, st.p95,
                st.max, st.total);
  };
  std::printf("mapping on %s: %zu steps, %zu pads\n", s.path.c_str(), s.steps.size(), s.sensors.size());
  const StepMaps& end = last.back();
  std::printf(
      "  last step: PC_cum %zu points, PC_free %zu points, B %.3f x %.3f x %.3f m, %d free cells this step\n",
      end.cumulative_cloud.size(), end.free_space_cloud.size(), end.box.size.x(), end.box.size.y(),
      end.box.size.z(), end.free_update.free_cells);
  std::printf("per step (best of %d runs):\n", repeats);
  row("ours: fusion (sensor model+voxel)", fusion);
  row("ours: OctoMap update", octo);
  row("ours: free-space cloud (Eq 3.4)", cloud);
  std::vector<double> ours_total(fusion.size());
  for (std::size_t t = 0; t < fusion.size(); ++t) ours_total[t] = fusion[t] + octo[t] + cloud[t];
  row("ours: step total", ours_total);
  row("baseline: voxel-hash update", base_update);
  row("baseline: free-space cloud (scan B)", base_cloud);
  const Stats oc = stats(cloud), bc = stats(base_cloud);
  std::printf("  free-space cloud: baseline/ours median ratio %.1fx\n",
              bc.median / std::max(oc.median, 1e-9));
  std::printf(
      "  last step agreement: %zu of our %zu points also in the baseline's %zu (baseline is not "
      "probabilistic)\n",
      agree, ours_n, base_n);
}

// ---- Google Benchmark cases -------------------------------------------------------------------------
void BM_MapSession40Steps(benchmark::State& state) {
  const session::Session& s = example();
  for (auto _ : state) {
    const std::vector<StepMaps> maps = map_session(s);
    benchmark::DoNotOptimize(maps.back().free_space_cloud.data());
  }
  state.counters["ms_per_step"] =
      benchmark::Counter(static_cast<double>(s.steps.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MapSession40Steps)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FreeSpaceCloudLastStep(benchmark::State& state) {
  const session::Session& s = example();
  SessionMapper mapper(s.sensors);
  for (const auto& step : s.steps) (void)mapper.add(step);
  const Box box = mapper.free_space().box(mapper.contacts().cloud());
  for (auto _ : state) benchmark::DoNotOptimize(mapper.free_space().free_space_cloud(box).data());
}
BENCHMARK(BM_FreeSpaceCloudLastStep)->Unit(benchmark::kMicrosecond);

void BM_FreeSpaceCloudLastStepOctreeLookupPerCell(benchmark::State& state) {
  // Brute force on the same octree: one is_free lookup per cell of B.
  const session::Session& s = example();
  SessionMapper mapper(s.sensors);
  for (const auto& step : s.steps) (void)mapper.add(step);
  const FreeSpaceMap& map = mapper.free_space();
  const Box box = map.box(mapper.contacts().cloud());
  const double res = map.resolution();
  for (auto _ : state) {
    std::size_t n = 0;
    for (double x = std::ceil(box.min().x() / res - 0.5); x <= std::floor(box.max().x() / res - 0.5); ++x)
      for (double y = std::ceil(box.min().y() / res - 0.5); y <= std::floor(box.max().y() / res - 0.5); ++y)
        for (double z = std::ceil(box.min().z() / res - 0.5); z <= std::floor(box.max().z() / res - 0.5); ++z)
          n += map.is_free(Vec3((x + 0.5) * res, (y + 0.5) * res, (z + 0.5) * res)) ? 1 : 0;
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_FreeSpaceCloudLastStepOctreeLookupPerCell)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  print_per_step_figures();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
