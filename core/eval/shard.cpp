#include "core/eval/shard.hpp"

#include <cctype>

namespace haptoscope::eval {
namespace {

bool parse_positive(const std::string& s, int& out) {
  if (s.empty() || s.size() > 6) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  out = std::stoi(s);
  return out >= 1;
}

}  // namespace

Result<Shard> parse_shard(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return Error{"--shard: expected i/n with integers 1 <= i <= n <= 100000 (e.g. 1/4), got \"" + text +
                 "\"" + (why.empty() ? "" : ": " + why)};
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return bad("no '/'");
  Shard s;
  if (!parse_positive(text.substr(0, slash), s.index) || !parse_positive(text.substr(slash + 1), s.count))
    return bad("");
  if (s.count > 100000) return bad("n too large");
  if (s.index > s.count) return bad("i is greater than n");
  return s;
}

std::vector<std::size_t> shard_positions(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> out;
  const auto n = static_cast<std::size_t>(shard.count), first = static_cast<std::size_t>(shard.index - 1);
  for (std::size_t k = first; k < total; k += n) out.push_back(k);
  return out;
}

}  // namespace haptoscope::eval
