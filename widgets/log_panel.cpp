// Log panel: the viewer's messages (opened files, runs, errors), newest at the bottom.

#include <imgui.h>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

void draw_log_panel(PanelContext& ctx) {
  ImGui::BeginChild("##log", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
  for (const LogLine& line : ctx.model.log().lines()) {
    const ImVec4 colour = line.level == LogLevel::error     ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f)
                          : line.level == LogLevel::warning ? ImVec4(1.0f, 0.8f, 0.35f, 1.0f)
                                                            : ImVec4(0.8f, 0.8f, 0.8f, 1.0f);
    if (!ctx.ui.headless) {  // headless figures must not depend on when they were made
      ImGui::TextColored(ImVec4(0.5f, 0.5f, 0.5f, 1.0f), "%7.2f", line.seconds);
      ImGui::SameLine();
    }
    ImGui::TextColored(colour, "%s", line.text.c_str());
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
}

}  // namespace haptoscope::widgets
