// The recogniser's requests to the explorer and their action-text form (thesis §8.5).

#include <gtest/gtest.h>

#include "core/exploration/exploration_request.hpp"

namespace haptoscope::exploration {
namespace {

TEST(ExplorationRequest, RoundTripsThroughTheActionText) {
  const ExplorationRequest region{ExplorationRequest::Kind::explore_region, 7, {}};
  EXPECT_EQ(format_request(region), "request=explore-region:7");
  const auto r = parse_request("follow-edge;edge=3;" + format_request(region));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->kind, ExplorationRequest::Kind::explore_region);
  EXPECT_EQ(r->region, 7);

  const ExplorationRequest point{ExplorationRequest::Kind::go_to_point, -1,
                                 Eigen::Vector3d(0.125, -0.5, 1e-3)};
  const auto p = parse_request("go-to-point;" + format_request(point));
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->kind, ExplorationRequest::Kind::go_to_point);
  EXPECT_LT((p->point - point.point).norm(), 1e-9);
}

TEST(ExplorationRequest, MalformedOrMissingRequestsAreNone) {
  EXPECT_FALSE(parse_request("follow-edge;edge=3").has_value());
  EXPECT_FALSE(parse_request("").has_value());
  EXPECT_FALSE(parse_request("request=explore-region:").has_value());
  EXPECT_FALSE(parse_request("request=explore-region:-2").has_value());
  EXPECT_FALSE(parse_request("request=explore-region:1.5").has_value());
  EXPECT_FALSE(parse_request("request=go-to-point:1,2").has_value());
  EXPECT_FALSE(parse_request("request=go-to-point:1,2,x").has_value());
  EXPECT_FALSE(parse_request("request=go-to-point:1,2,nan").has_value());
  EXPECT_FALSE(parse_request("request=jump:1").has_value());
}

}  // namespace
}  // namespace haptoscope::exploration
