// Recognition by parts on a recorded edge-following session (simulator, ground preset): the regions
// segmented from PC_cum lie on the true part at the ground-truth pose (frames of the session, the
// edges and T_object_part agree), and the run produces regions, matches and requests every step.

#include <gtest/gtest.h>

#include "core/engine/engine.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/mapping/session_edges.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/parts/part_db_build.hpp"
#include "core/parts/parts_session.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/session_store.hpp"
#include "tests/database/database_test_util.hpp"

namespace haptoscope::parts {
namespace {

class PartsSessionTest : public database::testing::TempDirTest {};

TEST_F(PartsSessionTest, RegionsLieOnTheTruePartAndEveryStepReports) {
  const auto box = box_input("box");
  auto built = database::build_database({box}, database::testing::test_params(), path("db.hdb"));
  ASSERT_TRUE(built) << built.error().message;
  ASSERT_TRUE(build_database_parts(path("db.hdb"), {box}, PartBuildParams{}));
  auto db = database::load_database(path("db.hdb"));
  ASSERT_TRUE(db);
  auto parts = load_part_database(*db, path("db.hdb"));
  ASSERT_TRUE(parts) << parts.error().message;

  recording::RecordOptions o;
  o.mesh_path = box.mesh_path;
  o.preset = "ground";
  o.strategy = recording::Strategy::edge_following;
  o.steps = 15;
  o.seed = 1;
  o.T_world_object = geometry::pose_from_xyz_rpy(0.01, -0.02, 0.015, 0.3, 0.2, 0.1);
  o.out_path = path("box.hsession");
  ASSERT_TRUE(recording::record_session(o));
  auto session = session::read_session(o.out_path);
  ASSERT_TRUE(session) << session.error().message;

  // The regions of the last step against box#0 at the true pose.
  const PartsParams params;
  const auto maps = mapping::map_session(*session, engine::mapping_params_for(params.filter));
  const auto edges = mapping::cumulative_edges_of(session->steps, session->sensors);
  RegionTracker tracker(params.regions);
  const std::vector<Region> regions = tracker.update(edges, maps.back().cumulative_cloud);
  ASSERT_FALSE(regions.empty());
  const geometry::Pose T_world_part =
      session->ground_truth.T_world_object.back() * parts->info[0].T_object_part;
  geometry::Cloud true_part;
  for (const auto& p : parts->parts.objects[0].model.fine_points) true_part.push_back(T_world_part * p);
  const geometry::KdTree tree(true_part);
  std::size_t near = 0, total = 0;
  for (const Region& r : regions)
    for (const auto& p : r.points) {
      ++total;
      near += tree.nearest(p).distance < 0.006 ? 1 : 0;
    }
  EXPECT_GT(static_cast<double>(near) / static_cast<double>(total), 0.8) << near << " of " << total;

  int steps = 0, with_regions = 0, with_request = 0;
  ASSERT_TRUE(run_parts_session(*session, *parts, params, 3, [&](const PartsSessionStep& s) {
    ++steps;
    with_regions += s.out.regions.empty() ? 0 : 1;
    with_request += s.out.request ? 1 : 0;
    // No request only when every region is recognised and the top object holds all its parts (the
    // box has one part).
    if (!s.out.request)
      for (const RegionReport& r : s.out.regions)
        if (r.status != RegionStatus::deleted) {
          EXPECT_TRUE(r.exit.recognised) << "step " << s.step << " region " << r.id;
        }
  }));
  EXPECT_EQ(steps, 15);
  EXPECT_GT(with_regions, 5);
  EXPECT_GT(with_request, 0);
}

}  // namespace
}  // namespace haptoscope::parts
