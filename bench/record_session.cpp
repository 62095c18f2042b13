// Budget (issue 2): record a 40-step WUC session with six hi-res pads in <= 5 s.
// Prints the time per session and per step, and the ratio to the budget. Baseline in the same run:
// the same session with standard 12x6 pads (the ray count per pad is 4.5x smaller), which shows how
// the cost scales with sensel count.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "core/assets/manifest.hpp"
#include "core/recording/recorder.hpp"

namespace {

using namespace haptoscope;

recording::RecordOptions options(sensor::PadKind pad) {
  auto manifest = assets::load_manifest(assets::default_manifest_path());
  if (!manifest) {
    std::fprintf(stderr, "%s\n", manifest.error().message.c_str());
    std::exit(1);
  }
  auto entry = assets::find_object(*manifest, "hex_nut");
  if (!entry) {
    std::fprintf(stderr, "%s\n", entry.error().message.c_str());
    std::exit(1);
  }
  recording::RecordOptions o;
  o.mesh_path = entry->file;
  o.mesh_options.units = sim::Units::mm;
  o.preset = "ground";
  o.strategy = recording::Strategy::wuc;
  o.steps = 40;
  o.pad_kind = pad;
  o.seed = 11;
  o.out_path = (std::filesystem::temp_directory_path() / "bench_record.hsession").string();
  o.overwrite = true;
  return o;
}

void record(benchmark::State& state, sensor::PadKind pad) {
  const recording::RecordOptions o = options(pad);
  for (auto _ : state) {
    auto summary = recording::record_session(o);
    if (!summary) {
      state.SkipWithError(summary.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(summary->contact_points);
  }
  state.counters["steps"] = o.steps;
  state.counters["budget_s"] = 5.0;
}

void BM_Record40StepsWucHiRes(benchmark::State& state) { record(state, sensor::PadKind::hi_res); }
void BM_Record40StepsWucStandard(benchmark::State& state) { record(state, sensor::PadKind::standard); }

BENCHMARK(BM_Record40StepsWucStandard)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Record40StepsWucHiRes)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
