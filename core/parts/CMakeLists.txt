# Recognition by parts (METHOD.md §9, thesis §9.2-9.3): part database from object edges, region
# tracking, one BRICPSF filter per region, exit strategy, part fitting (Algorithms 2, 3).
haptoscope_module(parts
  DEPS haptoscope_engine haptoscope_recognition haptoscope_database haptoscope_mapping haptoscope_exploration haptoscope_sim
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
