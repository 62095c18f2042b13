file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(haptoscope ${app_sources})
find_package(glfw3 3.3 REQUIRED)
target_link_libraries(haptoscope PRIVATE haptoscope_core haptoscope_widgets glfw nlohmann_json::nlohmann_json)
haptoscope_warnings(haptoscope)
add_subdirectory(render)  # haptoscope-render: the headless (OSMesa) renderer behind render / figure
add_dependencies(haptoscope haptoscope-render)
