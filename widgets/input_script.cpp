#include "widgets/input_script.hpp"

#include <cmath>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace haptoscope::widgets {

namespace {

std::map<std::string, ItemRect>& items() {
  static std::map<std::string, ItemRect> rects;  // GUI thread only
  return rects;
}

// GLFW key codes (letters and digits are ASCII), as both providers map them (headless_renderer.cpp).
bool key_code(const std::string& name, int& code) {
  if (name.size() == 1 && ((name[0] >= 'A' && name[0] <= 'Z') || (name[0] >= '0' && name[0] <= '9'))) {
    code = name[0];
    return true;
  }
  static const std::map<std::string, int> kNamed = {
      {"Tab", 258}, {"Left", 263}, {"Right", 262}, {"Up", 265},     {"Down", 264},     {"Home", 268},
      {"End", 269}, {"Space", 32}, {"Enter", 257}, {"Escape", 256}, {"Backspace", 259}};
  auto it = kNamed.find(name);
  if (it == kNamed.end()) return false;
  code = it->second;
  return true;
}

constexpr int kGlfwLeftControl = 341, kGlfwLeftShift = 340;

}  // namespace

void note_item(const std::string& id) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  items()[id] = {a.x, a.y, b.x, b.y};
}

void note_rect(const std::string& id, const ItemRect& rect) { items()[id] = rect; }

const std::map<std::string, ItemRect>& noted_items() { return items(); }

Result<std::vector<InputAction>> load_input_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot read the input script"};
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    return Error{path + ": not JSON (" + std::string(e.what()) + ")"};
  }
  if (!j.is_array()) return Error{path + ": expected a JSON array of actions"};
  std::vector<InputAction> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& a = j[i];
    const std::string where = path + ": action " + std::to_string(i);
    if (!a.is_object()) return Error{where + ": expected an object"};
    InputAction act;
    if (a.contains("click") || a.contains("drag")) {
      const bool drag = a.contains("drag");
      const char* what = drag ? "drag" : "click";
      if (!a[what].is_string()) return Error{where + ": " + what + ": expected an item name"};
      act.kind = drag ? InputAction::Kind::drag : InputAction::Kind::click;
      act.item = a[what].get<std::string>();
      if (a.contains("at")) {
        const auto& p = a["at"];
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
          return Error{where + ": at: expected [u, v], fractions of the item's width and height"};
        act.at_u = p[0].get<float>();
        act.at_v = p[1].get<float>();
      }
      if (a.contains("button")) {
        if (!a["button"].is_string() || (a["button"] != "left" && a["button"] != "right"))
          return Error{where + ": button: expected \"left\" or \"right\""};
        act.button = a["button"] == "right" ? 1 : 0;
      }
      if (drag) {
        const auto& by = a.value("by", nlohmann::json());
        if (!by.is_array() || by.size() != 2 || !by[0].is_number() || !by[1].is_number())
          return Error{where + ": by: expected [dx, dy], the move in pixels"};
        act.x = by[0].get<float>();
        act.y = by[1].get<float>();
        act.steps = a.value("steps", 4);
        if (act.steps < 1 || act.steps > 1000) return Error{where + ": steps: expected an integer 1..1000"};
      }
    } else if (a.contains("click_at") || a.contains("move_to")) {
      const char* what = a.contains("click_at") ? "click_at" : "move_to";
      const auto& p = a[what];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        return Error{where + ": " + what + ": expected [x, y] in pixels"};
      act.kind = a.contains("click_at") ? InputAction::Kind::click_at : InputAction::Kind::move_to;
      act.x = p[0].get<float>();
      act.y = p[1].get<float>();
    } else if (a.contains("key")) {
      if (!a["key"].is_string() || !key_code(a["key"].get<std::string>(), act.key))
        return Error{where +
                     ": key: expected a letter, a digit or Tab, Left, Right, Up, Down, Home, End, "
                     "Space, Enter, Escape, Backspace"};
      act.kind = InputAction::Kind::key;
      act.ctrl = a.value("ctrl", false);
      act.shift = a.value("shift", false);
    } else if (a.contains("text")) {
      if (!a["text"].is_string()) return Error{where + ": text: expected a string"};
      act.kind = InputAction::Kind::text;
      act.text = a["text"].get<std::string>();
    } else if (a.contains("frames")) {
      if (!a["frames"].is_number_integer() || a["frames"].get<int>() < 1 || a["frames"].get<int>() > 10000)
        return Error{where + ": frames: expected an integer 1..10000"};
      act.kind = InputAction::Kind::frames;
      act.frames = a["frames"].get<int>();
    } else {
      return Error{where + ": expected one of click, drag, click_at, move_to, key, text, frames"};
    }
    out.push_back(std::move(act));
  }
  return out;
}

Status InputPlayer::before_frame(ImGuiIO& io) {
  if (idle_left_ > 0) {
    --idle_left_;
    return ok_status();
  }
  if (phase_ == 3) {  // a drag: the pointer moves with the button held, then phase 2 releases
    const InputAction& act = actions_[next_ - 1];
    // From the press point, not from the last position: ImGui floors io.MousePos every frame, so
    // adding a fractional step to it would lose up to a pixel per step.
    const float done = static_cast<float>(act.steps - --moves_left_) / static_cast<float>(act.steps);
    io.MousePos = ImVec2(drag_from_.x + done * act.x, drag_from_.y + done * act.y);
    if (moves_left_ == 0) phase_ = 2;
    return ok_status();
  }
  if (phase_ == 2) {  // release what the last frame pressed, then let one frame see the release
    io.MouseDown[0] = io.MouseDown[1] = false;
    if (pending_key_ >= 0) io.KeysDown[pending_key_] = false;
    io.KeysDown[kGlfwLeftControl] = io.KeysDown[kGlfwLeftShift] = false;
    io.KeyCtrl = io.KeyShift = false;
    pending_key_ = -1;
    phase_ = 0;
    idle_left_ = 1;
    return ok_status();
  }
  if (phase_ == 1) {  // the pointer rested one frame over the target (hover): press now
    const InputAction& act = actions_[next_ - 1];
    if (act.kind == InputAction::Kind::key) {
      io.KeyCtrl = act.ctrl;
      io.KeyShift = act.shift;
      io.KeysDown[kGlfwLeftControl] = act.ctrl;
      io.KeysDown[kGlfwLeftShift] = act.shift;
      io.KeysDown[act.key] = true;
      pending_key_ = act.key;
      phase_ = 2;
    } else if (act.kind == InputAction::Kind::drag) {
      io.MouseDown[0] = true;
      moves_left_ = act.steps;
      drag_from_ = ImVec2(std::floor(io.MousePos.x), std::floor(io.MousePos.y));
      phase_ = 3;
    } else {
      io.MouseDown[act.kind == InputAction::Kind::click ? act.button : 0] = true;
      phase_ = 2;
    }
    return ok_status();
  }
  if (next_ >= actions_.size()) return ok_status();
  const InputAction& act = actions_[next_++];
  switch (act.kind) {
    case InputAction::Kind::frames:
      idle_left_ = act.frames - 1;
      return ok_status();
    case InputAction::Kind::text:
      io.AddInputCharactersUTF8(act.text.c_str());
      idle_left_ = 1;
      return ok_status();
    case InputAction::Kind::click:
    case InputAction::Kind::drag: {
      auto it = items().find(act.item);
      if (it == items().end()) {
        std::string known;
        for (const auto& [name, rect] : items()) known += (known.empty() ? "" : ", ") + name;
        return Error{"input script: no item \"" + act.item + "\" on screen (known: " + known + ")"};
      }
      const ItemRect& r = it->second;
      io.MousePos = ImVec2(r.x0 + act.at_u * (r.x1 - r.x0), r.y0 + act.at_v * (r.y1 - r.y0));
      phase_ = 1;
      return ok_status();
    }
    case InputAction::Kind::click_at:
      io.MousePos = ImVec2(act.x, act.y);
      phase_ = 1;
      return ok_status();
    case InputAction::Kind::move_to:  // one frame sees the pointer there
      io.MousePos = ImVec2(act.x, act.y);
      idle_left_ = 1;
      return ok_status();
    case InputAction::Kind::key:
      io.KeyCtrl = act.ctrl;
      io.KeyShift = act.shift;
      phase_ = 1;
      return ok_status();
  }
  return ok_status();
}

}  // namespace haptoscope::widgets
