#pragma once
// --shard i/n: a deterministic partition of a session list over n shards (round robin by position:
// shard i of n takes the sessions at 0-based positions k with k mod n == i - 1), so every scheduler
// that gives each machine the same list and its own i covers every session exactly once.

#include <cstddef>
#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::eval {

struct Shard {
  int index = 1;  // 1-based
  int count = 1;
  [[nodiscard]] bool whole() const { return count == 1; }
};

// "i/n" with integers 1 <= i <= n <= 100000; the message names the flag and the expected form.
[[nodiscard]] Result<Shard> parse_shard(const std::string& text);

// Positions (0-based, ascending) of the `total` sessions that belong to the shard.
[[nodiscard]] std::vector<std::size_t> shard_positions(std::size_t total, const Shard& shard);

}  // namespace haptoscope::eval
