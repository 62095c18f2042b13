# Recognition foundations (METHOD.md §4-§7): parameters, Arun SVD, hypothesis evaluation (Eq 4.1-5.6), lean ICP, Batch RANSAC.
haptoscope_module(recognition DEPS haptoscope_database haptoscope_features haptoscope_geometry PRIVATE_DEPS nlohmann_json::nlohmann_json)
