#pragma once
// A strict command-line parser: every flag must be declared; unknown flags, missing values and
// malformed numbers are errors that name the flag.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::app {

struct FlagSpec {
  std::string name;  // without the leading dashes, e.g. "steps"
  bool takes_value = true;
  std::string help;  // "N: exploration steps (default 20)"
};

struct ParsedArgs {
  std::map<std::string, std::vector<std::string>> flags;
  std::vector<std::string> positional;

  [[nodiscard]] bool has(const std::string& name) const { return flags.count(name) > 0; }
  [[nodiscard]] std::optional<std::string> get(const std::string& name) const;
};

[[nodiscard]] Result<ParsedArgs> parse_args(const std::vector<std::string>& args,
                                            const std::vector<FlagSpec>& specs, const std::string& command);

[[nodiscard]] std::string usage_of(const std::string& synopsis, const std::vector<FlagSpec>& specs);

[[nodiscard]] Result<double> parse_double(const std::string& text, const std::string& flag);
[[nodiscard]] Result<long long> parse_integer(const std::string& text, const std::string& flag);
// Comma-separated numbers, e.g. "0.1,0,0,0,0,1.57".
[[nodiscard]] Result<std::vector<double>> parse_double_list(const std::string& text, const std::string& flag);

}  // namespace haptoscope::app
