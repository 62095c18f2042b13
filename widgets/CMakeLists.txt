# haptoscope_widgets: the viewer's Dear ImGui + VTK panels (DESIGN.md "Rendering"). Every .cpp here;
# the ImGui OpenGL3 backend is compiled from the Debian sources against GLEW (its own loader dlopens
# libGL and fails under OSMesa). No window system here: GLFW / OSMesa / EGL live in app/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(GLEW REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonTransforms
  RenderingCore RenderingOpenGL2 RenderingFreeType
  IOImage
  ChartsCore RenderingContext2D RenderingContextOpenGL2 IOExportGL2PS RenderingGL2PSOpenGL2)  # vector plots

set(imgui_backend_dir /usr/share/doc/libimgui-dev/examples/backends)
add_library(haptoscope_imgui_gl3 STATIC imgui_gl3_backend.cxx)
target_include_directories(haptoscope_imgui_gl3 SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
target_include_directories(haptoscope_imgui_gl3 PRIVATE ${imgui_backend_dir})
target_compile_definitions(haptoscope_imgui_gl3 PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_link_libraries(haptoscope_imgui_gl3 PUBLIC PkgConfig::IMGUI GLEW::GLEW OpenGL::GL)

file(GLOB widget_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(haptoscope_widgets STATIC ${widget_sources})
target_include_directories(haptoscope_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(haptoscope_widgets
  PUBLIC haptoscope_core haptoscope_imgui_gl3 nlohmann_json::nlohmann_json
  PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS haptoscope_widgets MODULES ${VTK_LIBRARIES})
haptoscope_warnings(haptoscope_widgets)
