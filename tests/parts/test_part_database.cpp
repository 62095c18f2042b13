// The part database (thesis §9.2, docs/parts.md): edges from the mesh's sharp features merged by the
// cumulative-edge rule, parts = edge points + surface points within surface_distance, dense / sparse
// clouds and features in the part frame, stored in the .hdb parts table and read back.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "core/database/part_store.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/mapping/session_edges.hpp"
#include "core/parts/exit_strategy.hpp"
#include "core/parts/mesh_edges.hpp"
#include "core/parts/part_builder.hpp"
#include "core/parts/part_db_build.hpp"
#include "core/parts/region_filter.hpp"
#include "core/sim/mesh_primitives.hpp"
#include "tests/database/database_test_util.hpp"
#include "tests/parts/parts_test_util.hpp"

namespace haptoscope::parts {
namespace {

TEST(MeshEdges, ABoxIsOneConnectedEdgeCoveringItsTwelveEdges) {
  const Eigen::Vector3d size(0.06, 0.04, 0.03);
  const mapping::CumulativeEdges edges = object_edges(sim::make_box(size), PartBuildParams{});
  ASSERT_EQ(edges.edges().size(), 1u);  // all 12 edges meet at the corners (§8.3 rule)
  const auto& e = edges.edges().front();
  EXPECT_TRUE(e.end_points.empty());  // closed: no vertex of sharp degree 1
  const auto truth = mapping::box_edges(size, geometry::Pose::Identity());
  EXPECT_GT(mapping::covered_length_share(truth, e.points, 0.0015), 0.99);
  // Every point lies on a true edge (within the 2 mm voxel leaf).
  for (const auto& p : e.points) {
    int on_faces = 0;
    for (int k = 0; k < 3; ++k) on_faces += std::abs(std::abs(p[k]) - size[k] / 2) < 0.0015 ? 1 : 0;
    EXPECT_GE(on_faces, 2) << p.transpose();
  }
}

TEST(MeshEdges, ACylinderHasTwoIndependentRimsAndNoSideEdges) {
  const sim::Mesh cyl = testing::make_cylinder(0.03, 0.10, 48);  // side facets 7.5 deg apart: not sharp
  const mapping::CumulativeEdges edges = object_edges(cyl, PartBuildParams{});
  ASSERT_EQ(edges.edges().size(), 2u);
  for (const auto& e : edges.edges()) {
    const double z = e.points.front().z();
    EXPECT_NEAR(std::abs(z), 0.05, 1e-9);
    for (const auto& p : e.points) {
      EXPECT_NEAR(p.z(), z, 1e-9);                          // a rim lies in its cap's plane ...
      EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.03, 0.0015);  // ... on the circle
    }
  }
}

class PartDatabaseTest : public database::testing::TempDirTest {};

TEST_F(PartDatabaseTest, BuildStoreAndReadBack) {
  testing::write_obj_cylinder(path("cyl.obj"));
  std::vector<database::BuildInput> inputs = {
      box_input("box"),
      database::BuildInput{"cyl", path("cyl.obj"), "", "test", "CC0-1.0", "m", 0.0, {"test"}}};
  auto built = database::build_database(inputs, database::testing::test_params(), path("db.hdb"));
  ASSERT_TRUE(built) << built.error().message;
  ASSERT_EQ(built->failed, 0u);

  // Before --parts: no parts, and the part recogniser's loader says how to build them.
  auto db = database::load_database(path("db.hdb"));
  ASSERT_TRUE(db);
  auto none = load_part_database(*db, path("db.hdb"));
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("--parts"), std::string::npos) << none.error().message;

  const PartBuildParams params;
  auto reports = build_database_parts(path("db.hdb"), inputs, params);
  ASSERT_TRUE(reports) << reports.error().message;
  ASSERT_EQ(reports->size(), 2u);
  auto records = database::read_parts(path("db.hdb"));
  ASSERT_TRUE(records) << records.error().message;
  int box_parts = 0, cyl_parts = 0;
  for (const database::PartRecord& r : *records) {
    (r.object_name == "box" ? box_parts : cyl_parts) += 1;
    const auto obj = db->find(r.object_name);
    ASSERT_TRUE(obj);
    const auto& model = db->objects[*obj].model;
    EXPECT_EQ(r.features.size(), r.sparse_points.size());
    EXPECT_GE(r.sparse_points.size(), 8u);
    // Every dense point, taken back to the object frame, is a fine point within surface_distance of
    // an edge point (brute force).
    const geometry::KdTree fine(model.fine_points);
    for (std::size_t i = 0; i < r.dense_points.size(); i += 7) {
      const Eigen::Vector3d p = r.T_object_part * r.dense_points[i];
      EXPECT_LT(fine.nearest(p).distance, 1e-9);
      double best = 1e9;
      for (const auto& e : r.edge_points) best = std::min(best, (r.T_object_part * e - p).norm());
      EXPECT_LE(best, params.surface_distance + 1e-9);
    }
    // The part frame is centred on the dense cloud.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : r.dense_points) mean += p;
    EXPECT_LT((mean / static_cast<double>(r.dense_points.size())).norm(), 1e-9);
  }
  EXPECT_EQ(box_parts, 1);
  EXPECT_EQ(cyl_parts, 2);
  // The summary `db info` shows.
  auto summary = database::read_parts_summary(path("db.hdb"));
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->rows.size(), 3u);
  EXPECT_NE(summary->params_json.find("mesh-sharp-edges"), std::string::npos);
  // The objects are untouched: the database still loads with the same content hash.
  auto again = database::load_database(path("db.hdb"));
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->info.content_hash, db->info.content_hash);

  // A region filter recognises the cylinder from a rim region seen at a known pose.
  auto part_db = load_part_database(*again, path("db.hdb"));
  ASSERT_TRUE(part_db) << part_db.error().message;
  ASSERT_EQ(part_db->size(), 3u);
  int rim = -1;
  for (std::size_t i = 0; i < part_db->size(); ++i)
    if (part_db->info[i].name == "cyl#1") rim = static_cast<int>(i);
  ASSERT_GE(rim, 0);
  const geometry::Pose T_world_part = geometry::pose_from_xyz_rpy(0.4, 0.1, 0.3, 0.2, -0.3, 0.5);
  geometry::Cloud region;  // the rim part's sparse cloud (5 mm) in the world
  for (const auto& p : part_db->parts.objects[static_cast<std::size_t>(rim)].model.coarse_points)
    region.push_back(T_world_part * p);
  RegionFilter filter(*part_db, PartsParams{}.filter, 5);
  filter.start({0, &region, nullptr});
  ASSERT_FALSE(filter.state().empty());
  const auto& top = filter.state().front().hypothesis;
  EXPECT_EQ(part_db->info[static_cast<std::size_t>(top.object)].object, *again->find("cyl"));
  const ExitDecision exit =
      exit_decision(part_db->parts.objects[static_cast<std::size_t>(top.object)].model.fine_points,
                    top.T_world_object, top.weight(), region, ExitParams{});
  EXPECT_TRUE(exit.recognised) << "overlap " << exit.overlap << " quality " << exit.quality;
}

TEST_F(PartDatabaseTest, DamagedPartRowsAreRefusedWithTheField) {
  auto built = database::build_database({box_input("box")}, database::testing::test_params(), path("db.hdb"));
  ASSERT_TRUE(built);
  ASSERT_TRUE(build_database_parts(path("db.hdb"), {box_input("box")}, PartBuildParams{}));
  // Cut the features blob of the part short.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path("db.hdb").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(raw, "UPDATE parts SET features = substr(features, 1, 100)", nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(raw);
  auto records = database::read_parts(path("db.hdb"));
  ASSERT_FALSE(records);
  EXPECT_NE(records.error().message.find("box#0 features"), std::string::npos) << records.error().message;
  // A part of an object the database does not hold is refused when writing.
  database::PartRecord stray;
  stray.object_name = "nope";
  const Status s = database::write_parts(path("db.hdb"), {stray}, "{}");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("nope#0"), std::string::npos) << s.error().message;
}

// Runs one SQL statement on the file (read-write), for constructing old or damaged files.
void exec_sql(const std::string& file, const char* sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &raw), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(raw, sql, nullptr, nullptr, &err);
  const std::string message = err != nullptr ? err : "";
  sqlite3_free(err);
  sqlite3_close(raw);
  ASSERT_EQ(rc, SQLITE_OK) << sql << ": " << message;
}

TEST_F(PartDatabaseTest, DistanceFieldsAreStoredAndLoadedAsBuilt) {
  testing::write_obj_cylinder(path("cyl.obj"));
  const std::vector<database::BuildInput> inputs = {
      box_input("box"),
      database::BuildInput{"cyl", path("cyl.obj"), "", "test", "CC0-1.0", "m", 0.0, {"test"}}};
  ASSERT_TRUE(database::build_database(inputs, database::testing::test_params(), path("db.hdb")));
  ASSERT_TRUE(build_database_parts(path("db.hdb"), inputs, PartBuildParams{}));
  auto db = database::load_database(path("db.hdb"));
  ASSERT_TRUE(db);
  auto records = database::read_parts(path("db.hdb"));
  ASSERT_TRUE(records) << records.error().message;
  ASSERT_EQ(records->size(), 3u);
  auto summary = database::read_parts_summary(path("db.hdb"));
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->parts_format, database::kPartsFormat);
  auto part_db = load_part_database(*db, path("db.hdb"));
  ASSERT_TRUE(part_db) << part_db.error().message;
  for (std::size_t i = 0; i < records->size(); ++i) {
    const database::PartRecord& r = (*records)[i];
    // Stored = a field built now from the dense cloud with the database's parameters, value for value.
    const geometry::DistanceField rebuilt(r.dense_points, db->info.params.distance_field);
    ASSERT_FALSE(r.distance_field.empty()) << r.object_name << "#" << r.part_index;
    EXPECT_EQ(r.distance_field.dims(), rebuilt.dims());
    EXPECT_EQ((r.distance_field.origin() - rebuilt.origin()).norm(), 0.0);
    EXPECT_EQ(r.distance_field.params().resolution, rebuilt.params().resolution);
    EXPECT_EQ(r.distance_field.values(), rebuilt.values());
    // The loaded part database uses it: distances against the brute-force nearest dense point.
    const auto& loaded = part_db->parts.objects[i].model;
    EXPECT_EQ(loaded.distance_field.values(), rebuilt.values());
    for (std::size_t k = 0; k < r.dense_points.size(); k += 97) {
      const Eigen::Vector3d q = r.dense_points[k] + Eigen::Vector3d(0.003, -0.002, 0.004);
      double exact = 1e9;
      for (const auto& p : r.dense_points) exact = std::min(exact, (p - q).norm());
      EXPECT_NEAR(loaded.distance_field.distance(q), exact, loaded.distance_field.max_error_inside());
    }
  }
}

TEST_F(PartDatabaseTest, PartsOfAnotherPartsFormatAreRefusedWithARebuildRequest) {
  ASSERT_TRUE(database::build_database({box_input("box")}, database::testing::test_params(), path("db.hdb")));
  ASSERT_TRUE(build_database_parts(path("db.hdb"), {box_input("box")}, PartBuildParams{}));
  auto db = database::load_database(path("db.hdb"));
  ASSERT_TRUE(db);
  // Parts format 1: parts written before the fields were stored (no part_fields, no meta key).
  exec_sql(path("db.hdb"), "DROP TABLE part_fields; DELETE FROM meta WHERE key = 'parts_format'");
  auto old = database::read_parts(path("db.hdb"));
  ASSERT_FALSE(old);
  EXPECT_NE(old.error().message.find("parts format 1 < 2"), std::string::npos) << old.error().message;
  EXPECT_NE(old.error().message.find("db build ... --out " + path("db.hdb") + " --parts"), std::string::npos)
      << old.error().message;
  auto old_db = load_part_database(*db, path("db.hdb"));
  ASSERT_FALSE(old_db);
  EXPECT_NE(old_db.error().message.find("parts format 1"), std::string::npos);
  auto summary = database::read_parts_summary(path("db.hdb"));  // `db info` still works
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(summary->parts_format, 1);
  EXPECT_EQ(summary->rows.size(), 1u);
  // Rebuilding the parts upgrades the file in place (the objects untouched).
  ASSERT_TRUE(build_database_parts(path("db.hdb"), {box_input("box")}, PartBuildParams{}));
  auto again = database::read_parts(path("db.hdb"));
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_EQ(again->size(), 1u);
  EXPECT_FALSE(again->front().distance_field.empty());
  auto reloaded = database::load_database(path("db.hdb"));
  ASSERT_TRUE(reloaded);
  EXPECT_EQ(reloaded->info.content_hash, db->info.content_hash);
  // A newer parts format.
  exec_sql(path("db.hdb"), "UPDATE meta SET value = '3' WHERE key = 'parts_format'");
  auto newer = database::read_parts(path("db.hdb"));
  ASSERT_FALSE(newer);
  EXPECT_NE(newer.error().message.find("newer Haptoscope (parts format 3 > 2)"), std::string::npos)
      << newer.error().message;
  exec_sql(path("db.hdb"), "UPDATE meta SET value = 'x2' WHERE key = 'parts_format'");
  auto garbage = database::read_parts(path("db.hdb"));
  ASSERT_FALSE(garbage);
  EXPECT_NE(garbage.error().message.find("meta.parts_format"), std::string::npos);
}

TEST_F(PartDatabaseTest, DamagedOrMissingPartFieldsAreRefusedWithThePart) {
  ASSERT_TRUE(database::build_database({box_input("box")}, database::testing::test_params(), path("db.hdb")));
  ASSERT_TRUE(build_database_parts(path("db.hdb"), {box_input("box")}, PartBuildParams{}));
  exec_sql(path("db.hdb"), "UPDATE part_fields SET df_values = substr(df_values, 1, 1000)");
  auto cut = database::read_parts(path("db.hdb"));
  ASSERT_FALSE(cut);
  EXPECT_NE(cut.error().message.find("box#0 df_values"), std::string::npos) << cut.error().message;
  EXPECT_NE(cut.error().message.find("1000 bytes"), std::string::npos) << cut.error().message;
  exec_sql(path("db.hdb"), "UPDATE part_fields SET df_nx = 1");
  auto header = database::read_parts(path("db.hdb"));
  ASSERT_FALSE(header);
  EXPECT_NE(header.error().message.find("box#0 distance field"), std::string::npos) << header.error().message;
  exec_sql(path("db.hdb"), "DELETE FROM part_fields");
  auto missing = database::read_parts(path("db.hdb"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("box#0 distance field: missing"), std::string::npos)
      << missing.error().message;
  // A part record without a field is not written (the file keeps its parts).
  auto records = database::read_parts_summary(path("db.hdb"));
  ASSERT_TRUE(records);
  database::PartRecord bare;
  bare.object_name = "box";
  const Status s = database::write_parts(path("db.hdb"), {bare}, "{}");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("box#0"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("distance_field"), std::string::npos) << s.error().message;
  auto after = database::read_parts_summary(path("db.hdb"));
  ASSERT_TRUE(after);
  EXPECT_EQ(after->rows.size(), 1u);
}

}  // namespace
}  // namespace haptoscope::parts
