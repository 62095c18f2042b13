// Recognition by parts stored in the session's results table (issue 4 §2, issue 6): the serialised
// parts step round-trips every field; a run through engine::Engine with parts::PartsEngineRun equals
// parts::run_parts_session (the direct path), is stored, and a second start serves it without
// running a filter; another revision or parameter set recomputes; a damaged stored row is reported
// naming the session file, the step and the field, and the run is recomputed (never misread).

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/engine/engine.hpp"
#include "core/parts/part_db_build.hpp"
#include "core/parts/parts_engine.hpp"
#include "core/parts/parts_run_key.hpp"
#include "core/parts/parts_session.hpp"
#include "core/parts/parts_step_record.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/results_store.hpp"
#include "core/session/session_store.hpp"
#include "tests/database/database_test_util.hpp"
#include "tests/parts/parts_test_util.hpp"

namespace haptoscope::parts {
namespace {

geometry::Pose odd_pose(double a) {
  // A pose whose entries are not short decimals (exact round trip is then a real check).
  return geometry::pose_from_xyz_rpy(0.1 / 3.0 + a, -std::sqrt(2.0) * 0.01, 1e-7 + a, 0.3 + a, -0.2,
                                     1.0 / 7.0);
}

void expect_same_pose(const geometry::Pose& a, const geometry::Pose& b, const std::string& what) {
  EXPECT_TRUE(a.matrix() == b.matrix()) << what << ":\n" << a.matrix() << "\nvs\n" << b.matrix();
}

void expect_same_output(const PartsStepOutput& a, const PartsStepOutput& b) {
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (std::size_t i = 0; i < a.regions.size(); ++i) {
    const RegionReport &x = a.regions[i], &y = b.regions[i];
    const std::string w = "region " + std::to_string(x.id);
    EXPECT_EQ(x.id, y.id) << w;
    EXPECT_EQ(x.status, y.status) << w;
    EXPECT_EQ(x.points, y.points) << w;
    EXPECT_EQ(x.merged_from, y.merged_from) << w;
    EXPECT_EQ(x.merged_into, y.merged_into) << w;
    EXPECT_EQ(x.evolved, y.evolved) << w;
    EXPECT_EQ(x.exit.overlap, y.exit.overlap) << w;
    EXPECT_EQ(x.exit.quality, y.exit.quality) << w;
    EXPECT_EQ(x.exit.recognised, y.exit.recognised) << w;
    ASSERT_EQ(x.matches.size(), y.matches.size()) << w;
    for (std::size_t m = 0; m < x.matches.size(); ++m) {
      EXPECT_EQ(x.matches[m].part, y.matches[m].part) << w << " match " << m;
      EXPECT_EQ(x.matches[m].weight, y.matches[m].weight) << w << " match " << m;
      EXPECT_EQ(x.matches[m].log_weight, y.matches[m].log_weight) << w << " match " << m;
      expect_same_pose(x.matches[m].T_world_part, y.matches[m].T_world_part, w + " match");
    }
  }
  ASSERT_EQ(a.fitting_input.size(), b.fitting_input.size());
  for (std::size_t i = 0; i < a.fitting_input.size(); ++i) {
    EXPECT_EQ(a.fitting_input[i].region, b.fitting_input[i].region);
    EXPECT_EQ(a.fitting_input[i].points, b.fitting_input[i].points);
    EXPECT_EQ(a.fitting_input[i].matches.size(), b.fitting_input[i].matches.size());
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const ObjectHypothesis &x = a.objects[i], &y = b.objects[i];
    EXPECT_EQ(x.object, y.object) << "object " << i;
    EXPECT_EQ(x.weight, y.weight) << "object " << i;
    expect_same_pose(x.T_world_object, y.T_world_object, "object " + std::to_string(i));
    ASSERT_EQ(x.parts.size(), y.parts.size()) << "object " << i;
    for (std::size_t p = 0; p < x.parts.size(); ++p) {
      EXPECT_EQ(x.parts[p].region, y.parts[p].region);
      EXPECT_EQ(x.parts[p].match, y.parts[p].match);
      EXPECT_EQ(x.parts[p].errors, y.parts[p].errors);
    }
  }
  ASSERT_EQ(a.request.has_value(), b.request.has_value());
  if (a.request) {
    EXPECT_EQ(a.request->kind, b.request->kind);
    EXPECT_EQ(a.request->region, b.request->region);
    EXPECT_TRUE(a.request->point == b.request->point) << a.request->point.transpose();
  }
}

// A step with every kind of field: each region status, a merge, matches with an underflowed weight
// (log weight -inf), a NaN overlap, object hypotheses of two regions, a go-to-point request.
PartsStepView full_view() {
  PartsStepView v;
  v.step = 7;
  v.out.step = 7;
  v.edges_ms = 1.25;
  v.out.times = {0.5, 12.0 / 7.0, 3.0, 17.5};
  v.part_labels[0] = {"cube#0", "cube", 0};
  v.part_labels[3] = {"slab#1", "slab", 1};
  RegionReport a;
  a.id = 0;
  a.status = RegionStatus::merged;
  a.points = 257;
  a.merged_from = {2, 5};
  a.evolved = true;
  a.exit = {0.4312345678901234, 0.987654321, true};
  a.matches = {{0, odd_pose(0.0), 0.75, std::log(0.75)},
               {3, odd_pose(0.01), 0.0, -std::numeric_limits<double>::infinity()}};
  RegionReport b;
  b.id = 4;
  b.status = RegionStatus::modified;
  b.points = 31;
  b.exit = {std::numeric_limits<double>::quiet_NaN(), 0.1, false};
  b.matches = {{3, odd_pose(0.02), 1e-300, -690.7755}};
  RegionReport c;
  c.id = 6;
  c.status = RegionStatus::unchanged;
  c.points = 12;
  RegionReport d;
  d.id = 2;
  d.status = RegionStatus::deleted;
  d.merged_into = 0;
  RegionReport e;
  e.id = 9;
  e.status = RegionStatus::new_region;
  e.points = 40;
  e.evolved = true;
  e.matches = {{0, odd_pose(0.03), 0.5, std::log(0.5)}};
  v.out.regions = {a, b, c, e, d};
  v.out.fitting_input = fitting_input_of(v.out.regions);
  ObjectHypothesis h1;
  h1.object = 1;
  h1.T_world_object = odd_pose(0.04);
  h1.weight = 1.0 + 1.0 / 3.0;
  h1.parts = {{0, 1, 1.0}, {1, 0, 0.123456789012345}};
  ObjectHypothesis h2;
  h2.object = 0;
  h2.T_world_object = odd_pose(0.05);
  h2.weight = 0.25;
  h2.parts = {{2, 0, 1.0}};
  v.out.objects = {h1, h2};
  v.object_names = {"slab", "cube"};
  exploration::ExplorationRequest q;
  q.kind = exploration::ExplorationRequest::Kind::go_to_point;
  q.point = Eigen::Vector3d(0.1 / 3.0, -0.0794123456789, 0.058);
  v.out.request = q;
  return v;
}

TEST(PartsStepRecord, RoundTripKeepsEveryField) {
  const database::Database objects = testing::named_objects({"cube", "slab"});
  const PartsStepView v = full_view();
  const std::string text = parts_step_json(v);
  auto back = parse_parts_step(text, objects);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->step, 7);
  EXPECT_EQ(back->out.step, 7);
  EXPECT_EQ(back->edges_ms, 1.25);
  EXPECT_EQ(back->out.times.regions_ms, 0.5);
  EXPECT_EQ(back->out.times.filters_ms, 12.0 / 7.0);
  EXPECT_EQ(back->out.times.fitting_ms, 3.0);
  EXPECT_EQ(back->out.times.total_ms, 17.5);
  EXPECT_EQ(back->part_labels, v.part_labels);
  EXPECT_EQ(back->object_names, v.object_names);
  EXPECT_TRUE(std::isnan(back->out.regions[1].exit.overlap));
  EXPECT_EQ(back->out.regions[0].matches[1].log_weight, -std::numeric_limits<double>::infinity());
  // NaN != NaN: compare the rest with the NaN replaced on both sides.
  PartsStepView a = v;
  PartsStepView b = *back;
  a.out.regions[1].exit.overlap = b.out.regions[1].exit.overlap = 0.0;
  expect_same_output(a.out, b.out);
  // fitting_input is rebuilt: the alive regions with matches, in order.
  ASSERT_EQ(back->out.fitting_input.size(), 3u);
  EXPECT_EQ(back->out.fitting_input[2].region, 9);
  EXPECT_FALSE(back->has_geometry);
  EXPECT_EQ(parts_step_json(*back), text) << "a second round trip changes nothing";

  // An explore-region request and none.
  PartsStepView r = v;
  r.out.request->kind = exploration::ExplorationRequest::Kind::explore_region;
  r.out.request->region = 4;
  auto rb = parse_parts_step(parts_step_json(r), objects);
  ASSERT_TRUE(rb) << rb.error().message;
  EXPECT_EQ(rb->out.request->kind, exploration::ExplorationRequest::Kind::explore_region);
  EXPECT_EQ(rb->out.request->region, 4);
  r.out.request.reset();
  rb = parse_parts_step(parts_step_json(r), objects);
  ASSERT_TRUE(rb) << rb.error().message;
  EXPECT_FALSE(rb->out.request.has_value());
}

TEST(PartsStepRecord, DamagedFieldsAreErrorsNamingTheField) {
  const database::Database objects = testing::named_objects({"cube", "slab"});
  const std::string good = parts_step_json(full_view());
  const auto error_of = [&](const std::string& from, const std::string& to) {
    const std::size_t at = good.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::string text = good;
    text.replace(at, from.size(), to);
    auto parsed = parse_parts_step(text, objects);
    EXPECT_FALSE(parsed) << "accepted: " << to;
    return parsed ? std::string() : parsed.error().message;
  };
  EXPECT_NE(error_of("haptoscope.results.parts_step.v1", "haptoscope.results.parts_step.v9")
                .find("detail.format: \"haptoscope.results.parts_step.v9\", expected"),
            std::string::npos);
  EXPECT_NE(
      error_of("\"points\":257", "\"points\":\"257\"").find("detail.regions[0].points: expected an integer"),
      std::string::npos);
  EXPECT_NE(
      error_of("\"points\":257", "\"pts\":257").find("detail.regions[0].points: expected a value (missing)"),
      std::string::npos);
  EXPECT_NE(
      error_of("\"status\":\"merged\"", "\"status\":\"gone\"").find("detail.regions[0].status: \"gone\""),
      std::string::npos);
  EXPECT_NE(error_of("\"object\":\"slab\",\"parts\"", "\"object\":\"bowl\",\"parts\"")
                .find("detail.objects[0].object: \"bowl\" is not in the database"),
            std::string::npos);
  EXPECT_NE(error_of("\"part\":3,\"weight\":0.0", "\"part\":8,\"weight\":0.0")
                .find("detail.regions[0].matches[1].part: 8 is not in the step's parts table"),
            std::string::npos);
  EXPECT_NE(
      error_of("\"match\":1", "\"match\":5").find("detail.objects[0].parts[0].match: 5 outside region 0's 2"),
      std::string::npos);
  EXPECT_NE(error_of("\"kind\":\"go-to-point\"", "\"kind\":\"fly\"").find("detail.request.kind: \"fly\""),
            std::string::npos);
  EXPECT_NE(error_of("\"times_ms\":{", "\"times\":{").find("detail.times_ms: expected a value (missing)"),
            std::string::npos);
  EXPECT_FALSE(parse_parts_step(good.substr(0, good.size() / 2), objects)) << "cut JSON";
}

TEST(PartsRunKey, EveryParameterAndThePartSetChangeTheHash) {
  const PartsParams base;
  const std::string h = parts_params_hash(base, "abc");
  EXPECT_EQ(h.size(), 16u);
  EXPECT_EQ(h, parts_params_hash(PartsParams{}, "abc")) << "stable";
  EXPECT_NE(h, parts_params_hash(base, "abd")) << "the part set";
  const auto changed = [&](auto edit) {
    PartsParams p;
    edit(p);
    return parts_params_hash(p, "abc") != h;
  };
  EXPECT_TRUE(changed([](PartsParams& p) { p.regions.region_distance = 0.02; }));
  EXPECT_TRUE(changed([](PartsParams& p) { p.regions.min_edge_points = 4; }));
  EXPECT_TRUE(changed([](PartsParams& p) { p.exit.part_quality_min = 0.6; }));
  EXPECT_TRUE(changed([](PartsParams& p) { p.fitting.max_hypotheses = 10; }));
  EXPECT_TRUE(changed([](PartsParams& p) { p.fitting.thresh_rotation = 0.3; }));
  EXPECT_TRUE(changed([](PartsParams& p) { p.search.feature_pruning = true; }));
  EXPECT_TRUE(changed([](PartsParams& p) { p.search.normal_tolerance = 0.3; }));
  EXPECT_TRUE(changed([](PartsParams& p) { p.filter.num_hypotheses = 40; }));
  EXPECT_TRUE(changed([](PartsParams& p) { ASSERT_TRUE(set_parts_param(p, "part_feature_pruning=1")); }));
}

// A recorded edge-following session of a box against its one-part database, run with light filters.
class PartsStoredRunTest : public database::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    const auto box = box_input("box");
    ASSERT_TRUE(database::build_database({box}, database::testing::test_params(), path("db.hdb")));
    ASSERT_TRUE(build_database_parts(path("db.hdb"), {box}, PartBuildParams{}));
    auto db = database::load_database(path("db.hdb"));
    ASSERT_TRUE(db);
    db_ = std::make_unique<database::Database>(std::move(*db));
    recording::RecordOptions o;
    o.mesh_path = box.mesh_path;
    o.preset = "ground";
    o.strategy = recording::Strategy::edge_following;
    o.steps = 6;
    o.seed = 1;
    o.T_world_object = geometry::pose_from_xyz_rpy(0.01, -0.02, 0.015, 0.3, 0.2, 0.1);
    o.out_path = path("box.hsession");
    ASSERT_TRUE(recording::record_session(o));
    auto session = session::read_session(o.out_path);
    ASSERT_TRUE(session) << session.error().message;
    session_ = std::move(*session);
    params_.filter.num_hypotheses = 20;
    params_.filter.num_triplets = 4;
    params_.filter.registrations_per_triplet = 50;
    auto part_set = part_set_identity(path("db.hdb"));
    ASSERT_TRUE(part_set) << part_set.error().message;
    part_set_ = *part_set;
  }

  struct Run {
    engine::RunSummary summary;
    std::vector<std::shared_ptr<const engine::StepResult>> steps;
    int loads = 0;
    std::string cache_error;
  };
  Run run(const PartsParams& params, bool geometry = false) {
    Run out;
    auto ext = std::make_shared<PartsEngineRun>(
        session_, params, part_set_,
        [&](const database::Database& objects) -> Result<std::shared_ptr<const PartDatabase>> {
          ++out.loads;
          auto parts = load_part_database(objects, path("db.hdb"));
          if (!parts) return parts.error();
          return std::shared_ptr<const PartDatabase>(std::make_shared<const PartDatabase>(std::move(*parts)));
        },
        geometry);
    engine::Engine eng;
    eng.set_recognizer_factory(ext->factory());
    engine::RunOptions options;
    options.maps = geometry;
    options.extension = ext;
    EXPECT_TRUE(eng.start(session_, *db_, recognition::Method::parts, params.filter, std::nullopt, options));
    out.summary = eng.wait();
    for (int k = 0; k < eng.published(); ++k) out.steps.push_back(eng.at(k));
    return out;
  }
  static const PartsStepView& view(const engine::StepResult& r) {
    const auto* v = dynamic_cast<const PartsStepView*>(r.detail.get());
    if (v == nullptr) throw std::runtime_error("step without a parts view");
    return *v;
  }
  // Runs `sql` on the session file (the test damages or ages stored rows).
  void exec(const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path("box.hsession").c_str(), &db), SQLITE_OK);
    char* err = nullptr;
    const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
    EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "") << " in " << sql;
    EXPECT_GT(sqlite3_changes(db), 0) << sql;
    sqlite3_free(err);
    sqlite3_close(db);
  }

  std::unique_ptr<database::Database> db_;
  session::Session session_;
  PartsParams params_;
  std::string part_set_;
};

TEST_F(PartsStoredRunTest, StoredRunEqualsTheDirectRunAndIsServedWithoutRecomputing) {
  // The direct path (run_parts_session, what `run --method parts` did before storing).
  auto parts = load_part_database(*db_, path("db.hdb"));
  ASSERT_TRUE(parts);
  std::vector<PartsSessionStep> direct;
  ASSERT_TRUE(run_parts_session(session_, *parts, params_, session_.metadata.seed,
                                [&](const PartsSessionStep& s) { direct.push_back(s); }));

  const Run computed = run(params_);
  ASSERT_EQ(computed.summary.state, engine::RunState::finished) << computed.summary.error;
  EXPECT_FALSE(computed.summary.from_cache);
  EXPECT_TRUE(computed.summary.stored) << computed.summary.store_error;
  EXPECT_EQ(computed.summary.recognizer_steps, 6);
  EXPECT_EQ(computed.loads, 1);
  EXPECT_EQ(computed.summary.params_hash, parts_params_hash(params_, part_set_));
  ASSERT_EQ(computed.steps.size(), direct.size());
  int with_objects = 0, with_matches = 0;
  for (std::size_t k = 0; k < direct.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    expect_same_output(view(*computed.steps[k]).out, direct[k].out);
    with_objects += direct[k].out.objects.empty() ? 0 : 1;
    for (const auto& r : direct[k].out.regions) with_matches += r.matches.empty() ? 0 : 1;
  }
  EXPECT_GT(with_objects, 0) << "the comparison must cover object hypotheses";
  EXPECT_GT(with_matches, 0) << "and part matches";

  // The rows: method "parts", the parts hash, revision r<N>+parts.p<M>, one detail per step.
  auto stored = session::load_results(path("box.hsession"), "parts", computed.summary.params_hash);
  ASSERT_TRUE(stored && stored->has_value());
  EXPECT_EQ((*stored)->revision, std::string(engine::kResultsRevision) + "+" + kPartsResultsRevision);
  EXPECT_EQ((*stored)->params_json, parts_params_json(params_));
  for (const auto& s : (*stored)->steps) EXPECT_FALSE(s.detail_json.empty()) << "step " << s.step;

  const Run cached = run(params_);
  ASSERT_EQ(cached.summary.state, engine::RunState::finished);
  EXPECT_TRUE(cached.summary.from_cache) << cached.summary.cache_error;
  EXPECT_EQ(cached.summary.recognizer_steps, 0);
  EXPECT_EQ(cached.loads, 0) << "a stored run needs no part database (CLI, no geometry)";
  ASSERT_EQ(cached.steps.size(), computed.steps.size());
  for (std::size_t k = 0; k < cached.steps.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const auto &a = *computed.steps[k], &b = *cached.steps[k];
    EXPECT_TRUE(b.from_cache);
    expect_same_output(view(a).out, view(b).out);
    EXPECT_EQ(view(a).object_names, view(b).object_names);
    EXPECT_EQ(view(a).part_labels, view(b).part_labels);
    EXPECT_EQ(view(a).edges_ms, view(b).edges_ms) << "stage times are stored";
    EXPECT_EQ(view(a).out.times.filters_ms, view(b).out.times.filters_ms);
    EXPECT_EQ(a.times.total_ms, b.times.total_ms);
    ASSERT_EQ(a.hypotheses.size(), b.hypotheses.size());
    for (std::size_t i = 0; i < a.hypotheses.size(); ++i) {
      EXPECT_EQ(b.hypotheses[i].hypothesis.origin, recognition::HypothesisOrigin::part_fitting);
      EXPECT_EQ(a.hypotheses[i].hypothesis.object, b.hypotheses[i].hypothesis.object);
      EXPECT_EQ(a.hypotheses[i].hypothesis.weight(), b.hypotheses[i].hypothesis.weight());
      EXPECT_EQ(b.hypotheses[i].history.size(), 1u) << "per-step hypotheses have no lineage, stored or not";
      EXPECT_EQ(a.hypotheses[i].history.size(), 1u);
    }
    ASSERT_TRUE(a.metrics && b.metrics);
    EXPECT_EQ(a.metrics->true_rank, b.metrics->true_rank);
    EXPECT_EQ(a.metrics->pose_error_m, b.metrics->pose_error_m);
  }
}

TEST_F(PartsStoredRunTest, AStoredRunWithGeometryRebuildsTheViewsEdgesAndRegionPoints) {
  const Run computed = run(params_, /*geometry=*/true);
  ASSERT_EQ(computed.summary.state, engine::RunState::finished);
  const Run cached = run(params_, /*geometry=*/true);
  ASSERT_TRUE(cached.summary.from_cache) << cached.summary.cache_error;
  EXPECT_EQ(cached.loads, 1) << "the viewer's panels draw the parts: loaded for a stored run too";
  std::size_t region_points = 0;
  for (std::size_t k = 0; k < cached.steps.size(); ++k) {
    const PartsStepView &a = view(*computed.steps[k]), &b = view(*cached.steps[k]);
    ASSERT_TRUE(a.has_geometry && b.has_geometry);
    ASSERT_EQ(a.edges.size(), b.edges.size()) << "step " << k;
    for (std::size_t e = 0; e < a.edges.size(); ++e) {
      EXPECT_EQ(a.edges[e].id, b.edges[e].id);
      EXPECT_EQ(a.edges[e].points.size(), b.edges[e].points.size());
      ASSERT_EQ(a.edges[e].end_points.size(), b.edges[e].end_points.size());
      for (std::size_t p = 0; p < a.edges[e].end_points.size(); ++p)
        EXPECT_EQ(a.edges[e].end_points[p].explored, b.edges[e].end_points[p].explored);
    }
    ASSERT_EQ(a.regions.size(), b.regions.size()) << "step " << k;
    for (std::size_t r = 0; r < a.regions.size(); ++r) {
      EXPECT_EQ(a.regions[r].id, b.regions[r].id);
      ASSERT_EQ(a.regions[r].points.size(), b.regions[r].points.size());
      for (std::size_t p = 0; p < a.regions[r].points.size(); ++p)
        EXPECT_TRUE(a.regions[r].points[p] == b.regions[r].points[p]);
      region_points += b.regions[r].points.size();
    }
  }
  EXPECT_GT(region_points, 0u);
}

TEST_F(PartsStoredRunTest, AnotherRevisionOrParameterSetIsRecomputed) {
  const Run first = run(params_);
  ASSERT_TRUE(first.summary.stored);
  // A row written by code of another parts revision: recomputed (not an error), re-stored current.
  exec(
      "UPDATE results SET payload = replace(payload, '+parts.p1', '+parts.p0') WHERE method = 'parts' AND "
      "step = -1");
  Run again = run(params_);
  EXPECT_FALSE(again.summary.from_cache);
  EXPECT_EQ(again.summary.cache_error, "");
  EXPECT_EQ(again.summary.recognizer_steps, 6);
  auto stored = session::load_results(path("box.hsession"), "parts", first.summary.params_hash);
  ASSERT_TRUE(stored && stored->has_value());
  EXPECT_EQ((*stored)->revision, std::string(engine::kResultsRevision) + "+" + kPartsResultsRevision);
  // A run stored by a whole-object revision alone (no parts revision) is stale too.
  exec("UPDATE results SET payload = replace(payload, '+parts.p1', '') WHERE method = 'parts' AND step = -1");
  EXPECT_FALSE(run(params_).summary.from_cache);
  EXPECT_TRUE(run(params_).summary.from_cache);

  // --set of a parts parameter: another key, computed and stored beside the first.
  PartsParams other = params_;
  other.fitting.num_samples = 60;
  const Run changed = run(other);
  EXPECT_FALSE(changed.summary.from_cache);
  EXPECT_NE(changed.summary.params_hash, first.summary.params_hash);
  EXPECT_TRUE(run(params_).summary.from_cache) << "the first key is still stored";
}

TEST_F(PartsStoredRunTest, ADamagedRowIsReportedNamingTheFileAndRecomputed) {
  const Run first = run(params_);
  ASSERT_TRUE(first.summary.stored);
  // Step 3's first region's point count turned into a string.
  exec(
      "UPDATE results SET payload = replace(payload, '\"points\":', '\"points\":\"x\",\"was\":') "
      "WHERE method = 'parts' AND step = 3");
  const Run damaged = run(params_);
  ASSERT_EQ(damaged.summary.state, engine::RunState::finished);
  EXPECT_FALSE(damaged.summary.from_cache);
  EXPECT_EQ(damaged.summary.recognizer_steps, 6) << "recomputed, not misread";
  const std::string& e = damaged.summary.cache_error;
  EXPECT_NE(e.find(path("box.hsession")), std::string::npos) << e;
  EXPECT_NE(e.find("step 3"), std::string::npos) << e;
  EXPECT_NE(e.find("detail.regions[0].points: expected an integer"), std::string::npos) << e;
  for (std::size_t k = 0; k < first.steps.size(); ++k)
    expect_same_output(view(*first.steps[k]).out, view(*damaged.steps[k]).out);
  EXPECT_TRUE(run(params_).summary.from_cache) << "the recomputed run replaced the damaged rows";

  // A stored step without its detail (e.g. written by a tool that drops unknown members).
  exec("UPDATE results SET payload = json_remove(payload, '$.detail') WHERE method = 'parts' AND step = 2");
  const Run missing = run(params_);
  EXPECT_FALSE(missing.summary.from_cache);
  EXPECT_NE(missing.summary.cache_error.find("step 2: detail: missing"), std::string::npos)
      << missing.summary.cache_error;
  // Not JSON at all: the results store names the file and the step.
  exec("UPDATE results SET payload = 'garbage' WHERE method = 'parts' AND step = 1");
  const Run garbage = run(params_);
  EXPECT_FALSE(garbage.summary.from_cache);
  EXPECT_NE(garbage.summary.cache_error.find(path("box.hsession")), std::string::npos)
      << garbage.summary.cache_error;
  EXPECT_NE(garbage.summary.cache_error.find("step 1"), std::string::npos) << garbage.summary.cache_error;
}

TEST_F(PartsStoredRunTest, CancelStoresNothing) {
  auto ext = std::make_shared<PartsEngineRun>(
      session_, params_, part_set_,
      [&](const database::Database& objects) -> Result<std::shared_ptr<const PartDatabase>> {
        auto parts = load_part_database(objects, path("db.hdb"));
        if (!parts) return parts.error();
        return std::shared_ptr<const PartDatabase>(std::make_shared<const PartDatabase>(std::move(*parts)));
      },
      false);
  engine::Engine eng;
  eng.set_recognizer_factory(ext->factory());
  eng.set_progress([&](int step, int) {
    if (step == 1) eng.cancel();
  });
  engine::RunOptions options;
  options.extension = ext;
  ASSERT_TRUE(eng.start(session_, *db_, recognition::Method::parts, params_.filter, std::nullopt, options));
  const engine::RunSummary s = eng.wait();
  EXPECT_EQ(s.state, engine::RunState::cancelled);
  EXPECT_EQ(eng.published(), 2);
  auto stored = session::load_results(path("box.hsession"), "parts", s.params_hash);
  ASSERT_TRUE(stored) << stored.error().message;
  EXPECT_FALSE(stored->has_value());
}

}  // namespace
}  // namespace haptoscope::parts
