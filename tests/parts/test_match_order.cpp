// The order of a region's part matches (parts_recognizer.hpp, FittingParams::distinct_parts_first):
// the best hypothesis of each part first, in state order, then the rest; at most t.

#include <gtest/gtest.h>

#include "core/parts/part_params.hpp"
#include "core/parts/parts_recognizer.hpp"

namespace haptoscope::parts {
namespace {

// A state (best first) of (part, log weight) pairs; the id tells the hypotheses apart.
std::vector<recognition::TrackedHypothesis> state_of(const std::vector<std::pair<int, double>>& items) {
  std::vector<recognition::TrackedHypothesis> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    recognition::TrackedHypothesis t;
    t.hypothesis.id = static_cast<std::int64_t>(i);
    t.hypothesis.object = items[i].first;
    t.hypothesis.evaluation.log_weight = items[i].second;
    out.push_back(t);
  }
  return out;
}

std::vector<std::int64_t> ids(const std::vector<recognition::Hypothesis>& hs) {
  std::vector<std::int64_t> out;
  for (const auto& h : hs) out.push_back(h.id);
  return out;
}

TEST(MatchOrder, BestOfEachPartFirstThenTheRestInStateOrder) {
  // Part 7 holds the three best poses; parts 2 and 5 come after them in the state.
  const auto state = state_of({{7, -0.01}, {7, -0.02}, {7, -0.03}, {2, -0.04}, {7, -0.05}, {5, -0.06}});
  EXPECT_EQ(ids(ordered_matches(state, 50, true)), (std::vector<std::int64_t>{0, 3, 5, 1, 2, 4}));
  // The top 5 now name all three parts; in state order the top 5 would hold only parts 7 and 2.
  EXPECT_EQ(ids(ordered_matches(state, 5, true)), (std::vector<std::int64_t>{0, 3, 5, 1, 2}));
  EXPECT_EQ(ids(ordered_matches(state, 5, false)), (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
}

TEST(MatchOrder, AtMostTAndTheBestStaysFirst) {
  const auto state = state_of({{1, -0.1}, {1, -0.2}, {3, -0.3}});
  EXPECT_EQ(ids(ordered_matches(state, 2, true)), (std::vector<std::int64_t>{0, 2}));
  EXPECT_EQ(ids(ordered_matches(state, 1, true)), (std::vector<std::int64_t>{0}));
  EXPECT_TRUE(ordered_matches(state, 0, true).empty());
  EXPECT_TRUE(ordered_matches({}, 5, true).empty());
}

TEST(MatchOrder, ParameterByName) {
  PartsParams p;
  EXPECT_FALSE(p.fitting.distinct_parts_first);  // the state's order by default
  ASSERT_TRUE(set_parts_param(p, "part_distinct_first=1"));
  EXPECT_TRUE(p.fitting.distinct_parts_first);
  const Status bad = set_parts_param(p, "part_distinct_first=maybe");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("part_distinct_first"), std::string::npos);
  EXPECT_TRUE(p.fitting.distinct_parts_first);  // unchanged on error
}

}  // namespace
}  // namespace haptoscope::parts
