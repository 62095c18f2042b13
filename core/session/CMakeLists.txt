# SQLite stays inside this module (DESIGN.md).
haptoscope_module(session DEPS haptoscope_sensor haptoscope_geometry PRIVATE_DEPS haptoscope_storage SQLite::SQLite3 nlohmann_json::nlohmann_json)
