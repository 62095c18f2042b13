// Opening a recorded session: read_session on a synthetic 40-step session with six hi-res 27 x 12
// pads and ~3000 free-space points per step. Budget: <= 100 ms per open (the viewer opens
// sessions interactively). The baseline in the same run is read_session_summary (no blobs).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "core/session/session_store.hpp"

namespace {

using namespace haptoscope;
using namespace haptoscope::session;

SensorLayout hi_res_pad(int id) {
  SensorLayout l;
  l.id = id;
  l.name = "pad_" + std::to_string(id);
  l.rows = 27;
  l.cols = 12;
  l.pitch_row = 0.0022;
  l.pitch_col = 0.0025;
  for (int r = 0; r < l.rows; ++r)
    for (int c = 0; c < l.cols; ++c) {
      l.sensel_xy.emplace_back((r - 13) * l.pitch_row, (c - 5.5) * l.pitch_col);
      l.gain.push_back(1.0);
    }
  l.curve.compression = {0.0, 0.2, 0.5, 0.8, 1.0};
  l.curve.signal = {0.0, 0.1, 0.6, 1.0, 0.7};
  l.finger = id / 2;
  l.link = id % 2;
  return l;
}

const std::string& session_file() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("bench_session_open_" + std::to_string(::getpid()) + ".hsession"))
                              .string();
    std::vector<SensorLayout> sensors;
    for (int i = 0; i < 6; ++i) sensors.push_back(hi_res_pad(i));
    SessionMetadata m;
    m.created_utc = "2026-12-13T00:00:00Z";
    m.tool_version = "bench";
    m.preset = "ground";
    m.strategy = "wuc";
    m.sensor_kind = "hi-res";
    auto writer = SessionWriter::create(p, m, sensors, "mug", "assets/mug.obj", true);
    if (!writer.ok()) {
      std::fprintf(stderr, "%s\n", writer.error().message.c_str());
      std::exit(1);
    }
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-0.1f, 0.1f);
    for (int k = 0; k < 40; ++k) {
      Step s;
      s.index = k;
      s.action = "wuc-approach";
      s.T_world_eef = geometry::pose_from_xyz_rpy(0.01 * k, 0.0, 0.3, 0.0, 0.1 * k, 0.0);
      for (const SensorLayout& l : sensors) {
        TactileImage im;
        im.sensor_id = l.id;
        for (int j = 0; j < l.rows * l.cols; ++j) im.signals.push_back(u(rng) + 0.1f);
        im.T_world_sensor = s.T_world_eef;
        im.joint_angles = {0.1, 0.2, 0.3};
        s.images.push_back(std::move(im));
      }
      for (int j = 0; j < 3000; ++j) s.free_space.points.emplace_back(u(rng), u(rng), u(rng));
      for (int j = 0; j < 60; ++j) {
        s.free_space.ray_origins.emplace_back(u(rng), u(rng), 0.5f);
        s.free_space.ray_ends.emplace_back(u(rng), u(rng), u(rng));
      }
      if (!(*writer)->append_step(s, geometry::Pose::Identity()).ok()) std::exit(1);
    }
    if (!(*writer)->close().ok()) std::exit(1);
    std::printf("synthetic session: %s, %.2f MB\n", p.c_str(),
                static_cast<double>(std::filesystem::file_size(p)) / 1e6);
    std::atexit([] { std::filesystem::remove(session_file()); });
    return p;
  }();
  return path;
}

void BM_ReadSession40Steps(benchmark::State& state) {
  const std::string& path = session_file();
  for (auto _ : state) {
    auto s = read_session(path);
    if (!s.ok() || s->steps.size() != 40) state.SkipWithError("read_session failed");
    benchmark::DoNotOptimize(s);
  }
  state.counters["budget_ms"] = 100;  // compare with the median Time column
}
BENCHMARK(BM_ReadSession40Steps)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_ReadSessionSummary(benchmark::State& state) {
  const std::string& path = session_file();
  for (auto _ : state) {
    auto s = read_session_summary(path);
    if (!s.ok()) state.SkipWithError("read_session_summary failed");
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ReadSessionSummary)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
