// Annotations panel, "Notes and bookmarks": the current step's note and the session's note (saved
// with a button: one edit per save, not per keystroke), a bookmark on the current step, and the list
// of bookmarks (a click jumps to the step).

#include <imgui.h>
#include <imgui_stdlib.h>

#include <string>

#include "core/annotation/annotation_edit.hpp"
#include "widgets/annotation_sections.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

struct NotesState {
  int loaded_step = -2;
  std::string step_note, session_note, bookmark;
  std::string loaded_step_note, loaded_session_note, loaded_bookmark;
};

std::string text_at(const std::map<int, std::string>& m, int key) {
  auto it = m.find(key);
  return it == m.end() ? std::string() : it->second;
}

std::optional<std::string> or_none(const std::string& s) {
  return s.empty() ? std::nullopt : std::optional(s);
}

}  // namespace

void draw_annotation_notes(PanelContext& ctx) {
  auto& st = ctx.ui.panel_state<NotesState>("annotations.notes");
  const auto& a = ctx.model.annotations()->annotations();
  const int step = ctx.model.step();
  // Reload the fields when the step or the stored text changes (undo, another editor), not while typing.
  const std::string note = text_at(a.notes, step), session_note = text_at(a.notes, -1),
                    bookmark = text_at(a.bookmarks, step);
  if (st.loaded_step != step || note != st.loaded_step_note) st.step_note = st.loaded_step_note = note;
  if (st.loaded_step != step || bookmark != st.loaded_bookmark) st.bookmark = st.loaded_bookmark = bookmark;
  if (session_note != st.loaded_session_note) st.session_note = st.loaded_session_note = session_note;
  st.loaded_step = step;

  const float width = std::max(ImGui::GetFontSize() * 6, ImGui::GetContentRegionAvail().x);
  ImGui::Text("note on step %d", step);
  ImGui::InputTextMultiline("##step_note", &st.step_note, ImVec2(width, ImGui::GetTextLineHeight() * 3));
  ImGui::BeginDisabled(st.step_note == note);
  if (ImGui::SmallButton("Save step note"))
    apply_annotation_edit(ctx, annotation::set_note(step, or_none(st.step_note)));
  ImGui::EndDisabled();
  ImGui::TextUnformatted("note on the session");
  ImGui::InputTextMultiline("##session_note", &st.session_note,
                            ImVec2(width, ImGui::GetTextLineHeight() * 2));
  ImGui::BeginDisabled(st.session_note == session_note);
  if (ImGui::SmallButton("Save session note"))
    apply_annotation_edit(ctx, annotation::set_note(-1, or_none(st.session_note)));
  ImGui::EndDisabled();

  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 12);
  ImGui::InputTextWithHint("##bookmark", "bookmark name", &st.bookmark);
  ImGui::SameLine();
  ImGui::BeginDisabled(st.bookmark.empty() || st.bookmark == bookmark);
  if (ImGui::SmallButton(bookmark.empty() ? "Bookmark this step" : "Rename"))
    apply_annotation_edit(ctx, annotation::set_bookmark(step, st.bookmark));
  note_item("annotations.bookmark");
  ImGui::EndDisabled();
  if (!bookmark.empty()) {
    ImGui::SameLine();
    if (ImGui::SmallButton("Remove"))
      apply_annotation_edit(ctx, annotation::set_bookmark(step, std::nullopt));
  }
  if (a.bookmarks.empty()) ImGui::TextDisabled("no bookmarks");
  for (const auto& [at, name] : a.bookmarks) {
    const std::string row = "step " + std::to_string(at) + ": " + name + "##bm" + std::to_string(at);
    if (ImGui::Selectable(row.c_str(), at == step)) ctx.model.set_step(at);
  }
}

}  // namespace haptoscope::widgets
