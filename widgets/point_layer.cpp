#include "widgets/point_layer.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cstdint>

namespace haptoscope::widgets {

// The polydata's arrays live as long as the layer and are refilled in place (Modified() on each, so
// the mapper uploads them again): no VTK objects are made per snapshot.
struct PointLayer::Impl {
  vtkRenderer* renderer = nullptr;
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkPoints> points;
  vtkNew<vtkUnsignedCharArray> rgb;
  vtkNew<vtkIdTypeArray> offsets, connectivity;  // one vertex cell per point
  vtkNew<vtkCellArray> verts;
};

PointLayer::PointLayer(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  impl_->renderer = renderer;
  impl_->points->SetDataTypeToDouble();
  impl_->rgb->SetNumberOfComponents(3);
  impl_->rgb->SetName("colour");
  impl_->offsets->SetNumberOfValues(1);
  impl_->offsets->SetValue(0, 0);
  impl_->verts->SetData(impl_->offsets, impl_->connectivity);
  impl_->data->SetPoints(impl_->points);
  impl_->data->SetVerts(impl_->verts);
  impl_->data->GetPointData()->SetScalars(impl_->rgb);
  impl_->mapper->SetInputData(impl_->data);
  impl_->mapper->SetScalarModeToUsePointData();
  impl_->mapper->SetColorModeToDirectScalars();
  impl_->actor->SetMapper(impl_->mapper);
  impl_->actor->GetProperty()->SetLighting(false);
  renderer->AddActor(impl_->actor);
}

PointLayer::~PointLayer() { impl_->renderer->RemoveActor(impl_->actor); }

namespace {

// Writes points [from, n) (through T) and their colours into the arrays, sized n.
void fill(vtkPoints* pts, vtkUnsignedCharArray* rgb, vtkIdTypeArray* offsets, vtkIdTypeArray* connectivity,
          std::size_t from, const geometry::Cloud& points, const std::vector<Rgb>& colours, Rgb uniform,
          const geometry::Pose& T) {
  const auto n = static_cast<vtkIdType>(points.size());
  // SetNumberOfTuples() keeps the values only within the allocated size (past it, it allocates
  // afresh): grow with Resize() first, which keeps them (and at least doubles the allocation).
  const auto reserve = [](vtkDataArray* a, vtkIdType tuples) {
    if (tuples * a->GetNumberOfComponents() > a->GetSize()) a->Resize(tuples);
  };
  reserve(pts->GetData(), n);
  reserve(rgb, n);
  reserve(offsets, n + 1);
  reserve(connectivity, n);
  pts->SetNumberOfPoints(n);
  rgb->SetNumberOfTuples(n);
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  double* xyz = static_cast<double*>(pts->GetVoidPointer(0));
  std::uint8_t* c = rgb->GetPointer(0);
  vtkIdType* offset = offsets->GetPointer(0);
  vtkIdType* id = connectivity->GetPointer(0);
  const bool identity = T.matrix().isIdentity(0.0);
  for (auto i = static_cast<vtkIdType>(from); i < n; ++i) {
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
  for (vtkObject* o : std::initializer_list<vtkObject*>{pts->GetData(), pts, rgb, offsets, connectivity})
    o->Modified();
}

}  // namespace

void PointLayer::set_points(const geometry::Cloud& points, const std::vector<Rgb>& colours, Rgb uniform,
                            const geometry::Pose& T) {
  Impl& m = *impl_;
  fill(m.points, m.rgb, m.offsets, m.connectivity, 0, points, colours, uniform, T);
  m.verts->SetData(m.offsets, m.connectivity);
  m.data->Modified();
  size_ = points.size();
}

void PointLayer::set_points_from(std::size_t keep, const geometry::Cloud& points,
                                 const std::vector<Rgb>& colours, Rgb uniform) {
  Impl& m = *impl_;
  keep = std::min({keep, size_, points.size()});
  fill(m.points, m.rgb, m.offsets, m.connectivity, keep, points, colours, uniform,
       geometry::Pose::Identity());
  m.verts->SetData(m.offsets, m.connectivity);
  m.data->Modified();
  size_ = points.size();
}

Eigen::Vector3d PointLayer::point(std::size_t i) const {
  double p[3];
  impl_->data->GetPoint(static_cast<vtkIdType>(i), p);
  return {p[0], p[1], p[2]};
}

Rgb PointLayer::colour(std::size_t i) const {
  Rgb c{};
  impl_->rgb->GetTypedTuple(static_cast<vtkIdType>(i), c.data());
  return c;
}

std::size_t PointLayer::vertex_cells() const {
  return static_cast<std::size_t>(impl_->data->GetVerts()->GetNumberOfCells());
}

void PointLayer::set_style(float point_size, float opacity, bool spheres) {
  vtkProperty* p = impl_->actor->GetProperty();
  p->SetPointSize(point_size);
  p->SetOpacity(opacity);
  p->SetRenderPointsAsSpheres(spheres);
}

void PointLayer::set_visible(bool visible) { impl_->actor->SetVisibility(visible && size_ > 0); }

}  // namespace haptoscope::widgets
