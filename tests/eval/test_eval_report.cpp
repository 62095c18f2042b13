// The eval report: JSON round trip (doubles exact), shards merged == the unsharded report byte for
// byte, merge refusals naming the file, CSV columns, read errors naming the field.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/eval/eval_report.hpp"

namespace haptoscope::eval {
namespace {

// Five runs with awkward doubles (1/3, 0.1 + 0.2 ...) so that an inexact round trip would show.
EvalReport whole_report() {
  EvalReport r;
  r.header = {"bricpsf", "d20f6b989bd64f1d", R"({"psi":0.8,"num_triplets":5})", "abc123",
              5,         "0123456789abcdef"};
  for (std::size_t i = 0; i < 5; ++i) {
    RunRecord run{std::to_string(i) + ".hsession", i % 2 ? "box" : "cube", {}};
    for (int k = 0; k < 3 + static_cast<int>(i % 2); ++k) {
      const bool correct = (i + static_cast<std::size_t>(k)) % 3 != 0;
      const double x = (1.0 + static_cast<double>(i)) / 3.0 + 0.1 * k;
      run.steps.push_back({k, correct, correct ? 0 : 4, correct ? x * 0.01 : 0.04, correct ? x * 0.02 : 0.04,
                           correct ? x * 0.1 : 1.0, 100.0 * x + 0.2});
    }
    r.runs.push_back({i, run});
  }
  return r;
}

EvalReport shard_of(const EvalReport& whole, Shard shard) {
  EvalReport r;
  r.header = whole.header;
  r.shard = shard;
  for (std::size_t p : shard_positions(whole.header.sessions_total, shard)) r.runs.push_back(whole.runs[p]);
  return r;
}

TEST(EvalReport, JsonHasTheFixedShapeAndRoundTrips) {
  const EvalReport r = whole_report();
  const std::string text = report_to_json(r);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["runs"], 5);
  ASSERT_EQ(j["per_step"].size(), 4u);
  for (const auto& s : j["per_step"]) {
    EXPECT_TRUE(s["step"].is_number_integer());
    for (const char* key : {"recognition_rate", "pose_error_m", "pose_error_ci95_m", "position_error_m",
                            "orientation_error_rad", "time_ms"})
      EXPECT_TRUE(s[key].is_number()) << key;
  }
  EXPECT_EQ(j["per_step"][3]["runs"], 2);  // only the runs with 4 steps
  EXPECT_EQ(j["params"]["num_triplets"], 5);

  auto back = report_from_json(text, "r.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->header.method, r.header.method);
  EXPECT_EQ(back->header.database_hash, r.header.database_hash);
  ASSERT_EQ(back->runs.size(), r.runs.size());
  for (std::size_t i = 0; i < r.runs.size(); ++i)
    for (std::size_t k = 0; k < r.runs[i].run.steps.size(); ++k) {
      EXPECT_EQ(back->runs[i].run.steps[k].pose_error_m, r.runs[i].run.steps[k].pose_error_m);  // exact
      EXPECT_EQ(back->runs[i].run.steps[k].time_ms, r.runs[i].run.steps[k].time_ms);
    }
  EXPECT_EQ(report_to_json(*back), text);
}

TEST(EvalReport, MergedShardsEqualTheUnshardedReportByteForByte) {
  const EvalReport whole = whole_report();
  const std::string expected = report_to_json(whole);
  for (int n : {1, 2, 3, 7}) {
    std::vector<std::pair<std::string, EvalReport>> shards;
    for (int i = n; i >= 1; --i) {  // any order of the files
      std::string file = "shard";
      file += std::to_string(i);
      file += ".json";
      auto parsed = report_from_json(report_to_json(shard_of(whole, Shard{i, n})), file);
      ASSERT_TRUE(parsed.ok()) << parsed.error().message;
      shards.emplace_back(file, *parsed);
    }
    auto merged = merge_reports(shards);
    ASSERT_TRUE(merged.ok()) << merged.error().message;
    EXPECT_EQ(report_to_json(*merged), expected) << n << " shards";
  }
}

TEST(EvalReport, MergeRefusesShardsOfOtherEvaluationsNamingTheFile) {
  const EvalReport whole = whole_report();
  const EvalReport a = shard_of(whole, Shard{1, 2});
  const EvalReport b = shard_of(whole, Shard{2, 2});
  const auto refused = [](std::vector<std::pair<std::string, EvalReport>> shards, const std::string& file,
                          const std::string& what) {
    auto m = merge_reports(shards);
    ASSERT_FALSE(m.ok()) << what;
    EXPECT_NE(m.error().message.find(file), std::string::npos) << m.error().message;
    EXPECT_NE(m.error().message.find(what), std::string::npos) << m.error().message;
  };
  EvalReport other = b;
  other.header.params_hash = "ffffffffffffffff";
  refused({{"a.json", a}, {"b.json", other}}, "b.json", "params_hash");
  other = b;
  other.header.method = "batch-ransac";
  refused({{"a.json", a}, {"b.json", other}}, "b.json", "method");
  other = b;
  other.header.database_hash = "999";
  refused({{"a.json", a}, {"b.json", other}}, "b.json", "database");
  other = b;
  other.header.sessions_hash = "fedcba9876543210";
  refused({{"a.json", a}, {"b.json", other}}, "b.json", "session list");
  refused({{"a.json", a}, {"again.json", a}}, "again.json", "also given as a.json");
  refused({{"a.json", a}}, "2/2", "missing");
  refused({{"a.json", a}, {"third.json", shard_of(whole, Shard{1, 3})}}, "third.json", "shard count");
  other = b;
  other.runs.pop_back();
  refused({{"a.json", a}, {"b.json", other}}, "b.json", "should hold");
}

TEST(EvalReport, ReadErrorsNameTheFileAndField) {
  auto r = report_from_json("{not json", "x.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("x.json"), std::string::npos);
  auto j = nlohmann::json::parse(report_to_json(whole_report()));
  j["runs_detail"][1]["steps"][2].erase("pose_error_m");
  r = report_from_json(j.dump(), "y.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("y.json"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("runs_detail[1].steps[2]"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("pose_error_m"), std::string::npos) << r.error().message;
  j = nlohmann::json::parse(report_to_json(whole_report()));
  j["method"] = 3;
  r = report_from_json(j.dump(), "z.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("\"method\": expected a string"), std::string::npos) << r.error().message;
  auto missing = read_report("/nonexistent/shard.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("/nonexistent/shard.json"), std::string::npos);
}

TEST(EvalReport, CsvHasOneRowPerStepWithTheDocumentedColumns) {
  const auto aggregates = aggregate_runs(records_of(whole_report()));
  const std::string csv = aggregates_csv(aggregates);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "step,runs,correct_runs,recognition_rate,pose_error_m,pose_error_ci95_m,position_error_m,"
            "orientation_error_rad,time_ms,symmetric_pose_error_m,symmetric_pose_error_ci95_m");
  int rows = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 11u) << line;
    const StepAggregate& a = aggregates[static_cast<std::size_t>(rows)];
    EXPECT_EQ(v[0], a.step);
    EXPECT_EQ(v[1], a.runs);
    EXPECT_EQ(v[2], a.correct_runs);
    EXPECT_NEAR(v[3], a.recognition_rate, 1e-8);
    EXPECT_NEAR(v[4], a.pose_error_m, 1e-10);
    EXPECT_NEAR(v[5], a.pose_error_ci95_m, 1e-10);
    EXPECT_NEAR(v[8], a.time_ms, 1e-6);
    EXPECT_NEAR(v[9], a.symmetric_pose_error_m, 1e-10);
    EXPECT_NEAR(v[10], a.symmetric_pose_error_ci95_m, 1e-10);
    ++rows;
  }
  EXPECT_EQ(rows, 4);
}

}  // namespace
}  // namespace haptoscope::eval
