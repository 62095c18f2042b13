// The parts' contact-periphery threshold (RegionParams::edge_max_rise, docs/parts.md "Session 8"): by
// name, refused values, and part of the stored run's key (a stored run with another threshold is not
// served).

#include <gtest/gtest.h>

#include "core/parts/part_params.hpp"
#include "core/parts/parts_run_key.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::parts {
namespace {

TEST(EdgeMaxRise, ParameterByNameAndRefusals) {
  PartsParams p;
  EXPECT_DOUBLE_EQ(p.regions.edge_max_rise, 1.0);  // every edge by default (docs/parts.md "Session 8")
  ASSERT_TRUE(set_parts_param(p, "part_edge_max_rise=1"));
  EXPECT_DOUBLE_EQ(p.regions.edge_max_rise, 1.0);
  ASSERT_TRUE(set_parts_param(p, "part_edge_max_rise=0.08"));
  EXPECT_DOUBLE_EQ(p.regions.edge_max_rise, 0.08);
  for (const char* bad : {"part_edge_max_rise=-0.1", "part_edge_max_rise=abc", "part_edge_max_rise=0.1x",
                          "part_edge_max_rise=nan", "part_edge_max_rise=inf", "part_edge_max_rise="}) {
    const Status s = set_parts_param(p, bad);
    ASSERT_FALSE(s) << bad;
    EXPECT_NE(s.error().message.find("part_edge_max_rise"), std::string::npos) << s.error().message;
    EXPECT_DOUBLE_EQ(p.regions.edge_max_rise, 0.08) << bad;  // unchanged on error
  }
}

TEST(EdgeMaxRise, ChangesTheRunKeyButNotTheFiltersRandomStream) {
  PartsParams a, b;
  b.regions.edge_max_rise = 0.05;
  EXPECT_NE(parts_params_hash(a, "set"), parts_params_hash(b, "set"));
  // The filters' seeds derive from their parameter hash: the threshold is not a filter parameter, so
  // runs with and without it draw the same random streams (a paired comparison).
  EXPECT_EQ(recognition::params_hash(a.filter), recognition::params_hash(b.filter));
}

}  // namespace
}  // namespace haptoscope::parts
