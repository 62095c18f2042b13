// `haptoscope render` and `haptoscope figure` through the main executable: it must find the headless
// renderer beside itself and exec it (OSMesa, no display), and the PNG it writes must have the asked
// size and be reproduced by `figure` from the recipe written beside it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/cli/cli_support.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<unsigned char> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Width and height from a PNG's IHDR chunk (big-endian at bytes 16..23).
std::pair<std::uint32_t, std::uint32_t> png_size(const std::vector<unsigned char>& png) {
  const auto be32 = [&](std::size_t o) {
    return (std::uint32_t{png[o]} << 24) | (std::uint32_t{png[o + 1]} << 16) |
           (std::uint32_t{png[o + 2]} << 8) | std::uint32_t{png[o + 3]};
  };
  if (png.size() < 24) return {0, 0};
  return {be32(16), be32(20)};
}

TEST(CliRender, RenderAndFigureThroughTheMainExecutable) {
  const fs::path dir = fs::temp_directory_path() / ("haptoscope_cli_render_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  haptoscope::cli_test::write_box_obj(dir / "meshes" / "box.obj", 30, 20, 15);  // mm
  haptoscope::cli_test::write_box_obj(dir / "meshes" / "cube.obj", 20, 20, 20);
  const std::string session = (dir / "box.hsession").string(), db = (dir / "objects.hdb").string();
  auto r = haptoscope::cli_test::run_haptoscope(
      "record --mesh " + (dir / "meshes" / "box.obj").string() +
      " --units mm --preset ground --steps 3 --seed 5 --quiet --out " + session);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = haptoscope::cli_test::run_haptoscope("db build " + (dir / "meshes").string() +
                                           " --units mm --quiet --out " + db);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const fs::path png = dir / "tactile.png";
  r = haptoscope::cli_test::run_command(
      "env -u DISPLAY " + std::string(HAPTOSCOPE_EXE) + " render " + session + " --db " + db +
      " --step 2 --panel tactile --size 640x400 --out " + png.string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto bytes = read_bytes(png);
  const auto [w, h] = png_size(bytes);
  EXPECT_EQ(w, 640u);
  EXPECT_EQ(h, 400u);
  ASSERT_TRUE(fs::exists(dir / "tactile.json")) << "no recipe beside the figure";

  const fs::path again = dir / "again.png";
  r = haptoscope::cli_test::run_command("env -u DISPLAY " + std::string(HAPTOSCOPE_EXE) + " figure " +
                                        (dir / "tactile.json").string() + " --out " + again.string() +
                                        " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_bytes(again), bytes) << "figure RECIPE.json does not reproduce the render";

  r = haptoscope::cli_test::run_haptoscope("render " + session + " --db " + db +
                                           " --step 2 --panel no_such_panel --out " +
                                           (dir / "x.png").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no_such_panel"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
