file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(haptoscope ${app_sources})
target_link_libraries(haptoscope PRIVATE haptoscope_core nlohmann_json::nlohmann_json)
haptoscope_warnings(haptoscope)
