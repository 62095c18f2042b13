#include "widgets/export_dialog.hpp"

#include <imgui.h>

#include <string>

#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

void draw_export_dialog(ExportDialog& d, ViewerUi& ui) {
  if (d.open_requested) {
    ImGui::OpenPopup("Export figure");
    d.open_requested = false;
  }
  if (!ImGui::BeginPopupModal("Export figure", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ExportChoice& c = d.choice;
  ImGui::TextUnformatted("What:");
  if (ImGui::RadioButton("whole window", c.panel == "window")) c.panel = "window";
  note_item("export.panel.window");
  for (const PanelInfo& p : panels()) {
    if (ImGui::RadioButton(p.title, c.panel == p.name)) c.panel = p.name;
    note_item(std::string("export.panel.") + p.name);
  }
  const bool plots = c.panel == "plots";
  if (!plots) c.output = "png";
  ImGui::Separator();
  ImGui::TextUnformatted("Format:");
  static constexpr const char* kFormats[] = {"png", "pdf", "eps", "csv"};
  static constexpr const char* kLabels[] = {"PNG image", "PDF (vector) + CSV", "EPS (vector) + CSV",
                                            "CSV data only"};
  for (int i = 0; i < 4; ++i) {
    const bool vector_only = i > 0;
    if (vector_only && !plots) ImGui::BeginDisabled();
    if (ImGui::RadioButton(kLabels[i], c.output == kFormats[i])) c.output = kFormats[i];
    note_item(std::string("export.format.") + kFormats[i]);
    if (vector_only && !plots) ImGui::EndDisabled();
  }
  if (!plots) ImGui::TextDisabled("PDF, EPS and CSV: the Plots panel");
  if (c.output == "png") {
    ImGui::TextUnformatted("Scale (re-rendered, not upscaled):");
    for (int s : {1, 2, 4}) {
      ImGui::SameLine();
      if (ImGui::RadioButton((std::to_string(s) + "x").c_str(), c.scale == s)) c.scale = s;
      note_item("export.scale." + std::to_string(s));
    }
  } else {
    c.scale = 1;
  }
  ImGui::TextDisabled("written to ./haptoscope-figures/ with a recipe (haptoscope figure RECIPE.json)");
  if (ImGui::Button("Export")) {
    if (ui.export_figure) ui.export_figure(c);
    ImGui::CloseCurrentPopup();
  }
  note_item("export.go");
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false))
    ImGui::CloseCurrentPopup();
  note_item("export.cancel");
  ImGui::EndPopup();
}

}  // namespace haptoscope::widgets
