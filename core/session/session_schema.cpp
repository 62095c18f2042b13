#include "core/session/session_schema.hpp"

#include <array>
#include <string>

namespace haptoscope::session::detail {
namespace {

// Format version 1: the measurement tables, results and the unused `annotations` placeholder.
// Changing anything here needs a new kFormatVersion and a FORMAT.md entry.
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE metadata(
  id INTEGER PRIMARY KEY CHECK (id = 1),
  created_utc TEXT NOT NULL,
  tool_version TEXT NOT NULL,
  seed INTEGER NOT NULL,
  preset TEXT NOT NULL,
  strategy TEXT NOT NULL,
  object TEXT NOT NULL,
  sensor_kind TEXT NOT NULL,
  movable INTEGER NOT NULL CHECK (movable IN (0, 1)),
  notes TEXT NOT NULL
) STRICT;
CREATE TABLE sensors(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  "rows" INTEGER NOT NULL,
  cols INTEGER NOT NULL,
  pitch_row REAL NOT NULL,
  pitch_col REAL NOT NULL,
  foam_thickness REAL NOT NULL,
  e_max REAL NOT NULL,
  sensel_xy BLOB NOT NULL,
  gain BLOB NOT NULL,
  curve_compression BLOB NOT NULL,
  curve_signal BLOB NOT NULL,
  finger INTEGER NOT NULL,
  link INTEGER NOT NULL,
  used_for_contact INTEGER NOT NULL CHECK (used_for_contact IN (0, 1))
) STRICT;
CREATE TABLE steps(
  step INTEGER PRIMARY KEY,
  valid INTEGER NOT NULL CHECK (valid IN (0, 1)),
  action TEXT NOT NULL,
  T_world_eef BLOB NOT NULL CHECK (length(T_world_eef) = 128)
) STRICT;
CREATE TABLE tactile_images(
  step INTEGER NOT NULL REFERENCES steps(step),
  slot INTEGER NOT NULL,
  sensor_id INTEGER NOT NULL REFERENCES sensors(id),
  signals BLOB NOT NULL,
  T_world_sensor BLOB NOT NULL CHECK (length(T_world_sensor) = 128),
  joint_angles BLOB NOT NULL,
  PRIMARY KEY (step, slot),
  UNIQUE (step, sensor_id)
) STRICT;
CREATE TABLE free_space(
  step INTEGER PRIMARY KEY REFERENCES steps(step),
  points BLOB NOT NULL,
  ray_origins BLOB NOT NULL,
  ray_ends BLOB NOT NULL
) STRICT;
CREATE TABLE ground_truth_object(
  id INTEGER PRIMARY KEY CHECK (id = 1),
  object TEXT NOT NULL,
  mesh_path TEXT NOT NULL
) STRICT;
CREATE TABLE ground_truth_poses(
  step INTEGER PRIMARY KEY REFERENCES steps(step),
  T_world_object BLOB NOT NULL CHECK (length(T_world_object) = 128),
  T_world_eef BLOB NOT NULL CHECK (length(T_world_eef) = 128)
) STRICT;
CREATE TABLE results(
  method TEXT NOT NULL,
  params_hash TEXT NOT NULL,
  params_json TEXT NOT NULL,
  step INTEGER NOT NULL,
  payload ANY,
  created_utc TEXT NOT NULL,
  PRIMARY KEY (method, params_hash, step)
) STRICT;
CREATE TABLE annotations(
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL,
  step INTEGER,
  sensor_id INTEGER,
  payload TEXT NOT NULL,
  created_utc TEXT NOT NULL
) STRICT;
CREATE TRIGGER metadata_append_only_u BEFORE UPDATE ON metadata BEGIN SELECT RAISE(ABORT, 'metadata is append-only'); END;
CREATE TRIGGER metadata_append_only_d BEFORE DELETE ON metadata BEGIN SELECT RAISE(ABORT, 'metadata is append-only'); END;
CREATE TRIGGER sensors_append_only_u BEFORE UPDATE ON sensors BEGIN SELECT RAISE(ABORT, 'sensors is append-only'); END;
CREATE TRIGGER sensors_append_only_d BEFORE DELETE ON sensors BEGIN SELECT RAISE(ABORT, 'sensors is append-only'); END;
CREATE TRIGGER steps_append_only_u BEFORE UPDATE ON steps BEGIN SELECT RAISE(ABORT, 'steps is append-only'); END;
CREATE TRIGGER steps_append_only_d BEFORE DELETE ON steps BEGIN SELECT RAISE(ABORT, 'steps is append-only'); END;
CREATE TRIGGER tactile_images_append_only_u BEFORE UPDATE ON tactile_images BEGIN SELECT RAISE(ABORT, 'tactile_images is append-only'); END;
CREATE TRIGGER tactile_images_append_only_d BEFORE DELETE ON tactile_images BEGIN SELECT RAISE(ABORT, 'tactile_images is append-only'); END;
CREATE TRIGGER free_space_append_only_u BEFORE UPDATE ON free_space BEGIN SELECT RAISE(ABORT, 'free_space is append-only'); END;
CREATE TRIGGER free_space_append_only_d BEFORE DELETE ON free_space BEGIN SELECT RAISE(ABORT, 'free_space is append-only'); END;
CREATE TRIGGER ground_truth_object_append_only_u BEFORE UPDATE ON ground_truth_object BEGIN SELECT RAISE(ABORT, 'ground_truth_object is append-only'); END;
CREATE TRIGGER ground_truth_object_append_only_d BEFORE DELETE ON ground_truth_object BEGIN SELECT RAISE(ABORT, 'ground_truth_object is append-only'); END;
CREATE TRIGGER ground_truth_poses_append_only_u BEFORE UPDATE ON ground_truth_poses BEGIN SELECT RAISE(ABORT, 'ground_truth_poses is append-only'); END;
CREATE TRIGGER ground_truth_poses_append_only_d BEFORE DELETE ON ground_truth_poses BEGIN SELECT RAISE(ABORT, 'ground_truth_poses is append-only'); END;
)sql";

// Format version 2 adds the annotation layer (FORMAT.md "Annotations"): user data, never part of
// the measurements. Created with new files, or on the first annotation write into a format 1 file
// (together with user_version = 2, in one transaction). Built-in labels are rows with builtin = 1.
constexpr const char* kAnnotationSchemaSql = R"sql(
CREATE TABLE annotation_labels(
  kind TEXT NOT NULL CHECK (kind IN ('step', 'image')),
  label TEXT NOT NULL,
  builtin INTEGER NOT NULL CHECK (builtin IN (0, 1)),
  description TEXT NOT NULL,
  PRIMARY KEY (kind, label)
) STRICT;
CREATE TABLE annotation_ground_truth_object(
  id INTEGER PRIMARY KEY CHECK (id = 1),
  object TEXT NOT NULL
) STRICT;
CREATE TABLE annotation_ground_truth_poses(
  step INTEGER PRIMARY KEY,
  T_world_object BLOB NOT NULL
) STRICT;
CREATE TABLE annotation_step_labels(
  step INTEGER PRIMARY KEY,
  label TEXT NOT NULL
) STRICT;
CREATE TABLE annotation_image_labels(
  step INTEGER NOT NULL,
  sensor_id INTEGER NOT NULL,
  label TEXT NOT NULL,
  PRIMARY KEY (step, sensor_id)
) STRICT;
CREATE TABLE annotation_sensel_masks(
  sensor_id INTEGER PRIMARY KEY,
  masked BLOB NOT NULL
) STRICT;
CREATE TABLE annotation_notes(
  step INTEGER PRIMARY KEY,
  text TEXT NOT NULL
) STRICT;
CREATE TABLE annotation_bookmarks(
  step INTEGER PRIMARY KEY,
  name TEXT NOT NULL
) STRICT;
CREATE TABLE annotation_history(
  seq INTEGER PRIMARY KEY,
  description TEXT NOT NULL,
  changes TEXT NOT NULL,
  undone INTEGER NOT NULL CHECK (undone IN (0, 1)),
  created_utc TEXT NOT NULL
) STRICT;
INSERT INTO annotation_labels VALUES
  ('step', 'valid', 1, 'the step is usable (overrides the recorder''s verdict)'),
  ('step', 'invalid', 1, 'the step is skipped by recognition'),
  ('step', 'slip', 1, 'the object slipped during the step'),
  ('step', 'poor_contact', 1, 'weak or partial contact'),
  ('image', 'edge', 1, 'the Tactile Image shows an edge'),
  ('image', 'no_edge', 1, 'the Tactile Image shows no edge'),
  ('image', 'saturated', 1, 'sensels past the peak of the signal curve');
)sql";

// Format version 3 adds the recorder-side settings that shaped the measurements (FORMAT.md
// "recording_params"), written with the metadata; append-only like every measurement table.
constexpr const char* kRecordingParamsSchemaSql = R"sql(
CREATE TABLE recording_params(
  name TEXT PRIMARY KEY,
  value REAL NOT NULL
) STRICT;
CREATE TRIGGER recording_params_append_only_u BEFORE UPDATE ON recording_params BEGIN SELECT RAISE(ABORT, 'recording_params is append-only'); END;
CREATE TRIGGER recording_params_append_only_d BEFORE DELETE ON recording_params BEGIN SELECT RAISE(ABORT, 'recording_params is append-only'); END;
)sql";

constexpr std::array<std::string_view, 2> kRecordingParamsColumns = {"name", "value"};
constexpr std::array<std::string_view, 4> kAnnLabelsColumns = {"kind", "label", "builtin", "description"};
constexpr std::array<std::string_view, 2> kAnnGtObjectColumns = {"id", "object"};
constexpr std::array<std::string_view, 2> kAnnGtPosesColumns = {"step", "T_world_object"};
constexpr std::array<std::string_view, 2> kAnnStepLabelsColumns = {"step", "label"};
constexpr std::array<std::string_view, 3> kAnnImageLabelsColumns = {"step", "sensor_id", "label"};
constexpr std::array<std::string_view, 2> kAnnMasksColumns = {"sensor_id", "masked"};
constexpr std::array<std::string_view, 2> kAnnNotesColumns = {"step", "text"};
constexpr std::array<std::string_view, 2> kAnnBookmarksColumns = {"step", "name"};
constexpr std::array<std::string_view, 5> kAnnHistoryColumns = {"seq", "description", "changes", "undone",
                                                                "created_utc"};

constexpr std::array<std::string_view, 10> kMetadataColumns = {
    "id",       "created_utc", "tool_version", "seed",    "preset",
    "strategy", "object",      "sensor_kind",  "movable", "notes"};
constexpr std::array<std::string_view, 15> kSensorsColumns = {"id",
                                                              "name",
                                                              "rows",
                                                              "cols",
                                                              "pitch_row",
                                                              "pitch_col",
                                                              "foam_thickness",
                                                              "e_max",
                                                              "sensel_xy",
                                                              "gain",
                                                              "curve_compression",
                                                              "curve_signal",
                                                              "finger",
                                                              "link",
                                                              "used_for_contact"};
constexpr std::array<std::string_view, 4> kStepsColumns = {"step", "valid", "action", "T_world_eef"};
constexpr std::array<std::string_view, 6> kImagesColumns = {"step",    "slot",           "sensor_id",
                                                            "signals", "T_world_sensor", "joint_angles"};
constexpr std::array<std::string_view, 4> kFreeSpaceColumns = {"step", "points", "ray_origins", "ray_ends"};
constexpr std::array<std::string_view, 3> kGtObjectColumns = {"id", "object", "mesh_path"};
constexpr std::array<std::string_view, 3> kGtPosesColumns = {"step", "T_world_object", "T_world_eef"};
constexpr std::array<std::string_view, 6> kResultsColumns = {"method", "params_hash", "params_json",
                                                             "step",   "payload",     "created_utc"};
constexpr std::array<std::string_view, 6> kAnnotationsColumns = {"id",        "kind",    "step",
                                                                 "sensor_id", "payload", "created_utc"};

constexpr std::array<TableSpec, 19> kTables = {{
    {"metadata", kMetadataColumns},
    {"sensors", kSensorsColumns},
    {"steps", kStepsColumns},
    {"tactile_images", kImagesColumns},
    {"free_space", kFreeSpaceColumns},
    {"ground_truth_object", kGtObjectColumns},
    {"ground_truth_poses", kGtPosesColumns},
    {"results", kResultsColumns},
    {"annotations", kAnnotationsColumns},
    // format 2
    {"annotation_labels", kAnnLabelsColumns},
    {"annotation_ground_truth_object", kAnnGtObjectColumns},
    {"annotation_ground_truth_poses", kAnnGtPosesColumns},
    {"annotation_step_labels", kAnnStepLabelsColumns},
    {"annotation_image_labels", kAnnImageLabelsColumns},
    {"annotation_sensel_masks", kAnnMasksColumns},
    {"annotation_notes", kAnnNotesColumns},
    {"annotation_bookmarks", kAnnBookmarksColumns},
    {"annotation_history", kAnnHistoryColumns},
    // format 3
    {"recording_params", kRecordingParamsColumns},
}};
constexpr std::size_t kFormat1Tables = 9;
constexpr std::size_t kFormat2Tables = 18;

const std::string kFullSchemaSql = std::string(kSchemaSql) + kAnnotationSchemaSql + kRecordingParamsSchemaSql;

}  // namespace

const char* schema_sql() { return kFullSchemaSql.c_str(); }

const char* annotation_schema_sql() { return kAnnotationSchemaSql; }

std::span<const TableSpec> schema_tables(int format_version) {
  const std::span<const TableSpec> all(kTables);
  if (format_version >= 3) return all;
  return all.first(format_version >= 2 ? kFormat2Tables : kFormat1Tables);
}

std::span<const TableSpec> annotation_tables() {
  return std::span<const TableSpec>(kTables).subspan(kFormat1Tables, kFormat2Tables - kFormat1Tables);
}

}  // namespace haptoscope::session::detail
