#include "widgets/user_config.hpp"

#include <cstdlib>
#include <filesystem>

namespace haptoscope::widgets {

std::string user_config_dir() {
  std::filesystem::path dir;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg)
    dir = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home)
    dir = std::filesystem::path(home) / ".config";
  else
    return {};
  dir /= "haptoscope";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return ec ? std::string() : dir.string();
}

std::string user_config_file(const std::string& name) {
  const std::string dir = user_config_dir();
  return dir.empty() ? std::string() : (std::filesystem::path(dir) / name).string();
}

}  // namespace haptoscope::widgets
