# The annotation layer of a session file (issue 7, sessions/FORMAT.md "Annotations"): ground truth,
# labels, masks, notes, bookmarks; undo/redo; JSON import/export; an advisory lock against a second
# editor. A module of its own because annotations are user data with their own lifecycle (edits,
# history, locking), while core/session stays the measurement store. SQLite stays private.
haptoscope_module(annotation
  DEPS haptoscope_session haptoscope_geometry
  PRIVATE_DEPS haptoscope_storage SQLite::SQLite3 nlohmann_json::nlohmann_json)
