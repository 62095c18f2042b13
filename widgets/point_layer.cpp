#include "widgets/point_layer.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <cstdint>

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
  const auto n = static_cast<vtkIdType>(points.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetName("colour");
  rgb->SetNumberOfTuples(n);
  // One vertex cell per point (offsets 0..n, connectivity 0..n-1), filled in place.
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  double* xyz = static_cast<double*>(pts->GetVoidPointer(0));
  std::uint8_t* c = rgb->GetPointer(0);
  vtkIdType* offset = offsets->GetPointer(0);
  vtkIdType* id = connectivity->GetPointer(0);
  const bool identity = T.matrix().isIdentity(0.0);
  for (vtkIdType i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d p = identity ? points[k] : T * points[k];
    xyz[3 * i] = p.x();
    xyz[3 * i + 1] = p.y();
    xyz[3 * i + 2] = p.z();
    const Rgb& colour = k < colours.size() ? colours[k] : uniform;
    c[3 * i] = colour[0];
    c[3 * i + 1] = colour[1];
    c[3 * i + 2] = colour[2];
    offset[i] = i;
    id[i] = i;
  }
  offset[n] = n;
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);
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
