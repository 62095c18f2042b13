#include "widgets/point_layer.hpp"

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

struct PointLayer::Impl {
  vtkRenderer* renderer = nullptr;
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
};

PointLayer::PointLayer(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  impl_->renderer = renderer;
  impl_->mapper->SetInputData(impl_->data);
  impl_->mapper->SetScalarModeToUsePointData();
  impl_->mapper->SetColorModeToDirectScalars();
  impl_->actor->SetMapper(impl_->mapper);
  impl_->actor->GetProperty()->SetLighting(false);
  renderer->AddActor(impl_->actor);
}

PointLayer::~PointLayer() { impl_->renderer->RemoveActor(impl_->actor); }

void PointLayer::set_points(const geometry::Cloud& points, const std::vector<Rgb>& colours, Rgb uniform,
                            const geometry::Pose& T) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(points.size()));
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetName("colour");
  rgb->SetNumberOfTuples(static_cast<vtkIdType>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = T * points[i];
    const auto id = static_cast<vtkIdType>(i);
    pts->SetPoint(id, p.x(), p.y(), p.z());
    verts->InsertNextCell(1, &id);
    const Rgb& c = i < colours.size() ? colours[i] : uniform;
    rgb->SetTypedTuple(id, c.data());
  }
  impl_->data->SetPoints(pts);
  impl_->data->SetVerts(verts);
  impl_->data->GetPointData()->SetScalars(rgb);
  impl_->data->Modified();
  size_ = points.size();
}

void PointLayer::set_style(float point_size, float opacity, bool spheres) {
  vtkProperty* p = impl_->actor->GetProperty();
  p->SetPointSize(point_size);
  p->SetOpacity(opacity);
  p->SetRenderPointsAsSpheres(spheres);
}

void PointLayer::set_visible(bool visible) { impl_->actor->SetVisibility(visible && size_ > 0); }

}  // namespace haptoscope::widgets
