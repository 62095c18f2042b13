#pragma once
// Where the viewer keeps per-user state: $XDG_CONFIG_HOME/haptoscope (else ~/.config/haptoscope).
// The layout (imgui.ini) and the recent-files list (recent.json) live there.

#include <string>

namespace haptoscope::widgets {

// The folder, created when missing; empty when neither XDG_CONFIG_HOME nor HOME is set or the folder
// cannot be made (the viewer then persists nothing).
[[nodiscard]] std::string user_config_dir();
// user_config_dir()/name, or empty when there is no config folder.
[[nodiscard]] std::string user_config_file(const std::string& name);

}  // namespace haptoscope::widgets
