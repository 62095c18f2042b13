# haptoscope-render: the headless context provider (OSMesa) for `haptoscope render` and `figure`;
# haptoscope-render-egl: the same renderer on EGL (Mesa's surfaceless platform), chosen with --gl egl.
# Separate executables because their GL overrides (gl_overrides.cpp) and libOSMesa first on the link
# line would break GLX in the interactive viewer, and OSMesa's gl* entry points would shadow libOpenGL's
# under EGL (DESIGN.md "Rendering").
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl opengl)
add_library(haptoscope_render_common OBJECT
  render_main.cpp headless_renderer.cpp figure_output.cpp gl_overrides.cpp ${PROJECT_SOURCE_DIR}/app/cli_args.cpp)
target_link_libraries(haptoscope_render_common PRIVATE haptoscope_widgets haptoscope_core nlohmann_json::nlohmann_json)
haptoscope_warnings(haptoscope_render_common)

add_executable(haptoscope-render osmesa_context.cpp)
# libOSMesa must come before libGL so that the gl* entry points resolve to OSMesa's.
target_link_libraries(haptoscope-render PRIVATE PkgConfig::OSMESA haptoscope_render_common haptoscope_widgets
  haptoscope_core nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
add_executable(haptoscope-render-egl egl_context.cpp)
target_link_libraries(haptoscope-render-egl PRIVATE PkgConfig::EGL haptoscope_render_common haptoscope_widgets
  haptoscope_core nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# ENABLE_EXPORTS: glewInit, glXGetProcAddressARB visible to VTK. Next to haptoscope, which finds and
# execs it for `render`, `figure` and the viewer's export.
foreach(renderer haptoscope-render haptoscope-render-egl)
  set_target_properties(${renderer} PROPERTIES ENABLE_EXPORTS ON RUNTIME_OUTPUT_DIRECTORY
                                                "${CMAKE_CURRENT_BINARY_DIR}/..")
  haptoscope_warnings(${renderer})
endforeach()
add_dependencies(haptoscope-render haptoscope-render-egl)  # built together: --gl egl runs the other
