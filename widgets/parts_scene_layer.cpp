#include "widgets/parts_scene_layer.hpp"

#include <imgui.h>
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

#include <algorithm>

#include "widgets/input_script.hpp"
#include "widgets/parts_colours.hpp"
#include "widgets/parts_run.hpp"
#include "widgets/point_layer.hpp"
#include "widgets/scene_edges_layer.hpp"  // kExploredEndColour, kUnexploredEndColour

namespace haptoscope::widgets {

namespace {
constexpr double kDirectionLength = 0.008;  // m: the drawn propagation direction of an end point
}  // namespace

struct PartsSceneLayer::Impl {
  vtkRenderer* renderer = nullptr;
  std::unique_ptr<PointLayer> regions, edges, ends;
  vtkNew<vtkPolyData> lines;
  vtkNew<vtkPolyDataMapper> line_mapper;
  vtkNew<vtkActor> line_actor;
  std::shared_ptr<const PartsStepView> built_for;

  void rebuild(const PartsStepView* view) {
    geometry::Cloud region_points, edge_points, end_points;
    std::vector<Rgb> region_rgb, edge_rgb, end_rgb;
    vtkNew<vtkPoints> line_points;
    vtkNew<vtkCellArray> line_cells;
    vtkNew<vtkUnsignedCharArray> line_rgb;
    line_rgb->SetNumberOfComponents(3);
    if (view != nullptr) {
      for (const PartsRegionView& r : view->regions) {
        const Rgb c = region_colour(r.id);
        region_points.insert(region_points.end(), r.points.begin(), r.points.end());
        region_rgb.insert(region_rgb.end(), r.points.size(), c);
      }
      for (const mapping::CumulativeEdge& e : view->edges) {
        const Rgb c = view->region(e.id) != nullptr ? region_edge_colour(e.id) : kNoRegionEdgeColour;
        edge_points.insert(edge_points.end(), e.points.begin(), e.points.end());
        edge_rgb.insert(edge_rgb.end(), e.points.size(), c);
        for (const mapping::CumulativeEndPoint& end : e.end_points) {
          const Rgb ec = end.explored ? kExploredEndColour : kUnexploredEndColour;
          end_points.push_back(end.position);
          end_rgb.push_back(ec);
          const Eigen::Vector3d tip = end.position + kDirectionLength * end.direction;
          const vtkIdType a = line_points->InsertNextPoint(end.position.data());
          const vtkIdType b = line_points->InsertNextPoint(tip.data());
          line_rgb->InsertNextTypedTuple(ec.data());
          line_rgb->InsertNextTypedTuple(ec.data());
          const vtkIdType seg[2] = {a, b};
          line_cells->InsertNextCell(2, seg);
        }
      }
    }
    regions->set_points(region_points, region_rgb, {});
    edges->set_points(edge_points, edge_rgb, {});
    ends->set_points(end_points, end_rgb, {});
    lines->Initialize();
    lines->SetPoints(line_points);
    lines->SetLines(line_cells);
    lines->GetPointData()->SetScalars(line_rgb);
    lines->Modified();
  }
};

PartsSceneLayer::PartsSceneLayer(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.renderer = renderer;
  m.regions = std::make_unique<PointLayer>(renderer);
  m.edges = std::make_unique<PointLayer>(renderer);
  m.ends = std::make_unique<PointLayer>(renderer);
  m.line_mapper->SetInputData(m.lines);
  m.line_mapper->SetScalarModeToUsePointData();
  m.line_mapper->SetColorModeToDirectScalars();
  m.line_actor->SetMapper(m.line_mapper);
  m.line_actor->GetProperty()->SetLighting(false);
  m.line_actor->SetVisibility(false);
  renderer->AddActor(m.line_actor);
  for (PointLayer* l : {m.regions.get(), m.edges.get(), m.ends.get()}) l->set_visible(false);
}

PartsSceneLayer::~PartsSceneLayer() { impl_->renderer->RemoveActor(impl_->line_actor); }

void PartsSceneLayer::draw_toggle(const ViewerModel& model) {
  if (model.method() != recognition::Method::parts) return;
  ImGui::SameLine();
  ImGui::Checkbox("regions", &shown_);
  note_item("scene.regions");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "recognition by parts (thesis 9.3): each region's points and its cumulative edge in the\n"
        "region's colour (edge darker; grey: an edge that is no region yet); end points green:\n"
        "explored, red: not yet; lines: propagation directions");
}

void PartsSceneLayer::update(const ViewerModel& model, float point_size) {
  Impl& m = *impl_;
  const bool parts = model.method() == recognition::Method::parts;
  std::shared_ptr<const PartsStepView> view = parts ? model.parts_run().at(model.step()) : nullptr;
  const bool visible = shown_ && view != nullptr;
  for (PointLayer* l : {m.regions.get(), m.edges.get(), m.ends.get()}) l->set_visible(visible);
  m.line_actor->SetVisibility(visible);
  if (!visible) return;
  if (view != m.built_for) {
    m.rebuild(view.get());
    m.built_for = view;
  }
  m.regions->set_style(point_size * 1.3f, 1.0f, true);
  m.edges->set_style(point_size * 1.5f, 1.0f, true);
  m.ends->set_style(point_size * 2.6f, 1.0f, true);
  m.line_actor->GetProperty()->SetLineWidth(std::max(1.0f, point_size * 0.5f));
}

}  // namespace haptoscope::widgets
