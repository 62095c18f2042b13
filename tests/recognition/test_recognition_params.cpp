// RecognitionParams: descriptor table, validation, --set, JSON load/save, stable hash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {
namespace {

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(RecognitionParams, DefaultsAreTheThesisValuesAndValid) {
  const RecognitionParams p;
  EXPECT_TRUE(validate(p).ok());
  EXPECT_EQ(p.num_triplets, 15);
  EXPECT_EQ(p.registrations_per_triplet, 200);
  EXPECT_EQ(p.pruning_neighbours, 3000);
  EXPECT_DOUBLE_EQ(p.d_outlier, 0.20);
  EXPECT_DOUBLE_EQ(p.s_objmax, 0.20);
  EXPECT_DOUBLE_EQ(p.res_free, 0.04);
  EXPECT_DOUBLE_EQ(p.d_thresh, p.res_free / 2.0);
  EXPECT_DOUBLE_EQ(p.lambda, 0.02);
  EXPECT_EQ(p.num_hypotheses, 100);
  EXPECT_DOUBLE_EQ(p.psi, 0.8);
  EXPECT_EQ(p.num_triplets_movable, 50);
  EXPECT_DOUBLE_EQ(p.penalty_icp, 0.9);
  EXPECT_DOUBLE_EQ(p.penalty_pts_min, 0.8);
  EXPECT_DOUBLE_EQ(p.penalty_pts_max, 1.0);
  EXPECT_EQ(p.min_valid_points, 40);
  EXPECT_DOUBLE_EQ(p.contact_threshold, 0.1);
  EXPECT_DOUBLE_EQ(p.normal_radius, 0.007);
  EXPECT_DOUBLE_EQ(p.feature_radius, 0.010);
}

TEST(RecognitionParams, TableNamesAreUniqueAndDocumented) {
  std::set<std::string> names;
  for (const auto& d : param_descriptors()) {
    EXPECT_TRUE(names.insert(d.name).second) << d.name;
    EXPECT_NE(std::string(d.doc), "");
    EXPECT_NE(std::string(d.unit), "");
    EXPECT_NE(std::string(d.equation), "");
    EXPECT_LE(d.min, d.max) << d.name;
    EXPECT_EQ(find_param(d.name), &d);
  }
  EXPECT_EQ(find_param("no_such"), nullptr);
  EXPECT_GE(names.size(), 30u);
}

TEST(RecognitionParams, ValidationNamesParameterAndRange) {
  RecognitionParams p;
  p.normal_radius = -0.001;
  auto s = validate(p);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "normal_radius")) << s.error().message;
  EXPECT_TRUE(contains(s.error().message, "(0, 0.1]")) << s.error().message;

  p = {};
  p.psi = 1.5;
  s = validate(p);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "psi")) << s.error().message;
  EXPECT_TRUE(contains(s.error().message, "[0, 1]")) << s.error().message;

  p = {};
  p.num_hypotheses = 0;
  s = validate(p);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "num_hypotheses")) << s.error().message;
  EXPECT_TRUE(contains(s.error().message, "[1, 100000]")) << s.error().message;

  p = {};
  p.d_outlier = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(validate(p).ok());

  p = {};
  p.penalty_pts_min = 0.95;
  p.penalty_pts_max = 0.9;
  s = validate(p);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "penalty_pts_min")) << s.error().message;
}

TEST(RecognitionParams, SetParamParsesEveryType) {
  RecognitionParams p;
  ASSERT_TRUE(set_param(p, "d_outlier", "0.05").ok());
  EXPECT_DOUBLE_EQ(p.d_outlier, 0.05);
  ASSERT_TRUE(set_param(p, "num_hypotheses=250").ok());
  EXPECT_EQ(p.num_hypotheses, 250);
  ASSERT_TRUE(set_param(p, "use_free_space", "false").ok());
  EXPECT_FALSE(p.use_free_space);
  ASSERT_TRUE(set_param(p, "use_free_space", "1").ok());
  EXPECT_TRUE(p.use_free_space);
  ASSERT_TRUE(set_param(p, "lambda", "1e-3").ok());
  EXPECT_DOUBLE_EQ(p.lambda, 1e-3);
}

TEST(RecognitionParams, SetParamErrorsLeaveParamsUnchanged) {
  RecognitionParams p;
  const std::string before = params_hash(p);

  auto s = set_param(p, "no_such_param", "1");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "unknown parameter 'no_such_param'")) << s.error().message;

  s = set_param(p, "psi", "1.5");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "'psi'")) << s.error().message;
  EXPECT_TRUE(contains(s.error().message, "[0, 1]")) << s.error().message;

  s = set_param(p, "num_hypotheses", "0");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "num_hypotheses")) << s.error().message;

  s = set_param(p, "feature_radius", "-0.01");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.error().message, "feature_radius")) << s.error().message;
  EXPECT_TRUE(contains(s.error().message, "(0, 0.1]")) << s.error().message;

  for (const char* bad : {"abc", "", "0.1x", "nan", "inf"}) {
    EXPECT_FALSE(set_param(p, "d_outlier", bad).ok()) << bad;
  }
  EXPECT_FALSE(set_param(p, "num_hypotheses", "2.5").ok());
  EXPECT_FALSE(set_param(p, "num_hypotheses", "99999999999999999999").ok());
  EXPECT_FALSE(set_param(p, "use_free_space", "yes").ok());
  EXPECT_FALSE(set_param(p, "=3").ok());
  EXPECT_FALSE(set_param(p, "psi").ok());
  EXPECT_EQ(params_hash(p), before);
}

TEST(RecognitionParams, JsonRoundTripIsExact) {
  RecognitionParams p;
  p.d_outlier = 0.1 + 0.2;  // not a short decimal
  p.lambda = 1.0 / 3.0;
  p.num_hypotheses = 77;
  p.use_free_space = false;
  const auto back = params_from_json(params_to_json(p));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(params_hash(*back), params_hash(p));
  EXPECT_EQ(back->d_outlier, p.d_outlier);
  EXPECT_EQ(back->lambda, p.lambda);
  EXPECT_FALSE(back->use_free_space);
}

TEST(RecognitionParams, JsonPartialKeepsDefaults) {
  const auto p = params_from_json(R"({"psi": 0.5, "num_triplets": 30})");
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_DOUBLE_EQ(p->psi, 0.5);
  EXPECT_EQ(p->num_triplets, 30);
  EXPECT_DOUBLE_EQ(p->d_outlier, RecognitionParams{}.d_outlier);
  EXPECT_DOUBLE_EQ(params_from_json(R"({"d_outlier": 1})")->d_outlier, 1.0);  // integer for a double
}

TEST(RecognitionParams, JsonErrorsNameSourceKeyAndRange) {
  auto r = params_from_json(R"({"psi": 0.5, "sigma": 1})", "my.json");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "my.json")) << r.error().message;
  EXPECT_TRUE(contains(r.error().message, "unknown parameter 'sigma'")) << r.error().message;

  r = params_from_json(R"({"num_hypotheses": "100"})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "num_hypotheses")) << r.error().message;
  EXPECT_TRUE(contains(r.error().message, "integer")) << r.error().message;

  r = params_from_json(R"({"num_hypotheses": 2.5})");
  ASSERT_FALSE(r.ok());
  r = params_from_json(R"({"use_free_space": 1})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "use_free_space")) << r.error().message;
  r = params_from_json(R"({"d_outlier": true})");
  ASSERT_FALSE(r.ok());

  r = params_from_json(R"({"psi": 2})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "psi")) << r.error().message;
  EXPECT_TRUE(contains(r.error().message, "[0, 1]")) << r.error().message;

  r = params_from_json(R"({"num_hypotheses": 0})");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "num_hypotheses")) << r.error().message;
  r = params_from_json(R"({"num_hypotheses": -5000000000})");
  ASSERT_FALSE(r.ok());

  EXPECT_FALSE(params_from_json("[1, 2]").ok());
  EXPECT_FALSE(params_from_json("{\"psi\": ").ok());
}

TEST(RecognitionParams, SaveAndLoadFile) {
  const auto path = std::filesystem::temp_directory_path() / "haptoscope_test_recognition_params.json";
  RecognitionParams p;
  p.icp_max_translation = 0.0123;
  ASSERT_TRUE(save_params(p, path.string()).ok());
  const auto back = load_params(path.string());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(params_hash(*back), params_hash(p));
  std::filesystem::remove(path);

  const auto missing = load_params("/nonexistent/params.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(contains(missing.error().message, "/nonexistent/params.json"));
}

TEST(RecognitionParams, HashIgnoresKeyOrderAndFormatting) {
  const auto a = params_from_json(R"({"psi": 0.5, "lambda": 0.03, "num_triplets": 20})");
  const auto b = params_from_json("{\n  \"num_triplets\" : 20,\n\n\t\"lambda\":3e-2 ,\"psi\":0.50}");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(params_hash(*a), params_hash(*b));
  EXPECT_EQ(params_hash(*a).size(), 16u);
  EXPECT_EQ(params_hash(RecognitionParams{}), params_hash(RecognitionParams{}));
  // Giving a default explicitly is the same parameter set.
  EXPECT_EQ(params_hash(*params_from_json(R"({"psi": 0.8})")), params_hash(RecognitionParams{}));
}

TEST(RecognitionParams, HashChangesWithEveryValue) {
  const RecognitionParams base;
  const std::string h0 = params_hash(base);
  for (const auto& d : param_descriptors()) {
    RecognitionParams p = base;
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(p.*m)>;
          if constexpr (std::is_same_v<T, bool>) {
            p.*m = !(p.*m);
          } else if constexpr (std::is_same_v<T, int>) {
            p.*m = p.*m + 1;
          } else {
            p.*m = std::nextafter(p.*m, 1e9);  // one ulp
          }
        },
        d.member);
    EXPECT_NE(params_hash(p), h0) << d.name;
  }
}

TEST(RecognitionParams, CanonicalFormIsSortedAndBitExact) {
  const std::string c = canonical_params(RecognitionParams{});
  EXPECT_EQ(c.rfind("haptoscope.recognition.params.v1\n", 0), 0u);
  EXPECT_TRUE(contains(c, "d_outlier=3fc999999999999a\n")) << c;  // 0.2
  EXPECT_TRUE(contains(c, "num_hypotheses=100\n"));
  EXPECT_TRUE(contains(c, "use_free_space=1\n"));
  EXPECT_LT(c.find("contact_threshold="), c.find("d_outlier="));
  EXPECT_LT(c.find("d_thresh="), c.find("lambda="));
}

}  // namespace
}  // namespace haptoscope::recognition
