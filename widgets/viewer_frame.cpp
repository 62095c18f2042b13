#include "widgets/viewer_frame.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <string>
#include <vector>

#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {

// Letter keys use the GLFW key codes (ASCII capitals), which the headless provider mirrors.
constexpr int kKeyO = 'O';
constexpr int kKeyE = 'E';

bool pressed(ImGuiKey key, bool repeat = true) {
  return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key), repeat);
}

void apply_shortcuts(ViewerModel& model, ViewerUi& ui) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  if (pressed(ImGuiKey_LeftArrow)) model.set_step(model.step() - 1);
  if (pressed(ImGuiKey_RightArrow)) model.set_step(model.step() + 1);
  if (pressed(ImGuiKey_Home)) model.set_step(0);
  if (pressed(ImGuiKey_End)) model.set_step(model.steps() - 1);
  if (pressed(ImGuiKey_Space, false)) ui.playing = !ui.playing;
}

void advance_playback(ViewerModel& model, ViewerUi& ui) {
  if (!ui.playing || model.steps() == 0) return;
  ui.play_accumulator += ImGui::GetIO().DeltaTime * ui.play_steps_per_second;
  while (ui.play_accumulator >= 1.0) {
    ui.play_accumulator -= 1.0;
    if (model.step() + 1 >= model.steps()) {
      if (ui.loop) {
        model.set_step(0);
        continue;
      }
      ui.playing = false;
      ui.play_accumulator = 0.0;
      break;
    }
    model.set_step(model.step() + 1);
  }
}

struct OpenDialog {
  bool session = true;
  std::string path;
};

FrameResult draw_menu(ViewerModel& model, ViewerUi& ui, float& menu_height) {
  FrameResult result;
  static OpenDialog dialog;  // GUI thread only
  bool open_popup = false;
  const bool ctrl = ImGui::GetIO().KeyCtrl;
  if (ctrl && ImGui::IsKeyPressed(kKeyE, false) && ui.export_figure) ui.export_figure();
  if (ctrl && ImGui::IsKeyPressed(kKeyO, false)) {
    dialog = {true, model.session_path()};
    open_popup = true;
  }
  if (ImGui::BeginMainMenuBar()) {
    menu_height = ImGui::GetWindowSize().y;
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("Open session...", "Ctrl+O")) {
        dialog = {true, model.session_path()};
        open_popup = true;
      }
      if (ImGui::MenuItem("Open database...")) {
        dialog = {false, model.database_path()};
        open_popup = true;
      }
      if (ui.export_figure && ImGui::MenuItem("Export figure", "Ctrl+E")) ui.export_figure();
      ImGui::Separator();
      if (ImGui::MenuItem("Quit")) result.quit = true;
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      for (const PanelInfo& p : panels()) {
        bool& open = ui.open.try_emplace(p.name, true).first->second;
        ImGui::MenuItem(p.title, nullptr, &open);
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Reset layout")) ui.reset_layout = true;
      ImGui::EndMenu();
    }
    if (const LogLine* error = model.log().last_error()) {
      ImGui::SameLine(0, ImGui::GetFontSize() * 2);
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error->text.c_str());
    }
    ImGui::EndMainMenuBar();
  }
  if (open_popup) ImGui::OpenPopup("Open file");
  if (ImGui::BeginPopupModal("Open file", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(dialog.session ? "Session file (.hsession):" : "Object database (.hdb):");
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 30);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool enter = ImGui::InputText("##path", &dialog.path, ImGuiInputTextFlags_EnterReturnsTrue);
    if (ImGui::Button("Open") || enter) {
      if (dialog.session)
        (void)model.open_session(dialog.path);
      else
        (void)model.open_database(dialog.path);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  return result;
}

}  // namespace

FrameResult draw_viewer_frame(ViewerModel& model, ViewerUi& ui) {
  model.poll();
  FrameResult result;
  const ImGuiIO& io = ImGui::GetIO();
  PanelContext ctx{model, ui};

  if (!ui.only_panel.empty()) {  // one panel filling the display (render --panel)
    if (const PanelInfo* p = find_panel(ui.only_panel)) {
      ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
      ImGui::SetNextWindowSize(io.DisplaySize, ImGuiCond_Always);
      ImGui::Begin(p->title, nullptr,
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                       ImGuiWindowFlags_NoSavedSettings);
      p->draw(ctx);
      ImGui::End();
    }
    return result;
  }

  apply_shortcuts(model, ui);
  advance_playback(model, ui);
  float menu_height = 0.0f;
  result = draw_menu(model, ui, menu_height);
  const float work_w = io.DisplaySize.x, work_h = std::max(1.0f, io.DisplaySize.y - menu_height);
  const ImGuiCond cond = ui.headless || ui.reset_layout ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
  // Open panels grouped by slot (rect): one window per slot, tabs when several share it.
  std::vector<std::vector<const PanelInfo*>> groups;
  for (const PanelInfo& p : panels()) {
    if (!ui.open.try_emplace(p.name, true).first->second) continue;
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& g) { return same_rect(g.front()->rect, p.rect); });
    if (it == groups.end())
      groups.push_back({&p});
    else
      it->push_back(&p);
  }
  for (const auto& group : groups) {
    const PanelRect& r = group.front()->rect;
    ImGui::SetNextWindowPos(ImVec2(r.x * work_w, menu_height + r.y * work_h), cond);
    ImGui::SetNextWindowSize(ImVec2(r.w * work_w, r.h * work_h), cond);
    if (group.size() == 1) {
      const PanelInfo& p = *group.front();
      if (ImGui::Begin(p.title, &ui.open[p.name], ImGuiWindowFlags_NoCollapse)) p.draw(ctx);
      ImGui::End();
      continue;
    }
    const std::string id = std::string("###slot_") + group.front()->name;
    if (ImGui::Begin(id.c_str(), nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar) &&
        ImGui::BeginTabBar("##tabs", ImGuiTabBarFlags_Reorderable)) {
      for (const PanelInfo* p : group) {
        if (ImGui::BeginTabItem(p->title, &ui.open[p->name])) {
          p->draw(ctx);
          ImGui::EndTabItem();
        }
      }
      ImGui::EndTabBar();
    }
    ImGui::End();
  }
  ui.reset_layout = false;
  return result;
}

}  // namespace haptoscope::widgets
