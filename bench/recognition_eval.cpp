// Recognition per-hypothesis costs (METHOD.md §4-§6), each against a baseline in the same run:
//  - evaluation (Eq 5.1) of 300 contact + 500 free-space points against the object's DistanceField
//    vs the exact KdTree;
//  - lean ICP (300 points, 20 iterations) onto the object's fine cloud.
// The ratios are printed after the benchmark table.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "core/geometry/distance_field.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/icp.hpp"

namespace {

using namespace haptoscope;
using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

void add_ellipsoid(Cloud& out, const Vec3& centre, double a, double b, double c, double spacing) {
  const double p = 1.6075;  // Knud Thomsen's surface-area approximation
  const double area = 4.0 * std::numbers::pi *
                      std::pow((std::pow(a * b, p) + std::pow(a * c, p) + std::pow(b * c, p)) / 3.0, 1.0 / p);
  const int n = std::max(100, static_cast<int>(area / (spacing * spacing)));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    out.push_back(centre + Vec3(a * r * std::cos(golden * i), b * r * std::sin(golden * i), c * z));
  }
}

// A 16 cm object at the 2 mm fine-cloud spacing (~12k points), its tree and distance field.
struct Scene {
  geometry::KdTree tree;
  geometry::DistanceField field;
  Pose truth = geometry::pose_from_xyz_rpy(0.45, -0.1, 0.2, 0.3, -0.2, 1.1);
  Cloud contact;                 // 300 world points on the object
  Cloud free;                    // 500 world points of a 4 cm free-space grid around it
  std::vector<Pose> hypotheses;  // perturbed poses (up to 2 cm / 10 deg)
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    Cloud obj;
    add_ellipsoid(obj, Vec3::Zero(), 0.08, 0.05, 0.035, 0.002);
    add_ellipsoid(obj, Vec3(0.04, 0.03, 0.02), 0.02, 0.02, 0.02, 0.002);
    sc.tree = geometry::KdTree(obj);
    sc.field = geometry::DistanceField(sc.tree, geometry::DistanceFieldParams{});
    std::mt19937_64 rng(42);
    std::uniform_int_distribution<std::size_t> pick(0, obj.size() - 1);
    for (int i = 0; i < 300; ++i) {
      const Vec3& p = obj[pick(rng)];
      if (p.x() > -0.02)
        sc.contact.push_back(sc.truth * p);
      else
        --i;
    }
    for (int i = -4; i <= 5 && sc.free.size() < 500; ++i) {
      for (int j = -4; j <= 5 && sc.free.size() < 500; ++j) {
        for (int k = -3; k <= 3 && sc.free.size() < 500; ++k) {
          const Vec3 q(0.04 * i, 0.04 * j, 0.04 * k);
          if (sc.tree.nearest(q).distance > 0.005) sc.free.push_back(sc.truth * q);
        }
      }
    }
    std::normal_distribution<double> g(0.0, 1.0);
    for (int h = 0; h < 64; ++h) {
      const Vec3 axis = Vec3(g(rng), g(rng), g(rng)).normalized();
      Pose D = Pose::Identity();
      D.linear() = Eigen::AngleAxisd(0.17 * std::abs(g(rng)) / 2.0, axis).toRotationMatrix();
      D.translation() = 0.01 * Vec3(g(rng), g(rng), g(rng)).normalized() * std::abs(g(rng));
      sc.hypotheses.push_back(sc.truth * D);
    }
    return sc;
  }();
  return s;
}

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

std::map<std::string, double>& us_per_hypothesis() {
  static std::map<std::string, double> m;
  return m;
}

template <class F>
void run_per_hypothesis(benchmark::State& state, const std::string& name, F&& f) {
  const Scene& sc = scene();
  std::size_t h = 0;
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_us();
  for (auto _ : state) {
    f(sc, sc.hypotheses[h]);
    h = (h + 1) % sc.hypotheses.size();
  }
  const double n = static_cast<double>(state.iterations());
  const double wall =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / n;
  const double cpu = (thread_cpu_us() - cpu_start) / n;
  state.counters["us_per_hypothesis"] = wall;
  state.counters["cpu_us_per_hypothesis"] = cpu;
  us_per_hypothesis()[name] = cpu;  // thread CPU time: robust to other load on the machine
}

void BM_EvaluateDistanceField(benchmark::State& state) {
  const recognition::EvaluationParams params;
  run_per_hypothesis(state, "eval_field", [&](const Scene& sc, const Pose& T) {
    benchmark::DoNotOptimize(recognition::evaluate(T, sc.contact, sc.free, sc.field, params));
  });
}
BENCHMARK(BM_EvaluateDistanceField)->Unit(benchmark::kMicrosecond);

void BM_EvaluateKdTreeExact(benchmark::State& state) {  // baseline
  const recognition::EvaluationParams params;
  run_per_hypothesis(state, "eval_kdtree", [&](const Scene& sc, const Pose& T) {
    benchmark::DoNotOptimize(recognition::evaluate(T, sc.contact, sc.free, sc.tree, params));
  });
}
BENCHMARK(BM_EvaluateKdTreeExact)->Unit(benchmark::kMicrosecond);

void BM_Icp20Iterations(benchmark::State& state) {
  recognition::IcpParams params;
  params.max_iterations = 20;
  params.convergence = 0.0;  // always 20 iterations
  run_per_hypothesis(state, "icp", [&](const Scene& sc, const Pose& T) {
    benchmark::DoNotOptimize(recognition::align_icp(sc.contact, sc.tree, T, params));
  });
}
BENCHMARK(BM_Icp20Iterations)->Unit(benchmark::kMicrosecond);

void BM_Icp20IterationsThenEvaluate(benchmark::State& state) {  // one BRICPSF hypothesis update
  recognition::IcpParams params;
  params.convergence = 0.0;
  const recognition::EvaluationParams eval;
  run_per_hypothesis(state, "icp_plus_eval", [&](const Scene& sc, const Pose& T) {
    const auto r = recognition::align_icp(sc.contact, sc.tree, T, params);
    benchmark::DoNotOptimize(recognition::evaluate(r.T_world_object, sc.contact, sc.free, sc.field, eval));
  });
}
BENCHMARK(BM_Icp20IterationsThenEvaluate)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const Scene& sc = scene();
  auto& m = us_per_hypothesis();
  std::printf(
      "\nobject: %zu fine points, field %dx%dx%d nodes; %zu contact + %zu free points per hypothesis\n",
      sc.tree.size(), sc.field.dims().x(), sc.field.dims().y(), sc.field.dims().z(), sc.contact.size(),
      sc.free.size());
  if (m.count("eval_field") && m.count("eval_kdtree")) {
    std::printf("evaluation per hypothesis: DistanceField %.2f us, exact KdTree %.2f us, ratio %.1fx\n",
                m["eval_field"], m["eval_kdtree"], m["eval_kdtree"] / m["eval_field"]);
  }
  if (m.count("icp")) {
    std::printf(
        "ICP per hypothesis (300 points, 20 iterations): %.3f ms (DESIGN.md: PCL ICP ~24 ms, ratio %.1fx)\n",
        m["icp"] / 1000.0, 24000.0 / m["icp"]);
  }
  if (m.count("icp_plus_eval")) {
    std::printf(
        "ICP + evaluation per hypothesis: %.3f ms; np = 100 hypotheses: %.1f ms per step (1 thread)\n",
        m["icp_plus_eval"] / 1000.0, m["icp_plus_eval"] * 100.0 / 1000.0);
  }
  return 0;
}
