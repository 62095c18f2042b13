haptoscope_module(assets DEPS haptoscope_common PRIVATE_DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(haptoscope_assets PRIVATE HAPTOSCOPE_DEFAULT_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
