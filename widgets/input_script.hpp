#pragma once
// Scripted ImGui input for headless tests of interactive panels (`haptoscope render --input
// SCRIPT.json`): clicks on named items, key presses with modifiers, typed text, and idle frames, fed
// to ImGui frame by frame before the final frames are rendered. Panels name the items a script may
// click with note_item("annotations.accept") right after the widget (its rect of the last frame is
// kept), so scripts do not depend on pixel positions.
//
// Script: a JSON array, one object per action, in order:
//   {"click": "annotations.accept"}         left click at the centre of a noted item
//   {"click": "tactile.pad.1", "at": [0.125, 0.5], "button": "right"}   at a fraction of its rect
//   {"drag": "scene.gizmo.translate.x", "by": [40, 0], "steps": 4}  press on an item, move, release
//   {"click_at": [x, y]}                     left click at pixels (top-left origin)
//   {"move_to": [x, y]}                      the pointer rests there, no click (e.g. off every item)
//   {"key": "Z", "ctrl": true, "shift": false}  one key (a letter or digit, Enter, Tab, Escape, ...)
//   {"text": "slipped"}                       characters typed into the focused text field
//   {"frames": 3}                             idle frames (layout, engine restarts)

#include <imgui.h>

#include <map>
#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::widgets {

struct ItemRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Records the rect of the last ImGui item under `id` (GUI thread; cheap, always on).
void note_item(const std::string& id);
void note_rect(const std::string& id, const ItemRect& rect);  // a rect that is not an ImGui item
[[nodiscard]] const std::map<std::string, ItemRect>& noted_items();

struct InputAction {
  enum class Kind { click, click_at, key, text, frames, drag, move_to } kind = Kind::frames;
  std::string item;                // click, drag
  float at_u = 0.5f, at_v = 0.5f;  // click, drag: where in the item's rect (fractions)
  int button = 0;                  // click: 0 left, 1 right
  float x = 0, y = 0;              // click_at, move_to; drag: the move in pixels
  int steps = 4;                   // drag: frames the move takes
  int key = 0;                     // key: the key code (GLFW codes, as the providers map them)
  bool ctrl = false, shift = false;
  std::string text;
  int frames = 1;
};

// Errors name the file, the action's index and the field.
[[nodiscard]] Result<std::vector<InputAction>> load_input_script(const std::string& path);

// Plays a script: call before_frame() before every ImGui::NewFrame(); done() once all actions ran.
class InputPlayer {
 public:
  explicit InputPlayer(std::vector<InputAction> actions) : actions_(std::move(actions)) {}
  // Sets the ImGui IO state for the next frame. An error when a click names an item no panel noted.
  [[nodiscard]] Status before_frame(ImGuiIO& io);
  [[nodiscard]] bool done() const { return next_ >= actions_.size() && phase_ == 0 && idle_left_ == 0; }

 private:
  std::vector<InputAction> actions_;
  std::size_t next_ = 0;
  int phase_ = 0;  // 0: start the next action; 1: press; 2: release; 3: drag moving
  int moves_left_ = 0;
  ImVec2 drag_from_;  // where the drag pressed (ImGui floors the pointer each frame)
  int idle_left_ = 0;
  int pending_key_ = -1;
};

}  // namespace haptoscope::widgets
