// A small end-to-end accuracy check (issue 4 §4, the CI version of scripts/accuracy): six recorded
// ground-preset sessions (two seeds each of three asymmetric objects made of boxes) against a
// database of those three objects, evaluated with `haptoscope eval`.
//
// Why the floor means something: with 3 objects a recogniser that ranks at random is right 1/3 of
// the time per run, so 5 or more of 6 runs correct happens by chance with probability
// 6 (1/3)^5 (2/3) + (1/3)^6 = 13/729 < 2 %. Random or wrongly composed poses (T^-1 instead of T, the
// object frame mixed up with the world frame) put the object's points centimetres away: the pose
// error would sit near its 40 mm bound, far above the 5 mm ceiling. The objects have no rotational
// symmetry, so a correct recognition has one right pose.
//
// Both pipelines run: BRICPSF with free space (the default, Eq 5.1-5.4) and with --no-free-space
// (contact only: features, Batch RANSAC, ICP, Eq 4.1/4.2 evaluation, BRICPSF state). Each must meet
// the floor and the ceiling, and free space must not lower the number of correct runs. This used to
// fail with free space (2 of 6 correct, docs/accuracy.md): PC_free took the free OctoMap cell nearest
// each res_free cube's centre, which could sit millimetres from the true surface and penalise the
// true pose (Eq 5.3, d_thresh = res_free / 2). Now only wholly free cubes give a point, at their
// centre (core/mapping/free_space_map.hpp), and both pipelines find 6 of 6.

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

struct Part {
  std::array<double, 3> centre, half;  // mm
};

// Closed boxes (outward quads) in one OBJ: a rigid object made of overlapping parts.
void write_parts_obj(const fs::path& p, const std::vector<Part>& parts) {
  std::ofstream obj(p);
  int base = 1;
  for (const Part& part : parts) {
    for (int i = 0; i < 8; ++i)
      obj << "v " << part.centre[0] + ((i & 1) ? part.half[0] : -part.half[0]) << " "
          << part.centre[1] + ((i & 2) ? part.half[1] : -part.half[1]) << " "
          << part.centre[2] + ((i & 4) ? part.half[2] : -part.half[2]) << "\n";
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces)
      obj << "f " << base + f[0] << " " << base + f[1] << " " << base + f[2] << " " << base + f[3] << "\n";
    base += 8;
  }
}

TEST(CliAccuracy, SmallDatabaseFloorAndPoseCeiling) {
  const fs::path dir = fs::temp_directory_path() / ("haptoscope_cli_accuracy_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  write_parts_obj(dir / "meshes" / "ell.obj", {{{0, 0, 0}, {40, 10, 10}}, {{-30, 25, 0}, {10, 15, 10}}});
  write_parts_obj(dir / "meshes" / "tee.obj", {{{0, 0, 0}, {35, 8, 8}}, {{10, 0, 28}, {8, 8, 20}}});
  write_parts_obj(dir / "meshes" / "stair.obj",
                  {{{0, 0, 0}, {30, 20, 8}}, {{10, 0, 16}, {20, 20, 8}}, {{20, 0, 32}, {10, 20, 8}}});
  auto r = haptoscope::cli_test::run_haptoscope_apart(
      "db build " + (dir / "meshes").string() + " --units mm --quiet --out " + (dir / "objects.hdb").string(),
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output << r.err;

  constexpr int kSteps = 8;
  std::string sessions;
  for (const char* object : {"ell", "tee", "stair"})
    for (const char* seed : {"11", "22"}) {
      const fs::path out = dir / (std::string(object) + "_" + seed + ".hsession");
      r = haptoscope::cli_test::run_haptoscope_apart(
          "record --mesh " + (dir / "meshes" / object).string() + ".obj --units mm --preset ground --steps " +
              std::to_string(kSteps) + " --seed " + seed + " --quiet --out " + out.string(),
          dir);
      ASSERT_EQ(r.exit_code, 0) << r.output << r.err;
      sessions += ' ';
      sessions += out.string();
    }
  // Last-step correct runs of one pipeline, after checking its floor and pose ceiling.
  const auto evaluate = [&](const std::string& flags) -> int {
    const auto e =
        haptoscope::cli_test::run_haptoscope_apart("eval --db " + (dir / "objects.hdb").string() + " " +
                                                       sessions + " --method bricpsf" + flags + " --json",
                                                   dir);
    EXPECT_EQ(e.exit_code, 0) << flags << ": " << e.err;
    const auto j = nlohmann::json::parse(e.output, nullptr, false);
    if (!j.is_object() || j["runs"] != 6 || j["per_step"].size() != static_cast<std::size_t>(kSteps)) {
      ADD_FAILURE() << flags << ": unexpected eval output: " << e.output;
      return -1;
    }
    const auto& last = j["per_step"][kSteps - 1];
    EXPECT_GE(last["correct_runs"].get<int>(), 5)
        << flags << ": recognition at chance level (1/3): " << last.dump();
    EXPECT_LE(last["pose_error_m"].get<double>(), 0.005)
        << flags << ": pose error of the correct runs: " << last.dump();
    EXPECT_LE(last["orientation_error_rad"].get<double>(), 0.1) << flags << ": " << last.dump();
    return last["correct_runs"].get<int>();
  };
  const int with_free_space = evaluate("");
  const int contact_only = evaluate(" --no-free-space");
  EXPECT_GE(with_free_space, contact_only) << "free space lowers the recognition rate";
  fs::remove_all(dir);
}

}  // namespace
