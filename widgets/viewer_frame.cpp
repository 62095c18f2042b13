#include "widgets/viewer_frame.hpp"

#include <imgui.h>

#include <algorithm>
#include <string>
#include <vector>

#include "widgets/annotation_actions.hpp"
#include "widgets/export_dialog.hpp"
#include "widgets/file_browser.hpp"
#include "widgets/input_script.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

namespace {

// Letter keys use the GLFW key codes (ASCII capitals), which the headless provider mirrors.
constexpr int kKeyO = 'O';
constexpr int kKeyE = 'E';

// For figure recipes: the content area a panel is drawn into, and the window around it (ViewerUi).
void note_drawn_content(ViewerUi& ui, const char* panel) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ui.drawn_content[panel] = {std::max(0.0f, avail.x), std::max(0.0f, avail.y)};
}

void note_drawn_window(ViewerUi::DrawnWindow& drawn, const char* panel) {
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  drawn = {pos.x, pos.y, size.x, size.y, panel};
}

// For scripted input (moving and resizing windows in tests): the title bar of a window that has one
// ("window.<first panel>.title") and its bottom-right resize grip ("window.<first panel>.grip").
void note_window_handles(const char* first_panel, bool title_bar) {
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  const std::string name = std::string("window.") + first_panel;
  if (title_bar) note_rect(name + ".title", {pos.x, pos.y, pos.x + size.x, pos.y + ImGui::GetFrameHeight()});
  const float grip = ImGui::GetFontSize() * 0.8f;
  note_rect(name + ".grip", {pos.x + size.x - grip, pos.y + size.y - grip, pos.x + size.x, pos.y + size.y});
}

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

// Opens a session or database from a dialog or the recent list; a success goes first in the recent
// files, a failure is logged (and returned: the dialog shows it).
Status open_document(ViewerModel& model, ViewerUi& ui, RecentKind kind, const std::string& path) {
  Status s = kind == RecentKind::session ? model.open_session(path) : model.open_database(path);
  if (s) {
    if (Status saved = ui.recent.note_opened(kind, path); !saved)
      model.log().warning("recent files not saved: " + saved.error().message);
  }
  return s;
}

void open_browser(FileBrowser& browser, const ViewerModel& model, const ViewerUi& ui, RecentKind kind) {
  const bool session = kind == RecentKind::session;
  std::string start = session ? model.session_path() : model.database_path();
  if (start.empty()) start = session ? model.database_path() : model.session_path();
  browser.open(session ? "Open session" : "Open database", session ? ".hsession" : ".hdb", start,
               ui.recent.list.of_kind(kind));
}

FrameResult draw_menu(ViewerModel& model, ViewerUi& ui, float& menu_height) {
  FrameResult result;
  static FileBrowser browser;  // GUI thread only
  static RecentKind browsing = RecentKind::session;
  static ExportDialog exporter;
  const bool ctrl = ImGui::GetIO().KeyCtrl;
  if (ctrl && ImGui::IsKeyPressed(kKeyE, false) && ui.export_figure) exporter.open_requested = true;
  if (ctrl && ImGui::IsKeyPressed(kKeyO, false)) {
    browsing = RecentKind::session;
    open_browser(browser, model, ui, browsing);
  }
  if (ImGui::BeginMainMenuBar()) {
    menu_height = ImGui::GetWindowSize().y;
    const bool file_menu = ImGui::BeginMenu("File");
    note_item("menu.file");
    if (file_menu) {
      if (ImGui::MenuItem("Open session...", "Ctrl+O")) {
        browsing = RecentKind::session;
        open_browser(browser, model, ui, browsing);
      }
      note_item("menu.file.open_session");
      if (ImGui::MenuItem("Open database...")) {
        browsing = RecentKind::database;
        open_browser(browser, model, ui, browsing);
      }
      note_item("menu.file.open_database");
      if (ImGui::BeginMenu("Open recent", !ui.recent.list.files.empty())) {
        const std::vector<RecentFile> files = ui.recent.list.files;  // opening reorders the list
        for (std::size_t i = 0; i < files.size(); ++i) {
          const std::string label =
              std::string(files[i].kind == RecentKind::session ? "session  " : "database ") + files[i].path +
              "##recent" + std::to_string(i);
          if (ImGui::MenuItem(label.c_str())) (void)open_document(model, ui, files[i].kind, files[i].path);
          note_item("menu.file.recent." + std::to_string(i));
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Clear list")) {
          ui.recent.list.files.clear();
          if (!ui.recent.path.empty())
            if (Status s = save_recent_files(ui.recent.list, ui.recent.path); !s)
              model.log().warning("recent files not saved: " + s.error().message);
        }
        ImGui::EndMenu();
      }
      if (ui.export_figure && ImGui::MenuItem("Export figure...", "Ctrl+E")) exporter.open_requested = true;
      note_item("menu.file.export");
      ImGui::Separator();
      if (ImGui::MenuItem("Quit")) result.quit = true;
      ImGui::EndMenu();
    }
    draw_annotation_edit_menu(model);
    const bool view_menu = ImGui::BeginMenu("View");
    note_item("menu.view");
    if (view_menu) {
      for (const PanelInfo& p : panels()) {
        bool& open = ui.open.try_emplace(p.name, true).first->second;
        ImGui::MenuItem(p.title, nullptr, &open);
        note_item(std::string("menu.view.panel.") + p.name);
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Reset layout")) {  // every panel open again, each window at its default rect
        ui.reset_layout = true;
        for (const PanelInfo& p : panels()) ui.open[p.name] = true;
      }
      note_item("menu.view.reset_layout");
      ImGui::EndMenu();
    }
    draw_stale_results_indicator(model);
    if (const LogLine* error = model.log().last_error()) {
      ImGui::SameLine(0, ImGui::GetFontSize() * 2);
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error->text.c_str());
    }
    ImGui::EndMainMenuBar();
  }
  draw_file_browser(browser,
                    [&](const std::string& path) { return open_document(model, ui, browsing, path); });
  draw_export_dialog(exporter, ui);
  return result;
}

}  // namespace

FrameResult draw_viewer_frame(ViewerModel& model, ViewerUi& ui) {
  model.poll();
  FrameResult result;
  const ImGuiIO& io = ImGui::GetIO();
  PanelContext ctx{model, ui};
  apply_annotation_shortcuts(model);  // with any panel open (or none)

  if (!ui.only_panel.empty()) {  // one panel filling the display (render --panel)
    if (const PanelInfo* p = find_panel(ui.only_panel)) {
      ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
      ImGui::SetNextWindowSize(io.DisplaySize, ImGuiCond_Always);
      ImGui::Begin(p->title, nullptr,
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                       ImGuiWindowFlags_NoSavedSettings);
      note_drawn_content(ui, p->name);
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
  // Headless figures place every window at its default rect (or the recipe's) each frame; the GUI (and a
  // headless run with a layout file) only where the layout file has none, or on Reset layout.
  const bool fixed_layout = ui.headless && !ui.persisted_layout;
  const ImGuiCond cond = fixed_layout || ui.reset_layout ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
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
    const auto recorded =
        fixed_layout ? ui.recorded_windows.find(group.front()->name) : ui.recorded_windows.end();
    if (recorded != ui.recorded_windows.end()) {  // a figure recipe of a GUI layout
      const ViewerUi::DrawnWindow& w = recorded->second;
      ImGui::SetNextWindowPos(ImVec2(w.x * ui.scale, w.y * ui.scale), cond);
      ImGui::SetNextWindowSize(ImVec2(w.w * ui.scale, w.h * ui.scale), cond);
    } else {
      ImGui::SetNextWindowPos(ImVec2(r.x * work_w, menu_height + r.y * work_h), cond);
      ImGui::SetNextWindowSize(ImVec2(r.w * work_w, r.h * work_h), cond);
    }
    ViewerUi::DrawnWindow& drawn = ui.drawn_windows[group.front()->name];
    if (group.size() == 1) {
      const PanelInfo& p = *group.front();
      if (ImGui::Begin(p.title, &ui.open[p.name], ImGuiWindowFlags_NoCollapse)) {
        note_window_handles(p.name, true);
        note_drawn_content(ui, p.name);
        p.draw(ctx);
      }
      note_drawn_window(drawn, p.name);
      ImGui::End();
      continue;
    }
    const std::string id = std::string("###slot_") + group.front()->name;
    const bool shown =
        ImGui::Begin(id.c_str(), nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar);
    if (shown) note_window_handles(group.front()->name, false);
    if (shown && ImGui::BeginTabBar("##tabs", ImGuiTabBarFlags_Reorderable)) {
      for (const PanelInfo* p : group) {
        bool prefer = (fixed_layout || ui.reset_layout) && p->preferred && p->preferred(model);
        if (recorded != ui.recorded_windows.end()) prefer = recorded->second.tab == p->name;
        if (ImGui::BeginTabItem(p->title, &ui.open[p->name], prefer ? ImGuiTabItemFlags_SetSelected : 0)) {
          note_drawn_content(ui, p->name);
          p->draw(ctx);
          note_drawn_window(drawn, p->name);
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
