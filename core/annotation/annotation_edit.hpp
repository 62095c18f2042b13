#pragma once
// Annotation edits as data: an Edit is a list of row changes (key, value before, value after), so
// its inverse is the same list with before and after swapped. Every edit the viewer or the CLI makes
// (label a step, move the ground truth, import a file, ...) is one Edit, applied by AnnotationStore
// in one transaction and undone as one unit.

#include <compare>
#include <optional>
#include <string>
#include <vector>

#include "core/annotation/annotation_types.hpp"

namespace haptoscope::annotation {

enum class Table {
  label,
  ground_truth_object,
  ground_truth_pose,
  step_label,
  image_label,
  sensel_mask,
  note,
  bookmark
};
[[nodiscard]] const char* table_name(Table table);  // SQL table, e.g. "annotation_step_labels"

// Which row a change touches; the members that matter depend on the table.
struct Key {
  Table table = Table::step_label;
  int step = 0;    // ground_truth_pose, step_label, image_label, note (-1: the session), bookmark
  int sensor = 0;  // image_label, sensel_mask
  LabelKind kind = LabelKind::step;  // label
  std::string label;                 // label: the label's name
  auto operator<=>(const Key&) const = default;
};

// The content of one row.
struct Value {
  std::string text;  // step/image label, object name, note, bookmark name, label description
  geometry::Pose pose = geometry::Pose::Identity();  // ground_truth_pose
  std::vector<int> sensels;                          // sensel_mask: sorted, unique
  bool operator==(const Value& other) const;
};

struct Change {
  Key key;
  std::optional<Value> before;  // nullopt: the row did not exist (filled in by AnnotationStore::apply)
  std::optional<Value> after;   // nullopt: the row is removed
};

struct Edit {
  std::string description;  // for the undo menu, e.g. "label step 3 invalid"
  std::vector<Change> changes;
};

[[nodiscard]] std::optional<Value> value_of(const Annotations& a, const Key& key);
void set_value(Annotations& a, const Key& key, const std::optional<Value>& value);
// Applies the `after` (forward) or `before` (backward) side of every change, in order / reverse order.
void apply_forward(Annotations& a, const Edit& edit);
void apply_backward(Annotations& a, const Edit& edit);
// The same edit undoing it: before and after swapped, changes in reverse order.
[[nodiscard]] Edit inverse(const Edit& edit);

// Everything that differs between `from` and `to`, as one edit (before = from, after = to).
[[nodiscard]] Edit diff(const Annotations& from, const Annotations& to, const std::string& description);

// What is wrong with an annotation state: the row (key), the field (column / JSON member name) and
// the message "TABLE, ROW: FIELD: what", e.g. "annotation_step_labels, step 3: label: \"foo\" is not
// a step label of this session (add it to the label set first)".
struct Problem {
  Key key;
  std::string field;
  std::string message;
};

// Checks a whole annotation state against the session: steps and sensors exist, the step has an
// image of the sensor, mask indices in range, labels in the label set, built-in labels present,
// names and texts within the bounds, rigid poses, a ground-truth object with poses.
[[nodiscard]] std::optional<Problem> check_annotations(const Annotations& a, const SessionShape& shape);
// A label name's characters and length ("" when fine).
[[nodiscard]] std::string check_label_name(const std::string& label);

// ---- Builders (before left empty: the store fills it from its current state) ----------------------
// `label` nullopt removes the row.
[[nodiscard]] Edit set_step_label(int step, const std::optional<std::string>& label);
[[nodiscard]] Edit set_image_label(int step, int sensor_id, const std::optional<std::string>& label);
// Sets the object (when given) and the pose of `step`; with propagate also of every later step up to
// steps - 1 (a static object).
[[nodiscard]] Edit set_ground_truth(const std::optional<std::string>& object, int step,
                                    const geometry::Pose& T_world_object, bool propagate, int steps);
// The ground-truth object alone (nullopt removes it: only allowed when no pose is annotated).
[[nodiscard]] Edit set_ground_truth_object(const std::optional<std::string>& object);
// Removes the annotated pose of `step` (the recorded one applies again).
[[nodiscard]] Edit clear_ground_truth_pose(int step);
// "Accept hypothesis k as ground truth": its object and pose become the ground truth of `step`.
[[nodiscard]] Edit accept_hypothesis(int step, int rank, const std::string& object,
                                     const geometry::Pose& T_world_object, bool propagate, int steps);
// Empty `sensels` removes the mask.
[[nodiscard]] Edit set_sensel_mask(int sensor_id, std::vector<int> sensels);
[[nodiscard]] Edit set_note(int step, const std::optional<std::string>& text);  // step -1: session
[[nodiscard]] Edit set_bookmark(int step, const std::optional<std::string>& name);
[[nodiscard]] Edit define_label(LabelKind kind, const std::string& label, const std::string& description);
[[nodiscard]] Edit remove_label(LabelKind kind, const std::string& label);

}  // namespace haptoscope::annotation
