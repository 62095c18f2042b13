#pragma once
// The interactive context provider: a GLFW window with a GL 3.3 core context running the shared
// viewer frame (widgets/viewer_frame.hpp) until the window closes.

#include <string>

#include "core/common/result.hpp"

namespace haptoscope::app {

struct ViewOptions {
  std::string session_path;   // may be empty
  std::string database_path;  // may be empty
  int width = 1600, height = 1000;
};

// Returns after the window is closed; an error when no window could be opened (no display).
[[nodiscard]] Status run_glfw_viewer(const ViewOptions& options);

}  // namespace haptoscope::app
