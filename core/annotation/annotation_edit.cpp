#include "core/annotation/annotation_edit.hpp"

#include <algorithm>
#include <array>
#include <set>

#include "core/annotation/utf8.hpp"

namespace haptoscope::annotation {
namespace {

struct BuiltinLabel {
  LabelKind kind;
  const char* label;
  const char* description;
};
// The same rows as the INSERT of core/session/session_schema.cpp (format 2).
constexpr std::array<BuiltinLabel, 7> kBuiltins = {{
    {LabelKind::step, "valid", "the step is usable (overrides the recorder's verdict)"},
    {LabelKind::step, "invalid", "the step is skipped by recognition"},
    {LabelKind::step, "slip", "the object slipped during the step"},
    {LabelKind::step, "poor_contact", "weak or partial contact"},
    {LabelKind::image, "edge", "the Tactile Image shows an edge"},
    {LabelKind::image, "no_edge", "the Tactile Image shows no edge"},
    {LabelKind::image, "saturated", "sensels past the peak of the signal curve"},
}};

bool is_builtin(LabelKind kind, const std::string& label) {
  for (const BuiltinLabel& b : kBuiltins)
    if (b.kind == kind && label == b.label) return true;
  return false;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string step_row(int step) { return "step " + std::to_string(step); }

template <class Map, class ToValue>
void diff_map(const Map& from, const Map& to, Table table, ToValue key_of, Edit& edit, const Annotations& af,
              const Annotations& at) {
  std::set<typename Map::key_type> keys;
  for (const auto& [k, v] : from) keys.insert(k);
  for (const auto& [k, v] : to) keys.insert(k);
  for (const auto& k : keys) {
    Key key = key_of(k);
    key.table = table;
    std::optional<Value> before = value_of(af, key), after = value_of(at, key);
    if (before != after) edit.changes.push_back({key, before, after});
  }
}

}  // namespace

const char* to_string(LabelKind kind) { return kind == LabelKind::step ? "step" : "image"; }

Annotations default_annotations() {
  Annotations a;
  for (const BuiltinLabel& b : kBuiltins) a.labels[{b.kind, b.label}] = {b.description, true};
  return a;
}

const char* table_name(Table table) {
  switch (table) {
    case Table::label:
      return "annotation_labels";
    case Table::ground_truth_object:
      return "annotation_ground_truth_object";
    case Table::ground_truth_pose:
      return "annotation_ground_truth_poses";
    case Table::step_label:
      return "annotation_step_labels";
    case Table::image_label:
      return "annotation_image_labels";
    case Table::sensel_mask:
      return "annotation_sensel_masks";
    case Table::note:
      return "annotation_notes";
    case Table::bookmark:
      return "annotation_bookmarks";
  }
  return "annotation_?";
}

bool Value::operator==(const Value& other) const {
  return text == other.text && sensels == other.sensels && pose.matrix() == other.pose.matrix();
}

std::optional<Value> value_of(const Annotations& a, const Key& key) {
  Value v;
  switch (key.table) {
    case Table::label: {
      auto it = a.labels.find({key.kind, key.label});
      if (it == a.labels.end()) return std::nullopt;
      v.text = it->second.description;
      return v;
    }
    case Table::ground_truth_object:
      if (!a.ground_truth_object) return std::nullopt;
      v.text = *a.ground_truth_object;
      return v;
    case Table::ground_truth_pose: {
      auto it = a.ground_truth_poses.find(key.step);
      if (it == a.ground_truth_poses.end()) return std::nullopt;
      v.pose = it->second;
      return v;
    }
    case Table::step_label: {
      auto it = a.step_labels.find(key.step);
      if (it == a.step_labels.end()) return std::nullopt;
      v.text = it->second;
      return v;
    }
    case Table::image_label: {
      auto it = a.image_labels.find({key.step, key.sensor});
      if (it == a.image_labels.end()) return std::nullopt;
      v.text = it->second;
      return v;
    }
    case Table::sensel_mask: {
      auto it = a.sensel_masks.find(key.sensor);
      if (it == a.sensel_masks.end()) return std::nullopt;
      v.sensels = it->second;
      return v;
    }
    case Table::note: {
      auto it = a.notes.find(key.step);
      if (it == a.notes.end()) return std::nullopt;
      v.text = it->second;
      return v;
    }
    case Table::bookmark: {
      auto it = a.bookmarks.find(key.step);
      if (it == a.bookmarks.end()) return std::nullopt;
      v.text = it->second;
      return v;
    }
  }
  return std::nullopt;
}

void set_value(Annotations& a, const Key& key, const std::optional<Value>& value) {
  const auto put = [&](auto& map, const auto& k, const auto& v) {
    if (value)
      map[k] = v;
    else
      map.erase(k);
  };
  switch (key.table) {
    case Table::label:
      put(a.labels, std::pair{key.kind, key.label},
          LabelDefinition{value ? value->text : "", is_builtin(key.kind, key.label)});
      return;
    case Table::ground_truth_object:
      if (value)
        a.ground_truth_object = value->text;
      else
        a.ground_truth_object.reset();
      return;
    case Table::ground_truth_pose:
      put(a.ground_truth_poses, key.step, value ? value->pose : geometry::Pose::Identity());
      return;
    case Table::step_label:
      put(a.step_labels, key.step, value ? value->text : "");
      return;
    case Table::image_label:
      put(a.image_labels, std::pair{key.step, key.sensor}, value ? value->text : "");
      return;
    case Table::sensel_mask:
      put(a.sensel_masks, key.sensor, value ? value->sensels : std::vector<int>{});
      return;
    case Table::note:
      put(a.notes, key.step, value ? value->text : "");
      return;
    case Table::bookmark:
      put(a.bookmarks, key.step, value ? value->text : "");
      return;
  }
}

void apply_forward(Annotations& a, const Edit& edit) {
  for (const Change& c : edit.changes) set_value(a, c.key, c.after);
}

void apply_backward(Annotations& a, const Edit& edit) {
  for (auto it = edit.changes.rbegin(); it != edit.changes.rend(); ++it) set_value(a, it->key, it->before);
}

Edit inverse(const Edit& edit) {
  Edit inv{"undo " + edit.description, {}};
  for (auto it = edit.changes.rbegin(); it != edit.changes.rend(); ++it)
    inv.changes.push_back({it->key, it->after, it->before});
  return inv;
}

Edit diff(const Annotations& from, const Annotations& to, const std::string& description) {
  Edit e{description, {}};
  diff_map(
      from.labels, to.labels, Table::label,
      [](const std::pair<LabelKind, std::string>& k) {
        Key key;
        key.kind = k.first;
        key.label = k.second;
        return key;
      },
      e, from, to);
  Key object_key;
  object_key.table = Table::ground_truth_object;
  if (value_of(from, object_key) != value_of(to, object_key))
    e.changes.push_back({object_key, value_of(from, object_key), value_of(to, object_key)});
  const auto by_step = [](int step) {
    Key key;
    key.step = step;
    return key;
  };
  diff_map(from.ground_truth_poses, to.ground_truth_poses, Table::ground_truth_pose, by_step, e, from, to);
  diff_map(from.step_labels, to.step_labels, Table::step_label, by_step, e, from, to);
  diff_map(
      from.image_labels, to.image_labels, Table::image_label,
      [](const std::pair<int, int>& k) {
        Key key;
        key.step = k.first;
        key.sensor = k.second;
        return key;
      },
      e, from, to);
  diff_map(
      from.sensel_masks, to.sensel_masks, Table::sensel_mask,
      [](int sensor) {
        Key key;
        key.sensor = sensor;
        return key;
      },
      e, from, to);
  diff_map(from.notes, to.notes, Table::note, by_step, e, from, to);
  diff_map(from.bookmarks, to.bookmarks, Table::bookmark, by_step, e, from, to);
  return e;
}

std::string check_label_name(const std::string& label) {
  if (label.empty() || label.size() > kMaxLabelChars)
    return "expected 1 to " + std::to_string(kMaxLabelChars) + " characters, got " +
           std::to_string(label.size());
  for (char c : label) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return quoted(label) + ": expected letters, digits, '_', '-' or '.'";
  }
  return {};
}

std::optional<Problem> check_annotations(const Annotations& a, const SessionShape& shape) {
  const auto in_range = [&](int step) { return step >= 0 && step < shape.steps; };
  const std::string steps_text = "the session has steps 0 to " + std::to_string(shape.steps - 1);
  // "TABLE, ROW: FIELD: what"
  const auto fail = [](const Key& key, const std::string& row, const std::string& field,
                       const std::string& what) {
    return Problem{key, field, row + ": " + field + ": " + what};
  };
  const auto key_of = [](Table table, int step, int sensor) {
    Key k;
    k.table = table;
    k.step = step;
    k.sensor = sensor;
    return k;
  };
  for (const BuiltinLabel& b : kBuiltins)
    if (!a.labels.count({b.kind, b.label})) {
      Key k;
      k.table = Table::label;
      k.kind = b.kind;
      k.label = b.label;
      return fail(
          k, "annotation_labels", "label",
          std::string("built-in ") + to_string(b.kind) + " label \"" + b.label + "\" cannot be removed");
    }
  for (const auto& [key, def] : a.labels) {
    Key k;
    k.table = Table::label;
    k.kind = key.first;
    k.label = key.second;
    const std::string row =
        std::string("annotation_labels, ") + to_string(key.first) + " label " + quoted(key.second);
    if (std::string p = check_label_name(key.second); !p.empty()) return fail(k, row, "label", p);
    if (def.description.size() > kMaxNoteBytes)
      return fail(k, row, "description", "longer than " + std::to_string(kMaxNoteBytes) + " bytes");
    if (auto at = invalid_utf8_at(def.description))
      return fail(k, row, "description", "not valid UTF-8 (byte " + std::to_string(*at) + ")");
  }
  const auto has_label = [&](LabelKind kind, const std::string& label) {
    return a.labels.count({kind, label}) > 0;
  };

  const Key object_key = key_of(Table::ground_truth_object, 0, 0);
  if (a.ground_truth_object) {
    const std::string& o = *a.ground_truth_object;
    if (o.empty() || o.size() > kMaxNameBytes)
      return fail(object_key, "annotation_ground_truth_object", "object",
                  "expected 1 to " + std::to_string(kMaxNameBytes) + " bytes");
    if (auto at = invalid_utf8_at(o))
      return fail(object_key, "annotation_ground_truth_object", "object",
                  "not valid UTF-8 (byte " + std::to_string(*at) + ")");
  } else if (!a.ground_truth_poses.empty()) {
    return fail(object_key, "annotation_ground_truth_object", "object",
                "missing: poses are annotated, so the object must be too");
  }
  for (const auto& [step, pose] : a.ground_truth_poses) {
    const Key k = key_of(Table::ground_truth_pose, step, 0);
    const std::string row = "annotation_ground_truth_poses, " + step_row(step);
    if (!in_range(step)) return fail(k, row, "step", steps_text);
    if (!geometry::is_valid_rigid(pose.matrix()))
      return fail(k, row, "T_world_object", "not a rigid transform (orthonormal rotation, last row 0 0 0 1)");
  }
  for (const auto& [step, label] : a.step_labels) {
    const Key k = key_of(Table::step_label, step, 0);
    const std::string row = "annotation_step_labels, " + step_row(step);
    if (!in_range(step)) return fail(k, row, "step", steps_text);
    if (!has_label(LabelKind::step, label))
      return fail(k, row, "label",
                  quoted(label) + " is not a step label of this session (add it to the label set first)");
  }
  for (const auto& [key, label] : a.image_labels) {
    const auto [step, sensor] = key;
    const Key k = key_of(Table::image_label, step, sensor);
    const std::string row =
        "annotation_image_labels, " + step_row(step) + ", sensor " + std::to_string(sensor);
    if (!in_range(step)) return fail(k, row, "step", steps_text);
    if (!shape.sensels.count(sensor)) return fail(k, row, "sensor_id", "no such sensor");
    const auto& ids = shape.image_sensors.at(static_cast<std::size_t>(step));
    if (std::find(ids.begin(), ids.end(), sensor) == ids.end())
      return fail(k, row, "sensor_id", "the step has no Tactile Image of this sensor");
    if (!has_label(LabelKind::image, label))
      return fail(k, row, "label",
                  quoted(label) + " is not an image label of this session (add it to the label set first)");
  }
  for (const auto& [sensor, sensels] : a.sensel_masks) {
    const Key k = key_of(Table::sensel_mask, 0, sensor);
    const std::string row = "annotation_sensel_masks, sensor " + std::to_string(sensor);
    auto it = shape.sensels.find(sensor);
    if (it == shape.sensels.end()) return fail(k, row, "sensor_id", "no such sensor");
    if (sensels.empty()) return fail(k, row, "masked", "empty (remove the mask instead)");
    for (std::size_t i = 0; i < sensels.size(); ++i) {
      if (sensels[i] < 0 || sensels[i] >= it->second)
        return fail(
            k, row, "masked",
            "sensel " + std::to_string(sensels[i]) + " outside 0 ... " + std::to_string(it->second - 1));
      if (i > 0 && sensels[i] <= sensels[i - 1])
        return fail(k, row, "masked", "sensels must be sorted and unique");
    }
  }
  for (const auto& [step, text] : a.notes) {
    const Key k = key_of(Table::note, step, 0);
    const std::string row =
        step == -1 ? std::string("annotation_notes, session") : "annotation_notes, " + step_row(step);
    if (step != -1 && !in_range(step)) return fail(k, row, "step", "-1 (the session) or " + steps_text);
    if (text.empty() || text.size() > kMaxNoteBytes)
      return fail(k, row, "text", "expected 1 to " + std::to_string(kMaxNoteBytes) + " bytes");
    if (auto at = invalid_utf8_at(text))
      return fail(k, row, "text", "not valid UTF-8 (byte " + std::to_string(*at) + ")");
  }
  for (const auto& [step, name] : a.bookmarks) {
    const Key k = key_of(Table::bookmark, step, 0);
    const std::string row = "annotation_bookmarks, " + step_row(step);
    if (!in_range(step)) return fail(k, row, "step", steps_text);
    if (name.empty() || name.size() > kMaxNameBytes)
      return fail(k, row, "name", "expected 1 to " + std::to_string(kMaxNameBytes) + " bytes");
    if (auto at = invalid_utf8_at(name))
      return fail(k, row, "name", "not valid UTF-8 (byte " + std::to_string(*at) + ")");
  }
  return std::nullopt;
}

namespace {
Change change(Table table, std::optional<Value> after) {
  Change c;
  c.key.table = table;
  c.after = std::move(after);
  return c;
}
std::optional<Value> text_value(const std::optional<std::string>& text) {
  if (!text) return std::nullopt;
  Value v;
  v.text = *text;
  return v;
}
}  // namespace

Edit set_step_label(int step, const std::optional<std::string>& label) {
  Change c = change(Table::step_label, text_value(label));
  c.key.step = step;
  return {label ? "label step " + std::to_string(step) + " " + *label
                : "clear label of step " + std::to_string(step),
          {c}};
}

Edit set_image_label(int step, int sensor_id, const std::optional<std::string>& label) {
  Change c = change(Table::image_label, text_value(label));
  c.key.step = step;
  c.key.sensor = sensor_id;
  const std::string what = "image of step " + std::to_string(step) + ", sensor " + std::to_string(sensor_id);
  return {label ? "label " + what + " " + *label : "clear label of " + what, {c}};
}

Edit set_ground_truth(const std::optional<std::string>& object, int step,
                      const geometry::Pose& T_world_object, bool propagate, int steps) {
  Edit e{"set ground truth of step " + std::to_string(step) + (propagate ? " and later steps" : ""), {}};
  if (object) e.changes.push_back(change(Table::ground_truth_object, text_value(object)));
  const int last = propagate ? std::max(step, steps - 1) : step;
  for (int k = step; k <= last; ++k) {
    Value v;
    v.pose = T_world_object;
    Change c = change(Table::ground_truth_pose, v);
    c.key.step = k;
    e.changes.push_back(c);
  }
  return e;
}

Edit set_ground_truth_object(const std::optional<std::string>& object) {
  return {object ? "set ground-truth object " + *object : std::string("remove the ground-truth object"),
          {change(Table::ground_truth_object, text_value(object))}};
}

Edit clear_ground_truth_pose(int step) {
  Change c = change(Table::ground_truth_pose, std::nullopt);
  c.key.step = step;
  return {"remove the ground-truth pose of step " + std::to_string(step), {c}};
}

Edit accept_hypothesis(int step, int rank, const std::string& object, const geometry::Pose& T_world_object,
                       bool propagate, int steps) {
  Edit e = set_ground_truth(object, step, T_world_object, propagate, steps);
  e.description = "accept hypothesis " + std::to_string(rank) + " of step " + std::to_string(step) +
                  " as ground truth" + (propagate ? " (and later steps)" : "");
  return e;
}

Edit set_sensel_mask(int sensor_id, std::vector<int> sensels) {
  std::sort(sensels.begin(), sensels.end());
  sensels.erase(std::unique(sensels.begin(), sensels.end()), sensels.end());
  std::optional<Value> v;
  if (!sensels.empty()) {
    v = Value{};
    v->sensels = std::move(sensels);
  }
  Change c = change(Table::sensel_mask, v);
  c.key.sensor = sensor_id;
  return {(v ? "mask " + std::to_string(v->sensels.size()) + " sensels of sensor " : "unmask sensor ") +
              std::to_string(sensor_id),
          {c}};
}

Edit set_note(int step, const std::optional<std::string>& text) {
  Change c = change(Table::note, text_value(text));
  c.key.step = step;
  const std::string what = step < 0 ? std::string("session note") : "note of step " + std::to_string(step);
  return {(text ? "set " : "remove ") + what, {c}};
}

Edit set_bookmark(int step, const std::optional<std::string>& name) {
  Change c = change(Table::bookmark, text_value(name));
  c.key.step = step;
  return {(name ? "bookmark step " : "remove bookmark of step ") + std::to_string(step), {c}};
}

Edit define_label(LabelKind kind, const std::string& label, const std::string& description) {
  Change c = change(Table::label, text_value(description));
  c.key.kind = kind;
  c.key.label = label;
  return {std::string("define ") + to_string(kind) + " label " + label, {c}};
}

Edit remove_label(LabelKind kind, const std::string& label) {
  Change c = change(Table::label, std::nullopt);
  c.key.kind = kind;
  c.key.label = label;
  return {std::string("remove ") + to_string(kind) + " label " + label, {c}};
}

}  // namespace haptoscope::annotation
