#pragma once
// Shared by the viewer tests: a small recorded session (box, ground preset) and database (box, slab),
// made once per build tree with the real CLI (under a file lock: ctest runs tests in parallel), with
// the recognition results already stored in the session, so that each test renders from the cache.
// Renders go through the real headless path (haptoscope-render, OSMesa) and are read back as PNG.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

namespace haptoscope::viewer_test {

namespace fs = std::filesystem;

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline CommandRun run_command(const std::string& cmd) {
  CommandRun r;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Light BRICPSF parameters so that the one recognition run stays quick.
inline const char* kLightParams =
    "--set num_hypotheses=20 --set num_triplets=4 --set registrations_per_triplet=50 --set "
    "pruning_neighbours=300";

inline CommandRun render(const std::string& args) {
  return run_command(std::string("env -u DISPLAY ") + HAPTOSCOPE_RENDER_EXE + " render " + args + " " +
                     kLightParams);
}
inline CommandRun figure(const std::string& args) {
  return run_command(std::string("env -u DISPLAY ") + HAPTOSCOPE_RENDER_EXE + " figure " + args);
}

inline void write_box_obj(const fs::path& p, double hx, double hy, double hz) {
  std::ofstream obj(p);
  for (int i = 0; i < 8; ++i)
    obj << "v " << ((i & 1) ? hx : -hx) << " " << ((i & 2) ? hy : -hy) << " " << ((i & 4) ? hz : -hz) << "\n";
  obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

// A folder of test data under the build tree, made by `make` (true on success) once per renderer build:
// made again when the renderer was rebuilt (parameters, methods or the format may have changed);
// concurrent test processes wait on a lock file.
inline fs::path renderer_stamped_data(const std::string& name,
                                      const std::function<bool(const fs::path&)>& make) {
  const fs::path d = fs::path(HAPTOSCOPE_BINARY_DIR) / "tests" / name;
  fs::create_directories(d);
  const int lock = ::open((d / "lock").c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  const std::string stamp =
      std::to_string(fs::last_write_time(HAPTOSCOPE_RENDER_EXE).time_since_epoch().count());
  std::string ready;
  if (std::ifstream in(d / "ready"); in) std::getline(in, ready);
  if (ready != stamp && make(d)) std::ofstream(d / "ready") << stamp << "\n";
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return d;
}

// The shared data: data_dir()/box.hsession (results stored) and data_dir()/objects.hdb.
inline const fs::path& data_dir() {
  static const fs::path dir = renderer_stamped_data("viewer_data", [](const fs::path& d) {
    fs::remove(d / "box.hsession");
    fs::remove(d / "objects.hdb");
    fs::create_directories(d / "meshes");
    write_box_obj(d / "meshes" / "box.obj", 0.03, 0.02, 0.015);
    write_box_obj(d / "meshes" / "slab.obj", 0.04, 0.04, 0.005);
    const std::string exe = HAPTOSCOPE_EXE;
    auto rec =
        run_command(exe + " record --mesh " + (d / "meshes" / "box.obj").string() +
                    " --preset ground --steps 4 --seed 7 --pose 0.01,0.005,0,0,0,0.4 --quiet --force --out " +
                    (d / "box.hsession").string());
    EXPECT_EQ(rec.exit_code, 0) << rec.output;
    auto db =
        run_command(exe + " db build " + (d / "meshes").string() + " --out " + (d / "objects.hdb").string());
    EXPECT_EQ(db.exit_code, 0) << db.output;
    // One render runs the recognition and stores its results in the session (the cache).
    auto first = render((d / "box.hsession").string() + " --db " + (d / "objects.hdb").string() +
                        " --step 0 --panel scene --size 64x64 --out " + (d / "warmup.png").string());
    EXPECT_EQ(first.exit_code, 0) << first.output;
    return rec.exit_code == 0 && db.exit_code == 0 && first.exit_code == 0;
  });
  return dir;
}

// A per-test scratch folder with its own copy of the session (tests never share a file they write).
inline fs::path scratch_dir() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path d =
      fs::temp_directory_path() / ("haptoscope_viewer_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(data_dir() / "box.hsession", d / "box.hsession");
  return d;
}

inline std::string session_args(const fs::path& scratch) {
  return (scratch / "box.hsession").string() + " --db " + (data_dir() / "objects.hdb").string();
}

inline nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

inline void write_json(const fs::path& p, const nlohmann::json& j) { std::ofstream(p) << j.dump(2); }

inline cv::Mat read_png(const fs::path& p) { return cv::imread(p.string(), cv::IMREAD_COLOR); }  // BGR

}  // namespace haptoscope::viewer_test
