#pragma once
// The fixture the engine tests and the annotation-engine tests share: one box session recorded with
// the ground preset and one small database (box, slab) per suite, built in SetUpTestSuite; each test
// gets its own copy of the session (so its results table starts empty) at path_, read into session_.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/database/database.hpp"
#include "core/database/database_build.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::test {

// An axis-aligned box of half extents (hx, hy, hz) m as a Wavefront OBJ.
inline void write_box_obj(const std::filesystem::path& p, double hx, double hy, double hz) {
  std::ofstream obj(p);
  for (int i = 0; i < 8; ++i)
    obj << "v " << ((i & 1) ? hx : -hx) << " " << ((i & 2) ? hy : -hy) << " " << ((i & 4) ? hz : -hz) << "\n";
  obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

// A light BRICPSF so the tests stay quick.
inline recognition::RecognitionParams small_bricpsf_params() {
  recognition::RecognitionParams p;
  p.num_hypotheses = 20;
  p.num_triplets = 4;
  p.registrations_per_triplet = 50;
  p.pruning_neighbours = 300;
  return p;
}

// `Steps` recorded steps with simulator seed `Seed` (each instantiation has its own files).
template <int Steps, std::uint64_t Seed>
class RecordedBoxTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    namespace fs = std::filesystem;
    const std::string suite = ::testing::UnitTest::GetInstance()->current_test_suite()->name();
    dir_ = fs::temp_directory_path() / ("haptoscope_" + suite + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    write_box_obj(dir_ / "meshes" / "box.obj", 0.03, 0.02, 0.015);
    write_box_obj(dir_ / "meshes" / "slab.obj", 0.04, 0.04, 0.005);

    recording::RecordOptions o;
    o.mesh_path = (dir_ / "meshes" / "box.obj").string();
    o.preset = "ground";
    o.steps = Steps;
    o.seed = Seed;
    o.out_path = (dir_ / "box.hsession").string();
    auto rec = recording::record_session(o);
    ASSERT_TRUE(rec.ok()) << rec.error().message;

    auto inputs = database::inputs_from_paths({(dir_ / "meshes").string()}, "m", 0.0);
    ASSERT_TRUE(inputs.ok()) << inputs.error().message;
    auto built =
        database::build_database(*inputs, database::DatabaseParams{}, (dir_ / "objects.hdb").string());
    ASSERT_TRUE(built.ok()) << built.error().message;
    auto db = database::load_database((dir_ / "objects.hdb").string());
    ASSERT_TRUE(db.ok()) << db.error().message;
    db_ = new database::Database(std::move(*db));
  }
  static void TearDownTestSuite() {
    delete db_;
    db_ = nullptr;
    std::filesystem::remove_all(dir_);
  }
  void SetUp() override {
    ASSERT_NE(db_, nullptr);
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    path_ = (dir_ / (name + ".hsession")).string();
    std::filesystem::copy_file(dir_ / "box.hsession", path_,
                               std::filesystem::copy_options::overwrite_existing);
    auto s = session::read_session(path_);
    ASSERT_TRUE(s.ok()) << s.error().message;
    session_ = std::move(*s);
  }

  static recognition::RecognitionParams small_params() { return small_bricpsf_params(); }

  static inline std::filesystem::path dir_;
  static inline database::Database* db_ = nullptr;
  std::string path_;
  session::Session session_;
};

}  // namespace haptoscope::test
