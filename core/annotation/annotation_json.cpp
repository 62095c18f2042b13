#include "core/annotation/annotation_json.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace haptoscope::annotation {
namespace {

using nlohmann::json;

// A member at a path is wrong: thrown inside this file only, turned into an Error at the boundary.
struct JsonProblem : std::runtime_error {
  JsonProblem(std::string p, const std::string& what) : std::runtime_error(what), path(std::move(p)) {}
  std::string path;
};

const json& member(const json& object, const char* name, const std::string& path) {
  auto it = object.find(name);
  if (it == object.end()) throw JsonProblem(path, std::string("missing member \"") + name + "\"");
  return *it;
}

void only_members(const json& object, std::initializer_list<const char*> allowed, const std::string& path) {
  if (!object.is_object()) throw JsonProblem(path, "expected an object");
  for (auto it = object.begin(); it != object.end(); ++it) {
    const bool known =
        std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return it.key() == a; });
    if (!known) throw JsonProblem(path + "." + it.key(), "unknown member");
  }
}

int integer(const json& j, const std::string& path, long long lo, long long hi) {
  if (!j.is_number_integer()) throw JsonProblem(path, "expected an integer");
  const long long v = j.get<long long>();
  if (v < lo || v > hi)
    throw JsonProblem(
        path, "expected " + std::to_string(lo) + " ... " + std::to_string(hi) + ", got " + std::to_string(v));
  return static_cast<int>(v);
}

std::string text(const json& j, const std::string& path) {
  if (!j.is_string()) throw JsonProblem(path, "expected a string");
  return j.get<std::string>();
}

const json& array(const json& j, const std::string& path) {
  if (!j.is_array()) throw JsonProblem(path, "expected an array");
  return j;
}

geometry::Pose pose(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 16)
    throw JsonProblem(path, "expected 16 numbers (row-major 4 x 4 matrix)");
  std::array<double, 16> m{};
  for (std::size_t i = 0; i < 16; ++i) {
    if (!j[i].is_number()) throw JsonProblem(path + "[" + std::to_string(i) + "]", "expected a number");
    m[i] = j[i].get<double>();
  }
  const geometry::Pose T = geometry::from_row_major(m);
  Eigen::Matrix4d full;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) full(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
  if (!geometry::is_valid_rigid(full))
    throw JsonProblem(path, "not a rigid transform (orthonormal rotation, last row 0 0 0 1)");
  return T;
}

json pose_json(const geometry::Pose& T) {
  json a = json::array();
  for (double v : geometry::to_row_major(T)) a.push_back(v);
  return a;
}

LabelKind label_kind(const json& j, const std::string& path) {
  const std::string k = text(j, path);
  if (k == "step") return LabelKind::step;
  if (k == "image") return LabelKind::image;
  throw JsonProblem(path, "expected \"step\" or \"image\", got \"" + k + "\"");
}

constexpr int kMaxStep = 100000;

ParsedAnnotations parse_root(const json& root) {
  ParsedAnnotations out;
  Annotations& a = out.annotations;
  const std::string base = "annotations";
  only_members(root,
               {"format", "labels", "ground_truth", "step_labels", "image_labels", "sensel_masks", "notes",
                "bookmarks"},
               base);
  const std::string format = text(member(root, "format", base), base + ".format");
  if (format != kAnnotationJsonFormat)
    throw JsonProblem(base + ".format",
                      "expected \"" + std::string(kAnnotationJsonFormat) + "\", got \"" + format + "\"");
  const auto each = [&](const char* section, auto fn) {
    auto it = root.find(section);
    if (it == root.end()) return;
    const std::string sp = base + "." + section;
    const json& arr = array(*it, sp);
    for (std::size_t i = 0; i < arr.size(); ++i) fn(arr[i], sp + "[" + std::to_string(i) + "]");
  };
  const auto record = [&](Key key, const std::string& path) {
    if (!out.paths.emplace(key, path).second) throw JsonProblem(path, "duplicate of " + out.paths[key]);
  };
  each("labels", [&](const json& j, const std::string& p) {
    only_members(j, {"kind", "label", "description", "builtin"}, p);
    Key k;
    k.table = Table::label;
    k.kind = label_kind(member(j, "kind", p), p + ".kind");
    k.label = text(member(j, "label", p), p + ".label");
    if (std::string bad = check_label_name(k.label); !bad.empty()) throw JsonProblem(p + ".label", bad);
    std::string description;
    if (j.contains("description")) description = text(j["description"], p + ".description");
    if (j.contains("builtin") && !j["builtin"].is_boolean())
      throw JsonProblem(p + ".builtin", "expected true or false");
    record(k, p);
    Value v;
    v.text = description;
    set_value(a, k, v);
  });
  if (auto it = root.find("ground_truth"); it != root.end()) {
    const std::string p = base + ".ground_truth";
    only_members(*it, {"object", "poses"}, p);
    if (it->contains("object") && !(*it)["object"].is_null()) {
      a.ground_truth_object = text((*it)["object"], p + ".object");
      Key k;
      k.table = Table::ground_truth_object;
      out.paths[k] = p;
    }
    if (it->contains("poses")) {
      const json& poses = array((*it)["poses"], p + ".poses");
      for (std::size_t i = 0; i < poses.size(); ++i) {
        const std::string pp = p + ".poses[" + std::to_string(i) + "]";
        only_members(poses[i], {"step", "T_world_object"}, pp);
        Key k;
        k.table = Table::ground_truth_pose;
        k.step = integer(member(poses[i], "step", pp), pp + ".step", 0, kMaxStep);
        record(k, pp);
        a.ground_truth_poses[k.step] = pose(member(poses[i], "T_world_object", pp), pp + ".T_world_object");
      }
    }
  }
  each("step_labels", [&](const json& j, const std::string& p) {
    only_members(j, {"step", "label"}, p);
    Key k;
    k.table = Table::step_label;
    k.step = integer(member(j, "step", p), p + ".step", 0, kMaxStep);
    record(k, p);
    a.step_labels[k.step] = text(member(j, "label", p), p + ".label");
  });
  each("image_labels", [&](const json& j, const std::string& p) {
    only_members(j, {"step", "sensor_id", "label"}, p);
    Key k;
    k.table = Table::image_label;
    k.step = integer(member(j, "step", p), p + ".step", 0, kMaxStep);
    k.sensor = integer(member(j, "sensor_id", p), p + ".sensor_id", 0, 1 << 30);
    record(k, p);
    a.image_labels[{k.step, k.sensor}] = text(member(j, "label", p), p + ".label");
  });
  each("sensel_masks", [&](const json& j, const std::string& p) {
    only_members(j, {"sensor_id", "masked"}, p);
    Key k;
    k.table = Table::sensel_mask;
    k.sensor = integer(member(j, "sensor_id", p), p + ".sensor_id", 0, 1 << 30);
    record(k, p);
    const json& m = array(member(j, "masked", p), p + ".masked");
    std::vector<int> sensels;
    for (std::size_t i = 0; i < m.size() && i <= 4096; ++i)
      sensels.push_back(integer(m[i], p + ".masked[" + std::to_string(i) + "]", 0, 4095));
    std::sort(sensels.begin(), sensels.end());
    sensels.erase(std::unique(sensels.begin(), sensels.end()), sensels.end());
    a.sensel_masks[k.sensor] = sensels;
  });
  each("notes", [&](const json& j, const std::string& p) {
    only_members(j, {"step", "text"}, p);
    Key k;
    k.table = Table::note;
    k.step = integer(member(j, "step", p), p + ".step", -1, kMaxStep);
    record(k, p);
    a.notes[k.step] = text(member(j, "text", p), p + ".text");
  });
  each("bookmarks", [&](const json& j, const std::string& p) {
    only_members(j, {"step", "name"}, p);
    Key k;
    k.table = Table::bookmark;
    k.step = integer(member(j, "step", p), p + ".step", 0, kMaxStep);
    record(k, p);
    a.bookmarks[k.step] = text(member(j, "name", p), p + ".name");
  });
  return out;
}

// A minimal scanner over already-valid JSON that finds where the value at a path starts.
class PathLocator {
 public:
  PathLocator(const std::string& text, const std::string& target) : s_(text), target_(target) {}
  std::optional<std::size_t> run() {
    value("annotations");
    return found_;
  }

 private:
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  std::string string_token() {
    std::string out;
    ++i_;  // opening quote
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\' && i_ + 1 < s_.size()) ++i_;  // the escaped character (names here are plain)
      out += s_[i_++];
    }
    ++i_;  // closing quote
    return out;
  }
  void value(const std::string& path) {
    ws();
    if (found_ || i_ >= s_.size()) return;
    if (path == target_) {
      found_ = i_;
      return;
    }
    const bool on_the_way = target_.compare(0, path.size(), path) == 0;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      for (;;) {
        ws();
        if (i_ >= s_.size() || s_[i_] == '}') break;
        const std::string key = string_token();
        ws();
        ++i_;  // ':'
        value(on_the_way ? path + "." + key : std::string("\x01"));
        if (found_) return;
        ws();
        if (i_ < s_.size() && s_[i_] == ',') ++i_;
      }
      ++i_;
    } else if (c == '[') {
      ++i_;
      for (int n = 0;; ++n) {
        ws();
        if (i_ >= s_.size() || s_[i_] == ']') break;
        value(on_the_way ? path + "[" + std::to_string(n) + "]" : std::string("\x01"));
        if (found_) return;
        ws();
        if (i_ < s_.size() && s_[i_] == ',') ++i_;
      }
      ++i_;
    } else if (c == '"') {
      string_token();
    } else {
      while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != ']' && s_[i_] != '}' && s_[i_] != ' ' &&
             s_[i_] != '\n' && s_[i_] != '\r' && s_[i_] != '\t')
        ++i_;
    }
  }

  const std::string& s_;
  std::string target_;
  std::size_t i_ = 0;
  std::optional<std::size_t> found_;
};

// Annotation JSON nests 4 deep (root, section, row, pose); a file nesting deeper than this is refused
// before parsing, so no recursion over the text (PathLocator, dump) can exhaust the stack.
constexpr int kMaxJsonDepth = 32;

// The byte offset of the first '[' or '{' (outside strings) that opens level kMaxJsonDepth + 1.
std::optional<std::size_t> too_deep(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

// The JSON member holding the rows of `table`.
std::string section_path(Table table) {
  switch (table) {
    case Table::label:
      return "annotations.labels";
    case Table::ground_truth_object:
      return "annotations.ground_truth.object";
    case Table::ground_truth_pose:
      return "annotations.ground_truth.poses";
    case Table::step_label:
      return "annotations.step_labels";
    case Table::image_label:
      return "annotations.image_labels";
    case Table::sensel_mask:
      return "annotations.sensel_masks";
    case Table::note:
      return "annotations.notes";
    case Table::bookmark:
      return "annotations.bookmarks";
  }
  return "annotations";
}

Error located(const std::string& text, const std::string& source, const std::string& path,
              const std::string& what) {
  return Error{source + ":" + line_column(text, locate_json_path(text, path)) + ": " + path + ": " + what};
}

// nlohmann's errors without a byte position quote the offending token ("number overflow parsing
// '1e999'"): its first occurrence in the text, or the start of the text when there is none.
std::size_t quoted_token_offset(const std::string& text, const std::string& what) {
  const std::size_t open = what.find('\'');
  const std::size_t close = open == std::string::npos ? open : what.find('\'', open + 1);
  if (close == std::string::npos || close == open + 1) return 0;
  const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
  return at == std::string::npos ? 0 : at;
}

}  // namespace

std::string line_column(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

std::size_t locate_json_path(const std::string& text, const std::string& path) {
  std::string p = path;
  for (;;) {
    if (auto at = PathLocator(text, p).run()) return *at;
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) return 0;
    p.resize(cut);
  }
}

std::string annotations_to_json(const Annotations& a) {
  json root = json::object();
  root["format"] = kAnnotationJsonFormat;
  json labels = json::array();
  for (const auto& [key, def] : a.labels)
    labels.push_back({{"kind", to_string(key.first)},
                      {"label", key.second},
                      {"description", def.description},
                      {"builtin", def.builtin}});
  root["labels"] = labels;
  json gt = json::object();
  gt["object"] = a.ground_truth_object ? json(*a.ground_truth_object) : json(nullptr);
  json poses = json::array();
  for (const auto& [step, T] : a.ground_truth_poses)
    poses.push_back({{"step", step}, {"T_world_object", pose_json(T)}});
  gt["poses"] = poses;
  root["ground_truth"] = gt;
  json steps = json::array();
  for (const auto& [step, label] : a.step_labels) steps.push_back({{"step", step}, {"label", label}});
  root["step_labels"] = steps;
  json images = json::array();
  for (const auto& [key, label] : a.image_labels)
    images.push_back({{"step", key.first}, {"sensor_id", key.second}, {"label", label}});
  root["image_labels"] = images;
  json masks = json::array();
  for (const auto& [sensor, sensels] : a.sensel_masks)
    masks.push_back({{"sensor_id", sensor}, {"masked", sensels}});
  root["sensel_masks"] = masks;
  json notes = json::array();
  for (const auto& [step, t] : a.notes) notes.push_back({{"step", step}, {"text", t}});
  root["notes"] = notes;
  json bookmarks = json::array();
  for (const auto& [step, name] : a.bookmarks) bookmarks.push_back({{"step", step}, {"name", name}});
  root["bookmarks"] = bookmarks;
  return root.dump(2) + "\n";
}

Result<ParsedAnnotations> parse_annotations_json(const std::string& text, const std::string& source) {
  if (auto at = too_deep(text))
    return Error{source + ":" + line_column(text, *at) + ": nested more than " +
                 std::to_string(kMaxJsonDepth) + " levels deep (annotation JSON nests 4)"};
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based count of bytes read when the error was found.
    const std::size_t at = e.byte > 0 ? static_cast<std::size_t>(e.byte - 1) : 0;
    std::string what = e.what();
    if (auto p = what.find("parse error"); p != std::string::npos) what = what.substr(p);
    return Error{source + ":" + line_column(text, at) + ": not valid JSON (" + what + ")"};
  } catch (const json::exception& e) {  // e.g. out_of_range.406: a number too large for a double
    const std::string what = e.what();
    return Error{source + ":" + line_column(text, quoted_token_offset(text, what)) + ": not valid JSON (" +
                 what + ")"};
  }
  try {
    return parse_root(root);
  } catch (const JsonProblem& p) {
    return located(text, source, p.path, p.what());
  } catch (const json::exception& e) {
    const std::string what = e.what();
    return Error{source + ":" + line_column(text, quoted_token_offset(text, what)) + ": " + what};
  }
}

Result<Annotations> import_annotations(const Annotations& current, const std::string& text,
                                       const std::string& source, const SessionShape& shape, bool replace) {
  Result<ParsedAnnotations> parsed = parse_annotations_json(text, source);
  if (!parsed) return parsed.error();
  const Annotations& in = parsed->annotations;
  Annotations out = replace ? default_annotations() : current;
  if (replace)  // keep the current label set: rows being removed may still name its labels
    for (const auto& [key, def] : current.labels) out.labels[key] = def;
  for (const auto& [key, def] : in.labels) {
    Key k;
    k.table = Table::label;
    k.kind = key.first;
    k.label = key.second;
    Value v;
    v.text = def.description;
    // A built-in label listed without a description keeps its own.
    if (!(def.description.empty() && out.labels.count(key))) set_value(out, k, v);
  }
  if (in.ground_truth_object) out.ground_truth_object = in.ground_truth_object;
  for (const auto& [s, T] : in.ground_truth_poses) out.ground_truth_poses[s] = T;
  for (const auto& [s, l] : in.step_labels) out.step_labels[s] = l;
  for (const auto& [k, l] : in.image_labels) out.image_labels[k] = l;
  for (const auto& [k, m] : in.sensel_masks) {
    if (m.empty())
      out.sensel_masks.erase(k);
    else
      out.sensel_masks[k] = m;
  }
  for (const auto& [s, t] : in.notes) out.notes[s] = t;
  for (const auto& [s, n] : in.bookmarks) out.bookmarks[s] = n;
  if (std::optional<Problem> p = check_annotations(out, shape)) {
    // Keep the "what" part after "TABLE, ROW: FIELD: ".
    const std::string prefix = ": " + p->field + ": ";
    const std::size_t cut = p->message.find(prefix);
    const std::string what = cut == std::string::npos ? p->message : p->message.substr(cut + prefix.size());
    auto it = parsed->paths.find(p->key);
    if (it != parsed->paths.end()) {
      const std::string path = p->key.table == Table::ground_truth_object ? it->second + "." + p->field
                                                                          : it->second + "." + p->field;
      return located(text, source, path, what);
    }
    // A row the file does not list (e.g. poses imported without an object): the member of its table
    // (or the nearest one the file has).
    return located(text, source, section_path(p->key.table), what);
  }
  return out;
}

namespace {

json value_json(const std::optional<Value>& v) {
  if (!v) return nullptr;
  return {{"text", v->text}, {"pose", pose_json(v->pose)}, {"sensels", v->sensels}};
}

Table table_from(const std::string& name, const std::string& path) {
  for (Table t : {Table::label, Table::ground_truth_object, Table::ground_truth_pose, Table::step_label,
                  Table::image_label, Table::sensel_mask, Table::note, Table::bookmark})
    if (name == table_name(t)) return t;
  throw JsonProblem(path, "unknown table \"" + name + "\"");
}

std::optional<Value> value_from(const json& j, const std::string& path) {
  if (j.is_null()) return std::nullopt;
  only_members(j, {"text", "pose", "sensels"}, path);
  Value v;
  v.text = text(member(j, "text", path), path + ".text");
  v.pose = pose(member(j, "pose", path), path + ".pose");
  const json& s = array(member(j, "sensels", path), path + ".sensels");
  for (std::size_t i = 0; i < s.size() && i <= 4096; ++i)
    v.sensels.push_back(integer(s[i], path + ".sensels[" + std::to_string(i) + "]", 0, 4095));
  return v;
}

}  // namespace

std::string edit_to_json(const Edit& edit) {
  json changes = json::array();
  for (const Change& c : edit.changes)
    changes.push_back({{"table", table_name(c.key.table)},
                       {"step", c.key.step},
                       {"sensor_id", c.key.sensor},
                       {"kind", to_string(c.key.kind)},
                       {"label", c.key.label},
                       {"before", value_json(c.before)},
                       {"after", value_json(c.after)}});
  return json{{"description", edit.description}, {"changes", changes}}.dump();
}

Result<Edit> edit_from_json(const std::string& text_in) {
  if (too_deep(text_in)) return Error{"nested more than " + std::to_string(kMaxJsonDepth) + " levels deep"};
  try {
    const json root = json::parse(text_in);
    only_members(root, {"description", "changes"}, "edit");
    Edit e;
    e.description = text(member(root, "description", "edit"), "edit.description");
    const json& changes = array(member(root, "changes", "edit"), "edit.changes");
    for (std::size_t i = 0; i < changes.size(); ++i) {
      const std::string p = "changes[" + std::to_string(i) + "]";
      const json& c = changes[i];
      only_members(c, {"table", "step", "sensor_id", "kind", "label", "before", "after"}, p);
      Change ch;
      ch.key.table = table_from(text(member(c, "table", p), p + ".table"), p + ".table");
      ch.key.step = integer(member(c, "step", p), p + ".step", -1, kMaxStep);
      ch.key.sensor = integer(member(c, "sensor_id", p), p + ".sensor_id", 0, 1 << 30);
      ch.key.kind = label_kind(member(c, "kind", p), p + ".kind");
      ch.key.label = text(member(c, "label", p), p + ".label");
      ch.before = value_from(member(c, "before", p), p + ".before");
      ch.after = value_from(member(c, "after", p), p + ".after");
      e.changes.push_back(std::move(ch));
    }
    return e;
  } catch (const json::parse_error& e) {
    return Error{std::string("not valid JSON (") + e.what() + ")"};
  } catch (const JsonProblem& p) {
    return Error{p.path + ": " + p.what()};
  } catch (const json::exception& e) {
    return Error{e.what()};
  }
}

}  // namespace haptoscope::annotation
