#include "widgets/vtk_view.hpp"

#include <GL/glew.h>
#include <imgui.h>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkDataObject.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLight.h>
#include <vtkLightCollection.h>
#include <vtkMapper.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTexture.h>
#include <vtkTextureObject.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace haptoscope::widgets {

nlohmann::json to_json(const CameraSettings& c) {
  return {{"position", c.position},
          {"focal_point", c.focal_point},
          {"view_up", c.view_up},
          {"view_angle", c.view_angle}};
}

CameraSettings camera_from_json(const nlohmann::json& j) {
  CameraSettings c;
  if (!j.is_object()) return c;
  auto vec3 = [&](const char* key, std::array<double, 3>& out) {
    if (j.contains(key) && j[key].is_array() && j[key].size() == 3)
      for (std::size_t i = 0; i < 3; ++i) out[i] = j[key][i].get<double>();
  };
  vec3("position", c.position);
  vec3("focal_point", c.focal_point);
  vec3("view_up", c.view_up);
  if (j.contains("view_angle") && j["view_angle"].is_number()) c.view_angle = j["view_angle"].get<double>();
  return c;
}

struct VtkView::Impl {
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  int width = 0, height = 0;

  Impl() {
    window->SetOwnContext(false);  // the provider (GLFW, OSMesa) owns the context
    window->SetIsCurrent(true);
    window->SetMultiSamples(0);
    window->SetFrameBlitModeToNoBlit();  // the image stays in the render framebuffer
    window->SetMapped(1);
    window->SwapBuffersOff();
    renderer->SetBackground(0.13, 0.14, 0.16);
    renderer->SetBackgroundAlpha(1.0);
    window->AddRenderer(renderer);
  }

  unsigned int texture = 0;   // the colour texture of the last render (kept until the content changes)
  vtkMTimeType rendered = 0;  // content_time() right after that render
  std::uint64_t rendered_props = 0;
  std::uint64_t renders = 0;

  // The newest modification time of everything the image depends on: the window (size), the
  // renderer (background, props added or removed), its camera and lights, and per actor its own
  // state (visibility, pose), property (point size, opacity, lighting), texture, mapper and the
  // mapper's input data (points, colours, cells: the layers call Modified() on it). Every
  // Modified() stamps a newer global time, so a larger maximum means something changed.
  vtkMTimeType content_time() {
    vtkMTimeType t = std::max(window->GetMTime(), renderer->GetMTime());
    t = std::max(t, renderer->GetActiveCamera()->GetMTime());
    vtkLightCollection* lights = renderer->GetLights();
    lights->InitTraversal();
    while (vtkLight* light = lights->GetNextItem()) t = std::max(t, light->GetMTime());
    vtkActorCollection* actors = renderer->GetActors();
    actors->InitTraversal();
    while (vtkActor* actor = actors->GetNextActor()) {
      t = std::max(t, actor->GetMTime());
      if (vtkProperty* p = actor->GetProperty()) t = std::max(t, p->GetMTime());
      if (vtkTexture* tex = actor->GetTexture()) t = std::max(t, tex->GetMTime());
      if (vtkMapper* m = actor->GetMapper()) {
        t = std::max(t, m->GetMTime());
        if (m->GetNumberOfInputPorts() > 0 && m->GetNumberOfInputConnections(0) > 0)
          if (vtkDataObject* d = m->GetInputDataObject(0, 0)) t = std::max(t, d->GetMTime());
      }
    }
    return t;
  }
  // Which props the renderer holds (added or removed ones change it).
  std::uint64_t props_key() {
    std::uint64_t key = static_cast<std::uint64_t>(renderer->GetViewProps()->GetNumberOfItems());
    vtkActorCollection* actors = renderer->GetActors();
    actors->InitTraversal();
    while (vtkActor* actor = actors->GetNextActor())
      key = key * 1000003u ^ static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(actor));
    return key;
  }

  // Returns the colour texture of the render framebuffer (0 on failure): rendered again only when
  // the size or the content changed since the last render, else the last image.
  unsigned int render(int w, int h) {
    if (w != width || h != height) {
      window->SetSize(w, h);
      width = w;
      height = h;
    }
    const std::uint64_t props = props_key();
    if (texture != 0 && content_time() == rendered && props == rendered_props) return texture;
    renderer->ResetCameraClippingRange();
    window->Render();
    ++renders;
    vtkOpenGLFramebufferObject* fbo = window->GetRenderFramebuffer();
    vtkTextureObject* tex = fbo ? fbo->GetColorAttachmentAsTextureObject(0) : nullptr;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    texture = tex ? tex->GetHandle() : 0;
    rendered = content_time();  // after the render: it updates the clipping range and the lights
    rendered_props = props;
    return texture;
  }
};

VtkView::VtkView() : impl_(std::make_unique<Impl>()) {}

VtkView::~VtkView() { impl_->window->Finalize(); }

vtkRenderer* VtkView::renderer() { return impl_->renderer; }

std::uint64_t VtkView::renders() const { return impl_->renders; }

void VtkView::show(float width, float height) {
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  width = std::floor(width);
  height = std::floor(height);
  if (width < 1.0f || height < 1.0f) return;
  rect_ = {origin.x, origin.y, width, height};

  ImGui::InvisibleButton("##vtk_view", ImVec2(width, height),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  if (ImGui::IsItemActive() && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !io.KeyShift) {
      camera->Azimuth(-0.4 * io.MouseDelta.x);
      camera->Elevation(0.4 * io.MouseDelta.y);
      camera->OrthogonalizeViewUp();
    } else {  // pan in the focal plane
      double pos[3], focal[3], up[3], dir[3], right[3];
      camera->GetPosition(pos);
      camera->GetFocalPoint(focal);
      camera->GetViewUp(up);
      for (int i = 0; i < 3; ++i) dir[i] = focal[i] - pos[i];
      const double dist = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      right[0] = dir[1] * up[2] - dir[2] * up[1];
      right[1] = dir[2] * up[0] - dir[0] * up[2];
      right[2] = dir[0] * up[1] - dir[1] * up[0];
      const double rn = std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
      const double per_pixel = 2.0 * dist * std::tan(camera->GetViewAngle() * M_PI / 360.0) / height;
      for (int i = 0; i < 3; ++i) {
        const double shift =
            per_pixel * (-io.MouseDelta.x * right[i] / std::max(rn, 1e-12) + io.MouseDelta.y * up[i]);
        pos[i] += shift;
        focal[i] += shift;
      }
      camera->SetPosition(pos);
      camera->SetFocalPoint(focal);
    }
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) camera->Dolly(std::pow(1.15, io.MouseWheel));

  const float fb_scale = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.0f;
  const unsigned int texture =
      impl_->render(static_cast<int>(width * fb_scale), static_cast<int>(height * fb_scale));
  if (texture != 0)
    ImGui::GetWindowDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(texture)),
                                         origin, ImVec2(origin.x + width, origin.y + height), ImVec2(0, 1),
                                         ImVec2(1, 0));
}

void VtkView::reset_camera() {
  view_along(1, false);  // from -y towards +y, z up, then a little from above and the side
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->Elevation(25.0);
  camera->Azimuth(-30.0);
  camera->OrthogonalizeViewUp();
  impl_->renderer->ResetCamera();
}

void VtkView::reset_camera(const std::array<double, 6>& bounds) {
  reset_camera();
  impl_->renderer->ResetCamera(bounds.data());
}

void VtkView::view_along(int axis, bool negative) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  double dir[3] = {0, 0, 0};  // the camera looks along dir
  dir[axis] = negative ? -1.0 : 1.0;
  camera->SetFocalPoint(0, 0, 0);
  camera->SetPosition(-dir[0], -dir[1], -dir[2]);
  if (axis == 2)
    camera->SetViewUp(0, 1, 0);
  else
    camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(30.0);
  impl_->renderer->ResetCamera();
}

CameraSettings VtkView::camera() const {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  CameraSettings c;
  cam->GetPosition(c.position.data());
  cam->GetFocalPoint(c.focal_point.data());
  cam->GetViewUp(c.view_up.data());
  c.view_angle = cam->GetViewAngle();
  return c;
}

void VtkView::set_camera(const CameraSettings& c) {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  cam->SetPosition(c.position.data());
  cam->SetFocalPoint(c.focal_point.data());
  cam->SetViewUp(c.view_up.data());
  cam->SetViewAngle(c.view_angle);
}

}  // namespace haptoscope::widgets
