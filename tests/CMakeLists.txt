find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per folder: tests/<module>/*.cpp -> test_<module>. Tests link the libraries, never app sources.
haptoscope_test_suite(common DEPS haptoscope_common)
haptoscope_test_suite(assets DEPS haptoscope_assets)
haptoscope_test_suite(geometry DEPS haptoscope_geometry)
haptoscope_test_suite(features DEPS haptoscope_features opencv_core opencv_imgcodecs)  # reads figures back
haptoscope_test_suite(recognition DEPS haptoscope_recognition)
haptoscope_test_suite(session DEPS haptoscope_session)
haptoscope_test_suite(sensor DEPS haptoscope_sensor)
haptoscope_test_suite(mapping DEPS haptoscope_mapping haptoscope_recording)
haptoscope_test_suite(sim DEPS haptoscope_sim)
haptoscope_test_suite(exploration DEPS haptoscope_exploration)
haptoscope_test_suite(recording DEPS haptoscope_recording haptoscope_session)
haptoscope_test_suite(database DEPS haptoscope_database SQLite::SQLite3)
haptoscope_test_suite(engine DEPS haptoscope_engine haptoscope_recording haptoscope_database)
haptoscope_test_suite(annotation DEPS haptoscope_annotation haptoscope_engine haptoscope_recording haptoscope_database haptoscope_mapping SQLite::SQLite3)
haptoscope_test_suite(eval DEPS haptoscope_eval)
haptoscope_test_suite(parts DEPS haptoscope_parts haptoscope_recording SQLite::SQLite3)
haptoscope_test_suite(cli DEPS haptoscope_session nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  add_dependencies(test_cli haptoscope)
  target_compile_definitions(test_cli PRIVATE HAPTOSCOPE_EXE="$<TARGET_FILE:haptoscope>")
endif()

haptoscope_test_suite(widgets DEPS haptoscope_widgets)  # viewer logic without a GL context (recent files, ...)
haptoscope_test_suite(viewer DEPS haptoscope_engine haptoscope_session haptoscope_mapping
  opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)  # renders via haptoscope-render
if(TARGET test_viewer)
  add_dependencies(test_viewer haptoscope haptoscope-render)
  target_compile_definitions(test_viewer PRIVATE HAPTOSCOPE_EXE="$<TARGET_FILE:haptoscope>"
    HAPTOSCOPE_RENDER_EXE="$<TARGET_FILE:haptoscope-render>")
endif()

add_subdirectory(fuzz)
