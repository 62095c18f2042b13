#include "app/cli_args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace haptoscope::app {

std::optional<std::string> ParsedArgs::get(const std::string& name) const {
  auto it = flags.find(name);
  if (it == flags.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

Result<ParsedArgs> parse_args(const std::vector<std::string>& args, const std::vector<FlagSpec>& specs,
                              const std::string& command) {
  ParsedArgs parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      parsed.positional.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const FlagSpec* spec = nullptr;
    for (const FlagSpec& s : specs)
      if (s.name == name) spec = &s;
    if (!spec)
      return Error{command + ": unknown flag --" + name + " (see: haptoscope " + command + " --help)"};
    if (!spec->takes_value) {
      if (inline_value) return Error{command + ": flag --" + name + " takes no value"};
      parsed.flags[name].push_back("");
      continue;
    }
    if (inline_value) {
      parsed.flags[name].push_back(*inline_value);
    } else if (i + 1 < args.size()) {
      parsed.flags[name].push_back(args[++i]);
    } else {
      return Error{command + ": flag --" + name + " needs a value"};
    }
  }
  return parsed;
}

std::string usage_of(const std::string& synopsis, const std::vector<FlagSpec>& specs) {
  std::ostringstream out;
  out << "usage: " << synopsis << "\n";
  for (const FlagSpec& s : specs) {
    std::string left = "  --" + s.name;
    if (left.size() < 22) left.resize(22, ' ');
    out << left << " " << s.help << "\n";
  }
  return out.str();
}

Result<double> parse_double(const std::string& text, const std::string& flag) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    return Error{"--" + flag + ": expected a number, got \"" + text + "\""};
  return v;
}

Result<long long> parse_integer(const std::string& text, const std::string& flag) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    return Error{"--" + flag + ": expected an integer, got \"" + text + "\""};
  return v;
}

Result<std::vector<double>> parse_double_list(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    auto v = parse_double(item, flag);
    if (!v) return v.error();
    values.push_back(*v);
  }
  return values;
}

}  // namespace haptoscope::app
