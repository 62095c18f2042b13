// Viewer budgets (issue 5 §6), measured on the real frame code (draw_viewer_frame: menu and every
// panel of the default layout, VTK views included) in an OSMesa context at 1600x1000:
//   1. frame time while the engine re-runs (p50/p95; budget p95 <= 33 ms), the view following the
//      newest computed step as results arrive (each new step rebuilds the 3-D layers). Baseline in the
//      same run: the same window with the engine idle on the last step (results from the cache), so
//      the ratio is what the worker thread and the rebuilds cost the GUI thread. Also: playing through
//      the cached steps (a layer rebuild every frame).
//   2. parameter change to the first updated step on screen (budget <= 0.5 s): set_params() with a
//      new value (a new parameter hash: no cache), frames until a frame shows the new run's step.
//   3. open session to first frame (budget <= 1 s): open_session() (database already open) to the
//      first drawn frame, and to the first frame showing results, for a session without stored
//      results (engine starts) and one with them (served from the cache).
// Input: a 40-step session with ~50k cumulative contact points and free-space voxels (issue 5 §6),
// shown with the free-space layer on, and a four-object database built here. The simulated grippers
// cannot reach 50k points (a recorded 40-step WUC session with six hi-res pads has ~480: ~12 contact
// sensels per step, fused at the 5 mm voxel leaf), so the session is written here through the real
// session store (SessionWriter, read back by the engine like any recording): six palm-sized pads of
// 18 x 12 sensels at the standard 5 mm pitch press flat on 240 tiles of a 0.54 m crate's five upper
// faces (six per step, spread over the faces), every sensel in contact (compression 30-70 %), and
// each sensel's approach along the face normal (25 cm) is free-space ray evidence. The engine maps and
// recognises it with the default parameters: 51.6k cumulative points at step 39 and ~3k free-space
// points (res_free 4 cm), so the frames draw what a user opening such a session sees.
// A frame is timed from begin_imgui_frame() to glFinish().
// While a re-run streams, the 3-D Scene draws the older contacts within a point budget, as the GLFW
// viewer does (widgets/scene_detail.hpp); --full-quality draws the full cloud every frame (the viewer
// before session 7), for an A/B in the same window. The first frame after the re-run (the full cloud
// again) is printed beside.
// Usage: bench_viewer_frame [OBJECT] [--full-quality] [--play N] (default hex_nut; an asset name from
// assets/manifest.json; --play N: only play the cached steps N times, printing wall and CPU time, for perf;
// --idle N: only draw N frames of the last step with nothing changed, the same figures; --all-backgrounds:
// draw every window background, as before session 9 (widgets/covered_backgrounds.hpp), for the A/B)

#include <GL/glew.h>  // glFinish (GL/osmesa.h stays in osmesa_context.cpp)
#include <imgui.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/render/osmesa_context.hpp"
#include "core/assets/manifest.hpp"
#include "core/database/database_build.hpp"
#include "core/sensor/sensor_layouts.hpp"
#include "core/session/session_store.hpp"
#include "widgets/frame_pacing.hpp"
#include "widgets/imgui_renderer.hpp"
#include "widgets/panel.hpp"
#include "widgets/viewer_frame.hpp"
#include "widgets/viewer_model.hpp"
#include "widgets/viewer_ui.hpp"

namespace {

using namespace haptoscope;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kWidth = 1600, kHeight = 1000;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "bench_viewer_frame: %s\n", message.c_str());
  std::exit(1);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, p * (v.size() - 1) + 0.5))];
}

bool draw_all_backgrounds = false;  // --all-backgrounds: every window background drawn (the A/B)

// One viewer: model, UI state, ImGui frames into the OSMesa buffer.
struct Viewer {
  widgets::ViewerModel model;
  widgets::ViewerUi ui;
  // The GLFW loop's wake-up (app/glfw_viewer.cpp): a published step posts an empty event, which ends
  // glfwWaitEventsTimeout at once; here it ends wait_for_next_frame() the same way. An event posted
  // while a frame is drawn is kept, as GLFW keeps it in its queue.
  std::mutex wake_mutex;
  std::condition_variable wake;
  bool woken = false;
  int frames_since_input = widgets::kFramesAfterInput;  // no input yet
  bool all_backgrounds = draw_all_backgrounds;
  widgets::CoveredBackgrounds backgrounds;  // the last frame's (widgets/covered_backgrounds.hpp)
  explicit Viewer(bool progressive) {
    ui.headless = true;
    ui.progressive_scene = progressive;  // as the GLFW viewer (scene_detail.hpp), unless --full-quality
    model.set_worker_nice(engine::kWorkerNice);  // as the GLFW viewer (app/glfw_viewer.cpp)
    model.set_on_publish([this] {
      std::lock_guard lock(wake_mutex);
      woken = true;
      wake.notify_one();
    });
    widgets::PanelContext ctx{model, ui};
    widgets::load_scene_settings(ctx, {{"layers", {{"free_space", true}}}});  // free-space voxels shown
  }
  double frame() {  // ms
    const auto t0 = Clock::now();
    widgets::begin_imgui_frame();
    (void)widgets::draw_viewer_frame(model, ui);
    backgrounds = widgets::end_imgui_frame(kWidth, kHeight, !all_backgrounds);
    glFinish();
    return ms_since(t0);
  }
  // The GLFW loop's sleep before a frame, without input events: frame_wait_seconds()
  // (widgets/frame_pacing.hpp) or until a step is published, as glfwWaitEventsTimeout there.
  void wait_for_next_frame() {
    const double wait = widgets::frame_wait_seconds({ui.playing, model.engine_running(), frames_since_input});
    std::unique_lock lock(wake_mutex);
    if (wait > 0.0) wake.wait_for(lock, std::chrono::duration<double>(wait), [this] { return woken; });
    woken = false;
    lock.unlock();
    ++frames_since_input;
  }
  // An input event (a parameter edit) in the last frame: the next frames are drawn at once.
  void note_input() { frames_since_input = 0; }
};

// The dense session (see the header): a 0.54 m crate (centre (0, 0, 0.27), on the ground) whose five
// upper faces are tiled by 6 x 9 pad-sized tiles each; step s presses the six pads flat on six of the
// 270 tiles (a fixed permutation, so the steps are spread over the faces).
constexpr int kSteps = 40, kPads = 6, kPadRows = 18, kPadCols = 12;
constexpr double kPitch = 0.005, kHalfSide = 0.27, kApproach = 0.25;

struct Tile {
  Eigen::Vector3d centre, normal, u;  // u: the pads' row direction
};

std::vector<Tile> crate_tiles() {
  const Eigen::Vector3d centre(0, 0, kHalfSide);
  const std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 5> faces = {{{{1, 0, 0}, {0, 0, 1}},
                                                                             {{-1, 0, 0}, {0, 0, 1}},
                                                                             {{0, 1, 0}, {0, 0, 1}},
                                                                             {{0, -1, 0}, {0, 0, 1}},
                                                                             {{0, 0, 1}, {1, 0, 0}}}};
  const double tile_u = kPadRows * kPitch, tile_v = kPadCols * kPitch;  // 9 x 6 cm
  std::vector<Tile> tiles;
  for (const auto& [n, u] : faces) {
    const Eigen::Vector3d v = (-n).cross(u);
    for (int i = 0; i < static_cast<int>(2 * kHalfSide / tile_u + 1e-9); ++i)
      for (int j = 0; j < static_cast<int>(2 * kHalfSide / tile_v + 1e-9); ++j)
        tiles.push_back({centre + kHalfSide * n + (-kHalfSide + (i + 0.5) * tile_u) * u +
                             (-kHalfSide + (j + 0.5) * tile_v) * v,
                         n, u});
  }
  return tiles;
}

// Writes the dense session through the real session store; returns the contact sensels written.
int write_dense_session(const std::string& path) {
  std::vector<sensor::SensorLayout> pads;
  for (int id = 0; id < kPads; ++id) {
    sensor::SensorLayout l =
        sensor::make_pad_layout(sensor::PadKind::standard, id, "palm" + std::to_string(id));
    l.rows = kPadRows;
    l.cols = kPadCols;
    l.sensel_xy.clear();
    for (int r = 0; r < l.rows; ++r)
      for (int c = 0; c < l.cols; ++c)
        l.sensel_xy.emplace_back((r - 0.5 * (l.rows - 1)) * kPitch, (c - 0.5 * (l.cols - 1)) * kPitch);
    l.gain.assign(l.sensel_xy.size(), 1.0);
    pads.push_back(l);
  }
  session::SessionMetadata meta;
  meta.created_utc = "2026-12-13T00:00:00Z";
  meta.tool_version = "bench_viewer_frame";
  meta.preset = "ground";
  meta.strategy = "manual";
  meta.sensor_kind = "standard";
  meta.notes = "bench_viewer_frame: dense synthetic session (crate tiles, 6 palm pads 18x12 at 5 mm)";
  auto writer = session::SessionWriter::create(path, meta, pads, "", "", true);
  if (!writer) die(writer.error().message);
  const std::vector<Tile> tiles = crate_tiles();
  if (tiles.size() < static_cast<std::size_t>(kSteps * kPads)) die("too few crate tiles");
  int contacts = 0;
  for (int s = 0; s < kSteps; ++s) {
    session::Step step;
    step.index = s;
    step.action = "press";
    for (int k = 0; k < kPads; ++k) {
      const std::size_t t = static_cast<std::size_t>((s * kPads + k) * 97) % tiles.size();  // 97, 270 coprime
      const Tile& tile = tiles[t];
      const sensor::SensorLayout& l = pads[static_cast<std::size_t>(k)];
      sensor::TactileImage image;
      image.sensor_id = l.id;
      Eigen::Matrix3d R;  // pad x along u, z (outward from the pad) into the crate
      R.col(0) = tile.u;
      R.col(2) = -tile.normal;
      R.col(1) = R.col(2).cross(R.col(0));
      image.T_world_sensor.linear() = R;
      image.T_world_sensor.translation() = tile.centre + 0.5 * l.foam_thickness * tile.normal;
      for (int r = 0; r < l.rows; ++r)
        for (int c = 0; c < l.cols; ++c) {  // compression share 0.3 .. 0.7, a bump per pad
          const double share =
              0.5 + 0.2 * std::sin(M_PI * r / (l.rows - 1)) * std::cos(M_PI * c / (l.cols - 1) + s);
          image.signals.push_back(static_cast<float>(share * l.e_max));
          ++contacts;
          // The pad came in along the tile's normal: free from kApproach out down to its foam base.
          const Eigen::Vector2d& xy = l.sensel_xy[static_cast<std::size_t>(r * l.cols + c)];
          const Eigen::Vector3d base = image.T_world_sensor * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
          step.free_space.ray_origins.push_back((base + kApproach * tile.normal).cast<float>());
          step.free_space.ray_ends.push_back(base.cast<float>());
        }
      step.images.push_back(std::move(image));
    }
    if (Status st = (*writer)->append_step(step); !st) die(st.error().message);
  }
  if (Status st = (*writer)->close(); !st) die(st.error().message);
  return contacts;
}

void build_database(const std::string& object, const std::string& path) {
  auto inputs = database::inputs_from_manifest(assets::default_manifest_path());
  if (!inputs) die(inputs.error().message);
  std::vector<database::BuildInput> chosen;
  for (const auto& in : *inputs)
    if (in.name == object || in.name == "hex_nut" || in.name == "cuboid" || in.name == "sphere_r5" ||
        in.name == "cylinder_r3_h10")
      chosen.push_back(in);
  const auto t0 = Clock::now();
  auto built = database::build_database(chosen, database::DatabaseParams{}, path);
  if (!built) die(built.error().message);
  std::printf("database: %zu objects, built in %.1f s\n", chosen.size(), ms_since(t0) / 1000.0);
}

// Frames until `done` (after the frame) or `max_frames`; returns the frame times.
template <class Done>
std::vector<double> frames_until(Viewer& v, Done done, int max_frames) {
  std::vector<double> times;
  for (int i = 0; i < max_frames; ++i) {
    times.push_back(v.frame());
    if (done()) break;
  }
  return times;
}

void print_times(const char* what, const std::vector<double>& t) {
  std::printf("  %-58s %4zu frames  p50 %6.1f ms  p95 %6.1f ms  max %6.1f ms\n", what, t.size(),
              percentile(t, 0.5), percentile(t, 0.95),
              t.empty() ? 0.0 : *std::max_element(t.begin(), t.end()));
}

struct OpenTimes {
  double first_frame_ms = 0, first_results_ms = 0;
  bool from_cache = false;
};

OpenTimes open_session_timed(Viewer& v, const std::string& session) {
  OpenTimes t;
  const auto t0 = Clock::now();
  if (Status s = v.model.open_session(session); !s) die(s.error().message);
  v.frame();
  t.first_frame_ms = ms_since(t0);
  v.note_input();  // opening is an input event; then the GLFW loop's pacing
  for (int i = 0; i < 100000 && !v.model.current(); ++i) {
    v.wait_for_next_frame();
    v.frame();
  }
  t.first_results_ms = ms_since(t0);
  t.from_cache = v.model.run_summary().from_cache;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // figures show as they come (runs are long under load)
  std::string object = "hex_nut";
  int play_only = 0;
  int idle_only = 0;          // --idle N: only draw N idle frames (engine idle, last step), for perf
  bool full_quality = false;  // --full-quality: no point budget while streaming (the viewer before session 7)
                              // // --play N: only play the cached steps N times (for perf), then exit
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--play" && i + 1 < argc)
      play_only = std::atoi(argv[++i]);
    else if (a == "--all-backgrounds")
      draw_all_backgrounds = true;
    else if (a == "--idle" && i + 1 < argc)
      idle_only = std::atoi(argv[++i]);
    else if (a == "--full-quality")
      full_quality = true;
    else
      object = a;
  }
  // One folder per process: two builds can run side by side (A/B in the same window).
  const fs::path dir = fs::temp_directory_path() / ("bench_viewer_frame." + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string session = (dir / "session.hsession").string(), db = (dir / "objects.hdb").string();
  const int sensels = write_dense_session(session);
  std::printf("3-D Scene while a re-run streams: %s\n",
              full_quality
                  ? "the full cloud every frame (--full-quality)"
                  : "older contacts within a point budget (widgets/scene_detail.hpp), as the GLFW viewer");
  std::printf("session: %d steps, %d pads of %dx%d sensels at %.0f mm (crate tiles), %d contact sensels\n",
              kSteps, kPads, kPadRows, kPadCols, 1000 * kPitch, sensels);
  build_database(object, db);

  auto context = app::OsMesaContext::create(kWidth, kHeight);
  if (!context) die(context.error().message);
  widgets::create_imgui_context({1.0f, ""});
  if (Status s = widgets::init_gl_renderer(); !s) die(s.error().message);
  ImGui::GetIO().DisplaySize = ImVec2(kWidth, kHeight);
  ImGui::GetIO().DeltaTime = 1.0f / 60.0f;

  {
    // 3. Open to first frame: no stored results (the engine starts), then with them (the cache).
    auto cold = std::make_unique<Viewer>(!full_quality);
    if (Status s = cold->model.open_database(db); !s) die(s.error().message);
    const OpenTimes no_results = open_session_timed(*cold, session);
    const auto run0 = Clock::now();
    cold->model.wait_for_run();
    const double run_s = ms_since(run0) / 1000.0 + no_results.first_results_ms / 1000.0;
    cold.reset();
    auto warm = std::make_unique<Viewer>(!full_quality);
    if (Status s = warm->model.open_database(db); !s) die(s.error().message);
    const OpenTimes cached = open_session_timed(*warm, session);
    warm->model.wait_for_run();
    const int last = warm->model.steps() - 1;
    warm->model.set_step(last);
    warm->frame();
    const auto& snap = warm->model.current();
    if (!snap) die("no results at the last step");
    std::printf("step %d: %zu contact points (cumulative), %zu free-space points shown; full run %.1f s\n",
                last, snap->cumulative_cloud.size(), snap->free_space_cloud.size(), run_s);

    if (play_only > 0 || idle_only > 0) {  // perf: only new-step frames (--play) or idle frames (--idle)
      std::vector<double> t, cpu;
      const int frames = play_only > 0 ? play_only * (last + 1) : idle_only;
      for (int f = 0; f < frames; ++f) {
        if (play_only > 0) warm->model.set_step(f % (last + 1));
        timespec c0{}, c1{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
        t.push_back(warm->frame());
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
        cpu.push_back(1e3 * (c1.tv_sec - c0.tv_sec) + 1e-6 * (c1.tv_nsec - c0.tv_nsec));
      }
      print_times(play_only > 0 ? "engine idle, a new step every frame (layers rebuilt)"
                                : "engine idle, last step (nothing rebuilt)",
                  t);
      print_times("  CPU time of those frames (all threads)", cpu);
      std::printf("  window backgrounds left out or reduced: %d of %d draw lists%s\n",
                  warm->backgrounds.dropped, warm->backgrounds.windows,
                  draw_all_backgrounds ? " (--all-backgrounds)" : "");
      warm.reset();
      widgets::shutdown_gl_renderer();
      widgets::destroy_imgui_context();
      fs::remove_all(dir);
      return 0;
    }
    // 1. Frame times. Baseline: engine idle, last step (cached results).
    std::printf("frame time at %dx%d (whole window, OSMesa llvmpipe):\n", kWidth, kHeight);
    const std::vector<double> idle = frames_until(
        *warm, [] { return false; }, 120);
    print_times("engine idle, last step (baseline)", idle);
    std::vector<double> playing;
    for (int k = 0; k <= last; ++k) {
      warm->model.set_step(k);
      playing.push_back(warm->frame());
    }
    print_times("engine idle, a new step every frame (layers rebuilt)", playing);

    // The engine re-runs (new parameter hash), the view follows the newest computed step. The loop is
    // the GLFW viewer's (wait_for_next_frame: frames when a step is published, else every
    // kRunningWaitSeconds), so the worker gets the CPU the real viewer leaves it: how many steps
    // reach the screen and how long the re-run takes are printed beside the frame times, against the
    // cold open's run (the worker alone, no frames drawn).
    recognition::RecognitionParams changed = warm->model.params();
    const auto rerun_pass = [&](const char* what, bool back_to_back, double max_seconds) {
      changed.num_triplets += 1;
      const auto t0 = Clock::now();
      warm->model.set_params(changed);
      warm->note_input();                 // the edit was an input event
      std::vector<double> all, new_step;  // all frames; the frames that showed a new step
      std::shared_ptr<const engine::StepResult> shown;
      int reached = 0;
      while (warm->model.engine_running() && ms_since(t0) < 1000.0 * max_seconds) {
        if (!back_to_back) warm->wait_for_next_frame();
        if (warm->model.published() > 0) warm->model.set_step(warm->model.published() - 1);
        all.push_back(warm->frame());
        if (warm->model.current() && warm->model.current() != shown) {
          new_step.push_back(all.back());
          ++reached;
        }
        shown = warm->model.current();
      }
      const double wall_s = ms_since(t0) / 1000.0;
      const bool done = !warm->model.engine_running();
      double after_ms = 0.0;  // the first frame after the run: the full cloud is drawn again
      if (done) {
        warm->wait_for_next_frame();
        after_ms = warm->frame();
      }
      std::printf("  %s:\n", what);
      print_times("  all frames", all);
      print_times("  the frames showing a new step (3-D rebuilt)", new_step);
      std::printf("    new steps on screen %d of %d; re-run %s %.1f s (the worker alone: %.1f s)\n", reached,
                  warm->model.steps(), done ? "finished in" : "NOT finished after", wall_s, run_s);
      if (done) std::printf("    the first frame after the run (the whole cloud again): %.1f ms\n", after_ms);
      warm->model.cancel_engine();
      warm->model.wait_for_run();
      return all;
    };
    const std::vector<double> rerun = rerun_pass(
        "engine re-running, view follows the newest step, frames paced as the GLFW loop", false, 120.0);
    const double p95_idle = percentile(idle, 0.95), p95_rerun = percentile(rerun, 0.95);
    std::printf("  re-running / idle p95: %.2fx; budget p95 <= 33 ms: %s (%.1f ms)\n",
                p95_idle > 0 ? p95_rerun / p95_idle : 0.0, p95_rerun <= 33.0 ? "met" : "NOT met", p95_rerun);
    (void)rerun_pass("engine re-running, frames back to back for 20 s (the old bench's loop: no pacing)",
                     true, 20.0);

    // 2. Parameter change to the first updated step on screen (step 0 shown; each value is new), in
    // the GLFW loop: the edit is an input event, then frames are paced until the step is published.
    warm->model.set_step(0);
    warm->model.wait_for_run();
    warm->frame();
    std::vector<double> latency, restart, compute, mapping, to_screen;  // where the latency goes
    for (int i = 0; i < 5; ++i) {
      const auto before = warm->model.current();
      changed.num_triplets += 1;
      const auto t0 = Clock::now();
      warm->model.set_params(changed);  // cancels the running run (joins its worker) and starts anew
      restart.push_back(ms_since(t0));
      warm->note_input();
      for (int f = 0; f < 100000; ++f) {
        warm->wait_for_next_frame();
        warm->frame();
        if (warm->model.current() && warm->model.current() != before) break;
      }
      latency.push_back(ms_since(t0));
      compute.push_back(warm->model.current()->times.total_ms);  // the worker's step 0 (wall time)
      mapping.push_back(warm->model.current()->times.mapping_ms);
      to_screen.push_back(latency.back() - restart.back() - compute.back());
      warm->model.cancel_engine();
    }
    std::printf("parameter change to the first updated step on screen (5 changes of num_triplets):\n");
    std::printf("  p50 %.0f ms  max %.0f ms; budget <= 500 ms: %s\n", percentile(latency, 0.5),
                *std::max_element(latency.begin(), latency.end()),
                *std::max_element(latency.begin(), latency.end()) <= 500.0 ? "met" : "NOT met");
    std::printf(
        "  p50 of: set_params (cancel, join, start) %.0f ms, step 0 in the worker %.0f ms (mapping %.0f ms), "
        "the rest (worker start-up, recogniser set-up, frames) %.0f ms\n",
        percentile(restart, 0.5), percentile(compute, 0.5), percentile(mapping, 0.5),
        percentile(to_screen, 0.5));

    std::printf("open session to first frame (database open):\n");
    std::printf(
        "  no stored results: first frame %.0f ms, first results on screen %.0f ms (step 0 computed)\n",
        no_results.first_frame_ms, no_results.first_results_ms);
    std::printf("  stored results:    first frame %.0f ms, first results on screen %.0f ms (%s)\n",
                cached.first_frame_ms, cached.first_results_ms,
                cached.from_cache ? "from the cache" : "computed");
    std::printf("  budget <= 1000 ms to the first frame: %s\n",
                std::max(no_results.first_frame_ms, cached.first_frame_ms) <= 1000.0 ? "met" : "NOT met");
    warm.reset();
  }
  widgets::shutdown_gl_renderer();
  widgets::destroy_imgui_context();
  fs::remove_all(dir);
  return 0;
}
