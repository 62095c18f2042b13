// Dear ImGui's OpenGL3 renderer (Debian libimgui-dev 1.86 sources) built against GLEW, so that the
// same renderer works in a GLFW window and under OSMesa (DESIGN.md "Rendering").
#include <GL/glew.h>

#include "imgui_impl_opengl3.cpp"
