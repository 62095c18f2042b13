# Viewer budgets (issue 5 §6): frames of the real viewer code (draw_viewer_frame, every panel) in an
# OSMesa context. The headless provider's context and GL overrides are compiled in (app/render: its
# DESIGN.md "Rendering" rules apply: libOSMesa first on the link line, exported glewInit).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BENCH_OSMESA REQUIRED IMPORTED_TARGET osmesa)
haptoscope_bench(viewer_frame
  DEPS PkgConfig::BENCH_OSMESA haptoscope_widgets haptoscope_recording haptoscope_database haptoscope_assets
       ${CMAKE_DL_LIBS})
target_sources(bench_viewer_frame PRIVATE
  ${PROJECT_SOURCE_DIR}/app/render/osmesa_context.cpp ${PROJECT_SOURCE_DIR}/app/render/gl_overrides.cpp)
set_target_properties(bench_viewer_frame PROPERTIES ENABLE_EXPORTS ON)
