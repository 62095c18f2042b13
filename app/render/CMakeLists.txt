# haptoscope-render: the headless context provider (OSMesa) for `haptoscope render` and `figure`.
# A separate executable because its GL overrides (gl_overrides.cpp) and libOSMesa first on the link
# line would break GLX in the interactive viewer (DESIGN.md "Rendering").
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_executable(haptoscope-render
  render_main.cpp headless_renderer.cpp figure_output.cpp osmesa_context.cpp gl_overrides.cpp ${PROJECT_SOURCE_DIR}/app/cli_args.cpp)
# libOSMesa must come before libGL so that the gl* entry points resolve to OSMesa's.
target_link_libraries(haptoscope-render PRIVATE PkgConfig::OSMESA haptoscope_widgets haptoscope_core
  nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# ENABLE_EXPORTS: glewInit, glXGetProcAddressARB visible to VTK. Next to haptoscope, which finds and
# execs it for `render`, `figure` and the viewer's export.
set_target_properties(haptoscope-render PROPERTIES ENABLE_EXPORTS ON RUNTIME_OUTPUT_DIRECTORY
                                                   "${CMAKE_CURRENT_BINARY_DIR}/..")
haptoscope_warnings(haptoscope-render)
