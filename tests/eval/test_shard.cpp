// --shard i/n: parsing (errors name the flag) and the round-robin partition (disjoint, complete).

#include <gtest/gtest.h>

#include <set>

#include "core/eval/shard.hpp"

namespace haptoscope::eval {
namespace {

TEST(Shard, ParsesValidSpecs) {
  auto s = parse_shard("2/5");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 5);
  EXPECT_FALSE(s->whole());
  auto one = parse_shard("1/1");
  ASSERT_TRUE(one.ok());
  EXPECT_TRUE(one->whole());
}

TEST(Shard, RefusesBadSpecsNamingTheFlag) {
  for (const char* bad :
       {"", "3", "0/2", "3/2", "1/0", "a/b", "1/2/3", "-1/2", "1/ 2", "1.5/2", "1/1000000"}) {
    auto s = parse_shard(bad);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.error().message.find("--shard"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("i/n"), std::string::npos) << s.error().message;
  }
}

TEST(Shard, PartitionIsDisjointCompleteAndRoundRobin) {
  for (std::size_t total : {0u, 1u, 7u, 20u})
    for (int n : {1, 2, 3, 8}) {
      std::set<std::size_t> all;
      std::size_t sum = 0;
      for (int i = 1; i <= n; ++i) {
        const auto p = shard_positions(total, Shard{i, n});
        sum += p.size();
        for (std::size_t k : p) {
          EXPECT_EQ(k % static_cast<std::size_t>(n), static_cast<std::size_t>(i - 1));
          all.insert(k);
        }
      }
      EXPECT_EQ(sum, total);
      EXPECT_EQ(all.size(), total);
    }
  EXPECT_EQ(shard_positions(5, Shard{2, 2}), (std::vector<std::size_t>{1, 3}));
}

}  // namespace
}  // namespace haptoscope::eval
