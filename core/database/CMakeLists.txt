# Object databases (METHOD.md §3, thesis §4.2): autonomous scanning, models, SQLite storage.
# SQLite stays private to this module's .cpp files (DESIGN.md), as in session.
haptoscope_module(database
  DEPS haptoscope_features haptoscope_geometry haptoscope_sim haptoscope_exploration haptoscope_assets
  PRIVATE_DEPS haptoscope_storage SQLite::SQLite3 nlohmann_json::nlohmann_json Threads::Threads)
