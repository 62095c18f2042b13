// rebuild_movable_map: for a run served from the results cache (which stores no clouds), the map a
// bricpsf-movable hypothesis carries, rebuilt from its stored per-step ICP corrections and the
// session's measurements, equals the map the computed run held in its snapshot — for every
// hypothesis at every step of a recorded movable session.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/database/database_build.hpp"
#include "core/engine/engine.hpp"
#include "core/engine/movable_maps.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::engine {
namespace {

namespace fs = std::filesystem;

void write_box(const fs::path& p, double hx, double hy, double hz) {
  std::ofstream obj(p);
  for (int i = 0; i < 8; ++i)
    obj << "v " << ((i & 1) ? hx : -hx) << " " << ((i & 2) ? hy : -hy) << " " << ((i & 4) ? hz : -hz) << "\n";
  obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

TEST(MovableMaps, RebuiltFromTheCacheEqualsTheComputedRunsMaps) {
  const fs::path dir = fs::temp_directory_path() / ("haptoscope_movable_maps_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  write_box(dir / "meshes" / "box.obj", 0.03, 0.02, 0.015);
  write_box(dir / "meshes" / "slab.obj", 0.04, 0.04, 0.005);
  recording::RecordOptions o;
  o.mesh_path = (dir / "meshes" / "box.obj").string();
  o.preset = "movable";
  o.steps = 5;
  o.seed = 3;
  o.out_path = (dir / "box.hsession").string();
  auto rec = recording::record_session(o);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  auto inputs = database::inputs_from_paths({(dir / "meshes").string()}, "m", 0.0);
  ASSERT_TRUE(inputs.ok()) << inputs.error().message;
  ASSERT_TRUE(
      database::build_database(*inputs, database::DatabaseParams{}, (dir / "objects.hdb").string()).ok());
  auto db = database::load_database((dir / "objects.hdb").string());
  ASSERT_TRUE(db.ok()) << db.error().message;
  auto session = session::read_session(o.out_path);
  ASSERT_TRUE(session.ok()) << session.error().message;

  recognition::RecognitionParams p;  // light, so the test stays quick
  p.num_hypotheses = 20;
  p.num_triplets_movable = 6;
  p.registrations_per_triplet = 50;
  p.pruning_neighbours = 300;
  Engine computed, cached;
  ASSERT_TRUE(computed.start(*session, *db, recognition::Method::bricpsf_movable, p).ok());  // runs, stores
  const RunSummary sa = computed.wait();
  ASSERT_EQ(sa.state, RunState::finished) << sa.error;
  ASSERT_TRUE(sa.stored) << sa.store_error;
  ASSERT_TRUE(cached.start(*session, *db, recognition::Method::bricpsf_movable, p).ok());
  const RunSummary sb = cached.wait();
  ASSERT_TRUE(sb.from_cache) << sb.cache_error;

  int compared = 0, evolved = 0;
  for (int k = 0; k < computed.published(); ++k) {
    const auto& a = computed.at(k)->hypotheses;
    const auto& b = cached.at(k)->hypotheses;
    ASSERT_EQ(a.size(), b.size()) << "step " << k;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].hypothesis.id, b[i].hypothesis.id);
      EXPECT_TRUE(b[i].map.empty()) << "the cache holds no maps (else nothing needs rebuilding)";
      const geometry::Cloud rebuilt = rebuild_movable_map(*session, p, b[i], k);
      ASSERT_EQ(rebuilt.size(), a[i].map.size()) << "step " << k << " rank " << i;
      for (std::size_t j = 0; j < rebuilt.size(); ++j)
        ASSERT_LT((rebuilt[j] - a[i].map[j]).norm(), 1e-12)
            << "step " << k << " rank " << i << " point " << j;
      ++compared;
      evolved += a[i].hypothesis.origin_step < k && !a[i].map.empty();
    }
  }
  EXPECT_GT(compared, 20);
  EXPECT_GT(evolved, 5) << "hypotheses carried over steps (whose maps merge several measurements)";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace haptoscope::engine
