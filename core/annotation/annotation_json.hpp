#pragma once
// Annotations as JSON (sessions/FORMAT.md "Annotation JSON", format "haptoscope.annotations.v1"), for
// `haptoscope annotate --export/--import` and other tools; and the JSON of an Edit kept in the
// session's annotation history (the undo stack).

#include <map>
#include <string>

#include "core/annotation/annotation_edit.hpp"
#include "core/common/result.hpp"

namespace haptoscope::annotation {

inline constexpr const char* kAnnotationJsonFormat = "haptoscope.annotations.v1";

// Every annotation, the whole label set included (built-in labels are marked "builtin": true).
[[nodiscard]] std::string annotations_to_json(const Annotations& a);

// Parsed JSON: the annotations it lists, and for every row the JSON path it came from (for messages).
struct ParsedAnnotations {
  Annotations annotations;           // only what the file lists (no built-in labels unless listed)
  std::map<Key, std::string> paths;  // row -> "annotations.step_labels[3]"
};

// Parses and checks types and members (unknown members are errors). Errors name the source, the
// line and column and the path: "labels.json:7:19: annotations.step_labels[1].step: expected an
// integer". Not checked against a session: see import_annotations.
[[nodiscard]] Result<ParsedAnnotations> parse_annotations_json(const std::string& text,
                                                               const std::string& source);

// What importing does: `current` with every row of `imported` set (merge) or only the imported rows
// and the label set (replace: all other rows removed; built-in labels always stay). The result is
// checked against `shape`; a problem is reported at the JSON line and path of the imported row, e.g.
// "labels.json:9:16: annotations.step_labels[3].label: \"foo\" is not a step label of this session".
[[nodiscard]] Result<Annotations> import_annotations(const Annotations& current, const std::string& text,
                                                     const std::string& source, const SessionShape& shape,
                                                     bool replace);

// Byte offset (0-based) -> "LINE:COLUMN" (1-based) of `text`.
[[nodiscard]] std::string line_column(const std::string& text, std::size_t offset);
// The byte offset of the value at `path` ("annotations.step_labels[3].label"); when it is missing,
// of its nearest existing parent; 0 for the root.
[[nodiscard]] std::size_t locate_json_path(const std::string& text, const std::string& path);

// The history encoding of an edit (before and after of every row) and back. Errors name the member.
[[nodiscard]] std::string edit_to_json(const Edit& edit);
[[nodiscard]] Result<Edit> edit_from_json(const std::string& text);

}  // namespace haptoscope::annotation
