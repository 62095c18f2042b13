#include "widgets/mesh_layer.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

namespace haptoscope::widgets {

struct MeshLayer::Impl {
  vtkRenderer* renderer = nullptr;
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
};

MeshLayer::MeshLayer(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  impl_->renderer = renderer;
  impl_->mapper->SetInputData(impl_->data);
  impl_->mapper->SetScalarModeToUsePointData();
  impl_->mapper->SetColorModeToDirectScalars();
  impl_->actor->SetMapper(impl_->mapper);
  vtkProperty* p = impl_->actor->GetProperty();
  p->SetAmbient(0.35);
  p->SetDiffuse(0.7);
  p->SetSpecular(0.0);
  p->BackfaceCullingOff();
  renderer->AddActor(impl_->actor);
}

MeshLayer::~MeshLayer() { impl_->renderer->RemoveActor(impl_->actor); }

void MeshLayer::set_mesh(const TriangleMesh& mesh, const std::vector<Rgb>& colours, Rgb uniform,
                         const geometry::Pose& T) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetName("colour");
  rgb->SetNumberOfTuples(static_cast<vtkIdType>(mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d p = T * mesh.vertices[i];
    const auto id = static_cast<vtkIdType>(i);
    pts->SetPoint(id, p.x(), p.y(), p.z());
    const Rgb& c = i < colours.size() ? colours[i] : uniform;
    rgb->SetTypedTuple(id, c.data());
  }
  vtkNew<vtkCellArray> polys;
  const auto n = static_cast<vtkIdType>(mesh.vertices.size());
  std::size_t kept = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    if (ids[0] < 0 || ids[1] < 0 || ids[2] < 0 || ids[0] >= n || ids[1] >= n || ids[2] >= n) continue;
    polys->InsertNextCell(3, ids);
    ++kept;
  }
  impl_->data->SetPoints(pts);
  impl_->data->SetPolys(polys);
  impl_->data->GetPointData()->SetScalars(rgb);
  impl_->data->Modified();
  triangles_ = kept;
}

void MeshLayer::clear() { set_mesh({}, {}, {}); }

void MeshLayer::set_style(float opacity, bool lighting) {
  vtkProperty* p = impl_->actor->GetProperty();
  p->SetOpacity(opacity);
  p->SetLighting(lighting);
}

void MeshLayer::set_visible(bool visible) { impl_->actor->SetVisibility(visible && triangles_ > 0); }

}  // namespace haptoscope::widgets
