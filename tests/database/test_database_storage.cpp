// Storage: round trip of every blob, the distance field against exact k-d tree queries, determinism,
// rebuild-only-what-changed, dropped objects, interrupted builds and named load errors.

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <random>

#include "core/database/database.hpp"
#include "core/database/database_build.hpp"
#include "core/database/sha256.hpp"
#include "database_test_util.hpp"

namespace haptoscope::database {
namespace {

namespace fs = std::filesystem;
using testing::TempDirTest;
using testing::test_params;

class DatabaseStorage : public TempDirTest {
 protected:
  BuildSummary build(const std::vector<BuildInput>& inputs, const std::string& out,
                     const DatabaseParams& p = test_params()) {
    auto s = build_database(inputs, p, out);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return s.ok() ? *s : BuildSummary{};
  }
  Database load(const std::string& out) {
    auto db = load_database(out);
    EXPECT_TRUE(db.ok()) << (db.ok() ? "" : db.error().message);
    return db.ok() ? std::move(*db) : Database{};
  }
};

void exec_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

const ObjectReport& report_of(const BuildSummary& s, const std::string& name) {
  for (const auto& r : s.objects)
    if (r.name == name) return r;
  static ObjectReport none;
  ADD_FAILURE() << "no report for " << name;
  return none;
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex(std::string(1000, 'a')).substr(0, 16), "41edece42d63e8d9");
}

TEST(DatabaseParamsJson, RoundTripsAndHashesEveryField) {
  DatabaseParams p;
  p.scan.rays_per_side = 80;
  p.seed = 99;
  DatabaseParams q;
  ASSERT_TRUE(parse_params_json(params_json(p), q));
  EXPECT_EQ(params_json(p), params_json(q));
  EXPECT_NE(params_hash(p), params_hash(DatabaseParams{}));
  DatabaseParams threads = DatabaseParams{};
  threads.features.threads = 2;  // speed only: same hash
  EXPECT_EQ(params_hash(threads), params_hash(DatabaseParams{}));
}

TEST_F(DatabaseStorage, EveryBlobRoundTripsAndTheFieldMatchesExactDistances) {
  const std::string out = path("a.hdb");
  const BuildSummary s = build({box_input(), sphere_input()}, out);
  ASSERT_EQ(s.built, 2u);
  Database db = load(out);
  ASSERT_EQ(db.objects.size(), 2u);
  EXPECT_EQ(db.info.content_hash, s.content_hash);
  EXPECT_EQ(db.objects[0].info.name, "box");  // sorted by name
  std::size_t total_features = 0;
  for (const DatabaseObject& o : db.objects) {
    // The model hash recomputed from the loaded data equals the one computed at build time:
    // every blob came back bit for bit.
    EXPECT_EQ(model_hash(o.model), o.info.model_hash) << o.info.name;
    EXPECT_GE(o.info.coverage, 0.98) << o.info.name;
    EXPECT_GE(o.info.reachable, 0.99) << o.info.name;  // convex: everything is reachable
    EXPECT_GE(o.info.coverage_of_reachable, 0.98) << o.info.name;
    EXPECT_EQ(o.model.coverage_of_reachable, o.info.coverage_of_reachable);
    EXPECT_EQ(o.fine_tree.points().size(), o.model.fine_points.size());
    total_features += o.model.features.size();
    // Stored field == a field built again from the loaded fine cloud.
    const geometry::DistanceField rebuilt(o.model.fine_points, db.info.params.distance_field);
    EXPECT_EQ(rebuilt.values(), o.model.distance_field.values()) << o.info.name;
    EXPECT_EQ(rebuilt.dims(), o.model.distance_field.dims());
    // Field vs exact nearest-neighbour distances within the field's resolution.
    // (Inside the field's box; outside it the field is a documented lower bound.)
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double res = db.info.params.distance_field.resolution;
    const Eigen::Vector3d lo = o.model.distance_field.origin();
    const Eigen::Vector3d span = (o.model.distance_field.dims().cast<double>().array() - 1.0) * res;
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d q = lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(span);
      const double exact = o.fine_tree.nearest(q).distance;
      EXPECT_NEAR(o.model.distance_field.distance(q), exact, res) << o.info.name << " at " << q.transpose();
    }
  }
  EXPECT_EQ(db.feature_index.size(), total_features);
  // The cumulative index finds an object's own feature at distance 0 with the right reference.
  const auto& f0 = db.objects[1].model.features[3];
  const auto near = db.feature_index.nearest(f0, 5);
  ASSERT_FALSE(near.empty());
  EXPECT_FLOAT_EQ(near[0].distance, 0.0f);
}

TEST_F(DatabaseStorage, TwoBuildsAreBitIdentical) {
  const auto inputs = std::vector<BuildInput>{box_input(), sphere_input()};
  const BuildSummary a = build(inputs, path("a.hdb"));
  BuildOptions one_job;
  one_job.jobs = 1;  // a different job count must not change anything
  auto b_result = build_database(inputs, test_params(), path("b.hdb"), one_job);
  ASSERT_TRUE(b_result.ok()) << b_result.error().message;
  const BuildSummary& b = *b_result;
  EXPECT_EQ(a.content_hash, b.content_hash);
  Database da = load(path("a.hdb")), dbb = load(path("b.hdb"));
  ASSERT_EQ(da.objects.size(), dbb.objects.size());
  for (std::size_t i = 0; i < da.objects.size(); ++i) {
    EXPECT_EQ(da.objects[i].model.fine_points, dbb.objects[i].model.fine_points);
    EXPECT_EQ(da.objects[i].model.features, dbb.objects[i].model.features);
    EXPECT_EQ(da.objects[i].model.distance_field.values(), dbb.objects[i].model.distance_field.values());
    EXPECT_EQ(da.objects[i].info.model_hash, dbb.objects[i].info.model_hash);
    EXPECT_EQ(da.objects[i].info.reachable, dbb.objects[i].info.reachable);
    EXPECT_EQ(da.objects[i].info.coverage_of_reachable, dbb.objects[i].info.coverage_of_reachable);
  }
}

TEST_F(DatabaseStorage, RebuildsOnlyWhatChangedAndDropsRemovedObjects) {
  const std::string out = path("a.hdb");
  BuildInput box = box_input(), sphere = sphere_input();
  const BuildSummary first = build({box, sphere}, out);
  ASSERT_EQ(first.built, 2u);
  const Database before = load(out);

  // Same inputs: nothing rebuilt.
  const BuildSummary same = build({box, sphere}, out);
  EXPECT_EQ(same.unchanged, 2u);
  EXPECT_EQ(same.content_hash, first.content_hash);

  // Touch the sphere's bytes (a comment line): only the sphere is rebuilt, the box copied as is.
  testing::write_obj(sim::make_icosphere(0.04, 3), sphere.mesh_path, "touched");
  const BuildSummary touched = build({box, sphere}, out);
  EXPECT_EQ(report_of(touched, "box").status, ObjectStatus::unchanged);
  EXPECT_EQ(report_of(touched, "sphere").status, ObjectStatus::built);
  const Database after = load(out);
  const auto b0 = before.find("box"), b1 = after.find("box");
  ASSERT_TRUE(b0 && b1);
  EXPECT_EQ(before.objects[*b0].model.fine_points, after.objects[*b1].model.fine_points);
  EXPECT_EQ(before.objects[*b0].model.distance_field.values(),
            after.objects[*b1].model.distance_field.values());
  EXPECT_EQ(before.objects[*b0].info.model_hash, after.objects[*b1].info.model_hash);
  EXPECT_EQ(before.objects[*b0].info.times.scan, after.objects[*b1].info.times.scan);  // the row itself

  // A parameter change rebuilds everything.
  DatabaseParams p = test_params();
  p.coarse_leaf = 0.006;
  const BuildSummary changed = build({box, sphere}, out, p);
  EXPECT_EQ(changed.built, 2u);
  EXPECT_EQ(changed.unchanged, 0u);

  // An object no longer in the inputs is dropped.
  const BuildSummary dropped = build({box}, out, p);
  EXPECT_EQ(dropped.unchanged, 1u);
  EXPECT_EQ(dropped.dropped, 1u);
  const Database last = load(out);
  ASSERT_EQ(last.objects.size(), 1u);
  EXPECT_EQ(last.objects[0].info.name, "box");
}

TEST_F(DatabaseStorage, BadMeshFailsAloneWithItsFileNamed) {
  std::ofstream(path("broken.obj")) << "v 0 0 0\nv nan 1 0\nv 0 1 0\nf 1 2 3\n";
  BuildInput broken{"broken", path("broken.obj"), "", "test", "", "m", 0.0, {}};
  BuildInput missing{"missing", path("missing.stl"), "", "test", "", "m", 0.0, {}};
  const BuildSummary s = build({box_input(), broken, missing}, path("a.hdb"));
  EXPECT_EQ(s.built, 1u);
  EXPECT_EQ(s.failed, 2u);
  EXPECT_NE(report_of(s, "broken").error.find("broken.obj"), std::string::npos)
      << report_of(s, "broken").error;
  EXPECT_NE(report_of(s, "missing").error.find("missing.stl"), std::string::npos);
  EXPECT_EQ(load(path("a.hdb")).objects.size(), 1u);
}

TEST_F(DatabaseStorage, DuplicateNamesAreRefusedNamingBothFiles) {
  BuildInput a = box_input("thing");
  BuildInput b = sphere_input("other");
  b.name = "thing";
  auto s = build_database({a, b}, test_params(), path("a.hdb"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("thing.obj"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("other.obj"), std::string::npos) << s.error().message;
  EXPECT_FALSE(fs::exists(path("a.hdb")));
}

TEST_F(DatabaseStorage, TooManyTrianglesIsRejectedByName) {
  DatabaseParams p = test_params();
  p.max_triangles = 100;  // the 2M limit, scaled down for the test
  const BuildSummary s = build({sphere_input()}, path("a.hdb"), p);
  ASSERT_EQ(s.failed, 1u);
  EXPECT_NE(s.objects[0].error.find("sphere.obj"), std::string::npos);
  EXPECT_NE(s.objects[0].error.find("triangles"), std::string::npos) << s.objects[0].error;
}

TEST_F(DatabaseStorage, KilledBuildLeavesTheOldDatabaseIntact) {
  const std::string out = path("a.hdb");
  BuildInput box = box_input(), sphere = sphere_input();
  const BuildSummary first = build({box}, out);
  ASSERT_EQ(first.built, 1u);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    BuildOptions o;
    o.jobs = 1;
    o.after_write = [](std::size_t n) {
      if (n == 1) ::raise(SIGKILL);  // dies with one row in the temporary file
    };
    DatabaseParams p = test_params();
    p.seed = 2;  // everything must be rebuilt
    (void)build_database({box, sphere}, p, out, o);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  const std::string leftover = out + ".tmp-" + std::to_string(child);
  EXPECT_TRUE(fs::exists(leftover));
  const Database db = load(out);
  EXPECT_EQ(db.info.content_hash, first.content_hash);
  EXPECT_EQ(db.objects.size(), 1u);
  // The next build cleans the dead build's leftover.
  (void)build({box, sphere}, out);
  EXPECT_FALSE(fs::exists(leftover));
}

TEST_F(DatabaseStorage, LoadErrorsNameTheFileAndTheProblem) {
  const std::string good = path("good.hdb");
  build({box_input()}, good);
  const auto error_of = [](const std::string& p) {
    auto r = load_database(p);
    EXPECT_FALSE(r.ok()) << p;
    return r.ok() ? std::string() : r.error().message;
  };
  // Missing file.
  EXPECT_NE(error_of(path("nope.hdb")).find("nope.hdb"), std::string::npos);
  // A foreign SQLite file.
  exec_sql(path("foreign.db"), "CREATE TABLE t (x); INSERT INTO t VALUES (1);");
  std::string e = error_of(path("foreign.db"));
  EXPECT_NE(e.find("foreign.db"), std::string::npos) << e;
  EXPECT_NE(e.find("not a Haptoscope database"), std::string::npos) << e;
  // Not SQLite at all.
  std::ofstream(path("text.hdb")) << std::string(200, 'x');
  EXPECT_NE(error_of(path("text.hdb")).find("not an SQLite file"), std::string::npos);
  // A newer format.
  fs::copy_file(good, path("newer.hdb"));
  exec_sql(path("newer.hdb"), "PRAGMA user_version = 7;");
  e = error_of(path("newer.hdb"));
  EXPECT_NE(e.find("newer"), std::string::npos) << e;
  EXPECT_NE(e.find("newer.hdb"), std::string::npos) << e;
  // An older format (1: before the reachable surface) is refused with a request to rebuild, and a
  // build over it replaces it.
  fs::copy_file(good, path("older.hdb"));
  exec_sql(path("older.hdb"), "PRAGMA user_version = 1;");
  e = error_of(path("older.hdb"));
  EXPECT_NE(e.find("older.hdb"), std::string::npos) << e;
  EXPECT_NE(e.find("older Haptoscope (database format 1 < 2"), std::string::npos) << e;
  EXPECT_NE(e.find("rebuild"), std::string::npos) << e;
  {
    auto rebuilt = build_database({box_input()}, test_params(), path("older.hdb"));
    ASSERT_TRUE(rebuilt.ok()) << rebuilt.error().message;
    EXPECT_EQ(rebuilt->built, 1u);
    auto info = read_database_info(path("older.hdb"));
    ASSERT_TRUE(info.ok()) << info.error().message;
    EXPECT_EQ(info->format_version, 2);
  }
  // Truncated.
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(path("cut.hdb"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  e = error_of(path("cut.hdb"));
  EXPECT_NE(e.find("cut.hdb"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // A blob of the wrong size names the object and the field.
  fs::copy_file(good, path("blob.hdb"));
  exec_sql(path("blob.hdb"), "UPDATE objects SET fine_points = zeroblob(10);");
  e = error_of(path("blob.hdb"));
  EXPECT_NE(e.find("\"box\""), std::string::npos) << e;
  EXPECT_NE(e.find("fine_points"), std::string::npos) << e;
  // An edited model hash no longer matches the content hash.
  fs::copy_file(good, path("hash.hdb"));
  exec_sql(path("hash.hdb"), "UPDATE objects SET model_hash = 'x';");
  e = error_of(path("hash.hdb"));
  EXPECT_NE(e.find("content hash"), std::string::npos) << e;
  // The builder refuses to overwrite a foreign file.
  auto s = build_database({box_input()}, test_params(), path("foreign.db"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("not a readable Haptoscope database"), std::string::npos)
      << s.error().message;
}

}  // namespace
}  // namespace haptoscope::database
