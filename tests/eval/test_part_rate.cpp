// The part recognition rate (METHOD.md §11, core/eval/part_rate.hpp) on constructed region matches,
// checked by hand: a correct part = a part of the true object, among some alive region's top 5,
// within the 1 cm pose tolerance of its true pose (T_world_object_true * T_object_part); the
// identity-only rate beside it; the per-step aggregation over runs; the JSON / CSV fields that only a
// parts report has, and their round trip.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/eval/eval_report.hpp"
#include "core/eval/part_rate.hpp"

namespace haptoscope::eval {
namespace {

geometry::Pose shifted(double x, double y = 0.0, double z = 0.0) {
  return geometry::pose_from_xyz_rpy(x, y, z, 0.0, 0.0, 0.0);
}

// Pose error of a part between two poses: the distance of their origins (a point-like part), so
// every expected value below is the translation put into the match.
double origin_distance(int, const geometry::Pose& a, const geometry::Pose& b) {
  return (a.translation() - b.translation()).norm();
}

// The true object "mug" at x = 0.1 with two parts: #0 at the object's origin, #1 3 cm up.
struct Scene {
  geometry::Pose T_world_object = shifted(0.1);
  std::vector<TruePart> parts = {{0, geometry::Pose::Identity()}, {1, shifted(0.0, 0.0, 0.03)}};
  PartMatchRef true_part(int index, double error_x) const {
    const geometry::Pose T = T_world_object * parts[static_cast<std::size_t>(index)].T_object_part;
    return {"mug", index, shifted(error_x) * T};
  }
};

TEST(PartRate, NoRegionsIsNoPartAndTheBound) {
  const Scene s;
  const PartStepMetrics m = part_step_metrics({}, "mug", s.T_world_object, s.parts, origin_distance);
  EXPECT_FALSE(m.correct);
  EXPECT_FALSE(m.id_correct);
  EXPECT_EQ(m.rank, -1);
  EXPECT_DOUBLE_EQ(m.pose_error_m, kPartPoseErrorBound);
}

TEST(PartRate, ATruePartAtItsPoseInTheTopFiveOfAnyRegionCounts) {
  const Scene s;
  const PartMatchRef other{"bowl", 0, s.T_world_object};  // another object's part, at the true pose
  // Region A: four wrong matches, then mug#1 at 3 mm (rank 4, the 5th): correct.
  const std::vector<PartMatchRef> a = {other, other, other, other, s.true_part(1, 0.003)};
  const PartStepMetrics m = part_step_metrics({a}, "mug", s.T_world_object, s.parts, origin_distance);
  EXPECT_TRUE(m.correct);
  EXPECT_TRUE(m.id_correct);
  EXPECT_EQ(m.rank, 4);
  EXPECT_NEAR(m.pose_error_m, 0.003, 1e-12);

  // The same match at rank 5 (the 6th) is outside the top 5: nothing counts.
  const std::vector<PartMatchRef> b = {other, other, other, other, other, s.true_part(1, 0.003)};
  const PartStepMetrics n = part_step_metrics({b}, "mug", s.T_world_object, s.parts, origin_distance);
  EXPECT_FALSE(n.correct);
  EXPECT_FALSE(n.id_correct);

  // Two regions: the best rank over them, the smallest error over every true-object match.
  const std::vector<PartMatchRef> c = {other, s.true_part(0, 0.008)};
  const PartStepMetrics both =
      part_step_metrics({a, b, c}, "mug", s.T_world_object, s.parts, origin_distance);
  EXPECT_TRUE(both.correct);
  EXPECT_EQ(both.rank, 1);
  EXPECT_NEAR(both.pose_error_m, 0.003, 1e-12);
}

TEST(PartRate, TheRightPartAtTheWrongPoseCountsOnlyByIdentity) {
  const Scene s;
  // mug#0 2 cm off: a part of the true object (id_correct), not where it is (not correct).
  const PartStepMetrics m =
      part_step_metrics({{s.true_part(0, 0.02)}}, "mug", s.T_world_object, s.parts, origin_distance);
  EXPECT_FALSE(m.correct);
  EXPECT_TRUE(m.id_correct);
  EXPECT_EQ(m.rank, -1);
  EXPECT_NEAR(m.pose_error_m, 0.02, 1e-12);
  // The tolerance is inclusive (<= 1 cm); 6 cm off is reported at the 4 cm bound.
  EXPECT_TRUE(
      part_step_metrics({{s.true_part(0, 0.01)}}, "mug", s.T_world_object, s.parts, origin_distance).correct);
  EXPECT_FALSE(
      part_step_metrics({{s.true_part(0, 0.0101)}}, "mug", s.T_world_object, s.parts, origin_distance)
          .correct);
  EXPECT_DOUBLE_EQ(
      part_step_metrics({{s.true_part(0, 0.06)}}, "mug", s.T_world_object, s.parts, origin_distance)
          .pose_error_m,
      kPartPoseErrorBound);
}

TEST(PartRate, TheTruePoseIsTheObjectPoseTimesTObjectPart) {
  const Scene s;
  // mug#1 placed at the object's origin (where mug#0 is): 3 cm from where mug#1 truly is.
  const PartMatchRef at_origin{"mug", 1, s.T_world_object};
  const PartStepMetrics m =
      part_step_metrics({{at_origin}}, "mug", s.T_world_object, s.parts, origin_distance);
  EXPECT_FALSE(m.correct);
  EXPECT_NEAR(m.pose_error_m, 0.03, 1e-12);
  // The pose error function is handed the part's index, the match's pose and T_world_object T_object_part.
  int seen_index = -1;
  geometry::Pose seen_true = geometry::Pose::Identity();
  const PartPoseErrorFn spy = [&](int index, const geometry::Pose&, const geometry::Pose& T_true) {
    seen_index = index;
    seen_true = T_true;
    return 0.0;
  };
  (void)part_step_metrics({{at_origin}}, "mug", s.T_world_object, s.parts, spy);
  EXPECT_EQ(seen_index, 1);
  EXPECT_TRUE(seen_true.isApprox(shifted(0.1, 0.0, 0.03), 1e-15));
}

TEST(PartRate, PartsOfOtherObjectsOrUnknownIndicesNeverCount) {
  const Scene s;
  // Another object's part exactly at the true part's pose, and a "mug#7" the part set does not hold.
  PartMatchRef other = s.true_part(0, 0.0);
  other.object = "bowl";
  PartMatchRef unknown = s.true_part(0, 0.0);
  unknown.part_index = 7;
  const PartStepMetrics m =
      part_step_metrics({{other, unknown}}, "mug", s.T_world_object, s.parts, origin_distance);
  EXPECT_FALSE(m.correct);
  EXPECT_FALSE(m.id_correct);
}

RunStep step_with(int k, bool correct, std::optional<PartStepMetrics> part) {
  RunStep s;
  s.step = k;
  s.correct = correct;
  s.pose_error_m = correct ? 0.002 : 0.04;
  s.position_error_m = correct ? 0.001 : 0.04;
  s.orientation_error_rad = correct ? 0.01 : 1.0;
  s.time_ms = 10.0;
  s.symmetric_pose_error_m = s.pose_error_m;
  s.part = part;
  return s;
}

// Three parts runs of two steps: at step 1 runs 0 and 1 have a correct part (ADD-S 2 and 4 mm), run 2
// only the right part at a wrong pose.
EvalReport parts_report() {
  EvalReport r;
  r.header = {"parts", "0123456789abcdef", R"({"filter":{"psi":0.8}})", "dbhash", 3, "fedcba9876543210"};
  const PartStepMetrics none;
  const PartStepMetrics good2{true, true, 0, 0.002}, good4{true, true, 3, 0.004},
      id_only{false, true, -1, 0.02};
  const std::vector<std::vector<PartStepMetrics>> part = {{none, good2}, {id_only, good4}, {none, id_only}};
  for (std::size_t i = 0; i < 3; ++i) {
    RunRecord run{std::to_string(i) + ".hsession", "mug", {}};
    for (int k = 0; k < 2; ++k)
      run.steps.push_back(step_with(k, i == 0 && k == 1, part[i][static_cast<std::size_t>(k)]));
    r.runs.push_back({i, run});
  }
  return r;
}

TEST(PartRate, AggregatesPerStepOverTheRuns) {
  const std::vector<StepAggregate> a = aggregate_runs(records_of(parts_report()));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].part_runs, 3);
  EXPECT_EQ(a[0].part_correct_runs, 0);
  EXPECT_DOUBLE_EQ(a[0].part_recognition_rate, 0.0);
  EXPECT_DOUBLE_EQ(a[0].part_id_rate, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(a[0].part_pose_error_m, kPartPoseErrorBound);  // no run part-correct
  EXPECT_EQ(a[1].part_correct_runs, 2);
  EXPECT_DOUBLE_EQ(a[1].part_recognition_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(a[1].part_id_rate, 1.0);
  EXPECT_DOUBLE_EQ(a[1].part_pose_error_m, 0.003);     // (2 + 4) / 2 mm
  EXPECT_DOUBLE_EQ(a[1].recognition_rate, 1.0 / 3.0);  // the object's rate is unchanged by parts
  // Whole-object runs (no part metrics) aggregate no part values.
  EvalReport plain = parts_report();
  for (auto& p : plain.runs)
    for (auto& s : p.run.steps) s.part.reset();
  EXPECT_EQ(aggregate_runs(records_of(plain))[1].part_runs, 0);
}

TEST(PartRate, ReportKeysOnlyForPartsAndTheyRoundTrip) {
  const EvalReport r = parts_report();
  const std::string text = report_to_json(r);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_DOUBLE_EQ(j["per_step"][1]["part_recognition_rate"].get<double>(), 2.0 / 3.0);
  EXPECT_EQ(j["per_step"][1]["part_correct_runs"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(j["per_step"][1]["part_id_rate"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["per_step"][1]["part_pose_error_m"].get<double>(), 0.003);
  EXPECT_EQ(j["runs_detail"][1]["steps"][1]["part_rank"].get<int>(), 3);
  EXPECT_EQ(j["part_definition"]["top_k"].get<int>(), 5);
  EXPECT_DOUBLE_EQ(j["part_definition"]["pose_tolerance_m"].get<double>(), 0.01);
  auto back = report_from_json(text, "parts.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(report_to_json(*back), text);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < 2; ++k)
      EXPECT_EQ(back->runs[i].run.steps[k].part, r.runs[i].run.steps[k].part);
  const std::string csv = aggregates_csv(aggregate_runs(records_of(r)));
  EXPECT_NE(csv.find("symmetric_pose_error_ci95_m,part_recognition_rate,part_correct_runs,part_id_rate,"
                     "part_pose_error_m\n"),
            std::string::npos)
      << csv;

  // A whole-object report has none of these keys or columns (its interface is unchanged).
  EvalReport plain = r;
  for (auto& p : plain.runs)
    for (auto& s : p.run.steps) s.part.reset();
  const nlohmann::json q = nlohmann::json::parse(report_to_json(plain));
  EXPECT_FALSE(q["per_step"][0].contains("part_recognition_rate"));
  EXPECT_FALSE(q["runs_detail"][0]["steps"][0].contains("part_correct"));
  EXPECT_FALSE(q.contains("part_definition"));
  EXPECT_EQ(aggregates_csv(aggregate_runs(records_of(plain))).find("part_"), std::string::npos);

  // A damaged part field is named.
  nlohmann::json bad = j;
  bad["runs_detail"][0]["steps"][1]["part_rank"] = "first";
  auto refused = report_from_json(bad.dump(), "bad.json");
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("runs_detail[0].steps[1]"), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find("part_rank"), std::string::npos) << refused.error().message;
}

}  // namespace
}  // namespace haptoscope::eval
