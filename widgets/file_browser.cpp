#include "widgets/file_browser.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>

#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace fs = std::filesystem;

Result<std::vector<DirEntry>> list_directory(const fs::path& dir, const std::string& extension) {
  std::error_code ec;
  fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  if (ec) return Error{dir.string() + ": cannot list the folder (" + ec.message() + ")"};
  std::vector<DirEntry> folders, files;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) return Error{dir.string() + ": cannot list the folder (" + ec.message() + ")"};
    const std::string name = it->path().filename().string();
    if (name.empty() || name.front() == '.') continue;
    std::error_code type_ec;
    if (it->is_directory(type_ec))
      folders.push_back({name, true});
    else if (extension.empty() || it->path().extension() == extension)
      files.push_back({name, false});
  }
  auto by_name = [](const DirEntry& a, const DirEntry& b) { return a.name < b.name; };
  std::sort(folders.begin(), folders.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);
  std::vector<DirEntry> out;
  const fs::path abs = fs::absolute(dir, ec).lexically_normal();
  if (abs.has_relative_path()) out.push_back({"..", true});
  out.insert(out.end(), folders.begin(), folders.end());
  out.insert(out.end(), files.begin(), files.end());
  return out;
}

void FileBrowser::open(std::string dialog_title, std::string filter, const std::string& start,
                       std::vector<std::string> recent_files) {
  title = std::move(dialog_title);
  extension = std::move(filter);
  recent = std::move(recent_files);
  std::error_code ec;
  fs::path p = start.empty() ? fs::current_path(ec) : fs::absolute(start, ec);
  if (!fs::is_directory(p, ec)) p = p.parent_path();
  if (p.empty() || !fs::is_directory(p, ec)) p = fs::current_path(ec);
  dir = p.lexically_normal();
  path_field = dir.string();
  selected.clear();
  error.clear();
  open_requested = true;
}

namespace {

// Goes into `target` if it is a folder; otherwise tries to open it. Returns true when the dialog closes.
bool choose(FileBrowser& b, const fs::path& target,
            const std::function<Status(const std::string&)>& open_file) {
  std::error_code ec;
  if (fs::is_directory(target, ec)) {
    b.dir = fs::absolute(target, ec).lexically_normal();
    b.path_field = b.dir.string();
    b.selected.clear();
    b.error.clear();
    return false;
  }
  if (Status s = open_file(target.string()); !s) {
    b.error = s.error().message;
    return false;
  }
  return true;
}

}  // namespace

void draw_file_browser(FileBrowser& b, const std::function<Status(const std::string&)>& open_file) {
  const std::string popup = b.title + "###file_browser";
  if (b.open_requested) {
    ImGui::OpenPopup(popup.c_str());
    b.open_requested = false;
  }
  const float font = ImGui::GetFontSize();
  ImGui::SetNextWindowSize(ImVec2(font * 40, font * 28), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal(popup.c_str(), nullptr)) return;
  bool close = false;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  if (ImGui::InputText("##path", &b.path_field, ImGuiInputTextFlags_EnterReturnsTrue))
    close = choose(b, fs::path(b.path_field), open_file);
  note_item("file_browser.path");

  auto listing = list_directory(b.dir, b.show_all ? std::string() : b.extension);
  const float footer = ImGui::GetFrameHeightWithSpacing() * 2 + (b.error.empty() ? 0 : font * 2.5f) +
                       (b.recent.empty() ? 0
                                         : ImGui::GetTextLineHeightWithSpacing() *
                                               (1 + std::min<std::size_t>(b.recent.size(), 4)));
  ImGui::BeginChild("##listing", ImVec2(0, -footer), true);
  if (!listing) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", listing.error().message.c_str());
  } else {
    for (const DirEntry& e : *listing) {
      const std::string label = e.directory ? e.name + "/" : e.name;
      if (ImGui::Selectable(label.c_str(), b.selected == e.name, ImGuiSelectableFlags_AllowDoubleClick)) {
        b.selected = e.name;
        if (!e.directory) b.path_field = (b.dir / e.name).string();
        if (e.directory || ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
          close = choose(b, b.dir / e.name, open_file);
      }
      note_item("file_browser.entry." + e.name);
    }
    if (listing->size() <= 1) ImGui::TextDisabled("(no %s files here)", b.extension.c_str());
  }
  ImGui::EndChild();

  if (!b.recent.empty()) {
    ImGui::TextDisabled("recent:");
    for (std::size_t i = 0; i < b.recent.size() && i < 4; ++i) {
      if (ImGui::Selectable(b.recent[i].c_str(), false)) close = choose(b, fs::path(b.recent[i]), open_file);
      note_item("file_browser.recent." + std::to_string(i));
    }
  }
  if (!b.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", b.error.c_str());
  ImGui::Checkbox(("all files (not only *" + b.extension + ")").c_str(), &b.show_all);
  if (ImGui::Button("Open")) close = choose(b, fs::path(b.path_field), open_file);
  note_item("file_browser.open");
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false))
    close = true;
  note_item("file_browser.cancel");
  if (close) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

}  // namespace haptoscope::widgets
