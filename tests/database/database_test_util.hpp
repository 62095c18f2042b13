#pragma once
// Helpers for the database tests: small meshes written to a per-test temporary folder.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/database/database_build.hpp"
#include "core/sim/mesh_primitives.hpp"

namespace haptoscope::database::testing {

inline void write_obj(const sim::Mesh& mesh, const std::string& path, const std::string& comment = "") {
  std::ofstream f(path);
  f.precision(17);
  if (!comment.empty()) f << "# " << comment << "\n";
  for (const auto& v : mesh.vertices) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : mesh.triangles) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

// Defaults with fewer coverage samples: the tests stay fast, the figures stay meaningful.
inline DatabaseParams test_params() {
  DatabaseParams p;
  p.coverage_samples = 20000;
  return p;
}

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("haptoscope_db_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A 6 x 4 x 3 cm box and a 4 cm radius sphere as OBJ files (metres).
  BuildInput box_input(const std::string& name = "box") const {
    write_obj(sim::make_box({0.06, 0.04, 0.03}), path(name + ".obj"));
    return BuildInput{name, path(name + ".obj"), "", "test", "CC0-1.0", "m", 0.0, {"test"}};
  }
  BuildInput sphere_input(const std::string& name = "sphere") const {
    write_obj(sim::make_icosphere(0.04, 3), path(name + ".obj"));
    return BuildInput{name, path(name + ".obj"), "", "test", "CC0-1.0", "m", 0.0, {"test"}};
  }

  std::filesystem::path dir_;
};

}  // namespace haptoscope::database::testing
