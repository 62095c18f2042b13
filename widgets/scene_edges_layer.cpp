#include "widgets/scene_edges_layer.hpp"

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
#include <array>
#include <optional>

#include "core/mapping/cumulative_edges.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "widgets/input_script.hpp"

namespace haptoscope::widgets {

namespace {

constexpr double kDirectionLength = 0.008;  // m: the drawn propagation direction of an end point

// One VTK actor of coloured points or line segments.
struct Geometry {
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkUnsignedCharArray> rgb;

  Geometry() {
    mapper->SetInputData(data);
    mapper->SetScalarModeToUsePointData();
    mapper->SetColorModeToDirectScalars();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetLighting(false);
    rgb->SetNumberOfComponents(3);
    rgb->SetName("colour");
    points->SetDataTypeToDouble();
  }
  void clear() {
    points->Reset();
    cells->Reset();
    rgb->Reset();
  }
  vtkIdType add(const Eigen::Vector3d& p, const Rgb& c) {
    const vtkIdType id = points->InsertNextPoint(p.x(), p.y(), p.z());
    rgb->InsertNextTypedTuple(c.data());
    return id;
  }
  void finish(bool lines) {
    data->Initialize();
    data->SetPoints(points);
    if (lines)
      data->SetLines(cells);
    else
      data->SetVerts(cells);
    data->GetPointData()->SetScalars(rgb);
    data->Modified();
  }
};

}  // namespace

Rgb edge_colour(int edge_id) {
  static constexpr std::array<Rgb, 4> kShades = {
      {{255, 40, 220}, {200, 70, 255}, {255, 90, 170}, {170, 60, 255}}};
  return kShades[static_cast<std::size_t>(std::max(edge_id, 0)) % kShades.size()];
}

struct SceneEdgesLayer::Impl {
  vtkRenderer* renderer = nullptr;
  Geometry edge_points, end_points, directions;
  // Incremental state: the cumulative edges of steps [0, added_up_to] of `session`.
  const session::Session* session = nullptr;
  double threshold = -1.0;
  int added_up_to = -1;
  std::optional<mapping::CumulativeEdges> edges;
  bool built = false;

  void add_steps(const session::Session& s, int up_to, double contact_threshold) {
    sensor::EdgeDetectionParams detection;
    detection.contact_threshold = contact_threshold;
    sensor::SensorModelParams model;
    model.contact_threshold = contact_threshold;
    for (const session::Step& step : s.steps) {
      if (step.index <= added_up_to) continue;
      if (step.index > up_to) break;
      for (const sensor::TactileImage& image : step.images) {
        const session::SensorLayout* layout = nullptr;
        for (const auto& l : s.sensors)
          if (l.id == image.sensor_id) layout = &l;
        if (layout == nullptr || !layout->used_for_contact) continue;
        edges->add(
            sensor::edges_to_world(sensor::detect_edges(image, *layout, detection), image, *layout, model),
            step.index);
      }
    }
    added_up_to = up_to;
  }

  void rebuild_geometry() {
    edge_points.clear();
    end_points.clear();
    directions.clear();
    for (const mapping::CumulativeEdge& e : edges->edges()) {
      const Rgb c = edge_colour(e.id);
      for (const Eigen::Vector3d& p : e.points) {
        const vtkIdType id = edge_points.add(p, c);
        edge_points.cells->InsertNextCell(1, &id);
      }
      for (const mapping::CumulativeEndPoint& end : e.end_points) {
        const Rgb ec = end.explored ? kExploredEndColour : kUnexploredEndColour;
        const vtkIdType id = end_points.add(end.position, ec);
        end_points.cells->InsertNextCell(1, &id);
        const vtkIdType segment[2] = {directions.add(end.position, ec),
                                      directions.add(end.position + kDirectionLength * end.direction, ec)};
        directions.cells->InsertNextCell(2, segment);
      }
    }
    edge_points.finish(false);
    end_points.finish(false);
    directions.finish(true);
  }
};

SceneEdgesLayer::SceneEdgesLayer(vtkRenderer* renderer) : impl_(std::make_unique<Impl>()) {
  impl_->renderer = renderer;
  for (Geometry* g : {&impl_->edge_points, &impl_->end_points, &impl_->directions}) {
    g->actor->SetVisibility(false);
    renderer->AddActor(g->actor);
  }
}

SceneEdgesLayer::~SceneEdgesLayer() {
  for (Geometry* g : {&impl_->edge_points, &impl_->end_points, &impl_->directions})
    impl_->renderer->RemoveActor(g->actor);
}

void SceneEdgesLayer::draw_toggle() {
  ImGui::Checkbox("edges", &shown_);
  note_item("scene.edges");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "cumulative 3-D edges up to this step (thesis 8.3), a shade per edge; end points\n"
        "green: explored, red: not yet; lines: propagation directions");
}

std::size_t SceneEdgesLayer::edge_count() const { return impl_->edges ? impl_->edges->edges().size() : 0; }

void SceneEdgesLayer::update(const ViewerModel& model, float point_size) {
  Impl& m = *impl_;
  const session::Session* s = model.session();
  const bool visible = shown_ && s != nullptr;
  for (Geometry* g : {&m.edge_points, &m.end_points, &m.directions}) g->actor->SetVisibility(visible);
  if (!visible) return;  // nothing computed while hidden
  const double threshold = model.params().contact_threshold;
  const int step = model.step();
  if (s != m.session || threshold != m.threshold || step < m.added_up_to || !m.edges) {
    m.session = s;
    m.threshold = threshold;
    m.added_up_to = -1;
    m.edges.emplace();
    m.built = false;
  }
  if (step > m.added_up_to || !m.built) {
    m.add_steps(*s, step, threshold);
    m.rebuild_geometry();
    m.built = true;
  }
  m.edge_points.actor->GetProperty()->SetPointSize(point_size * 1.3f);
  m.edge_points.actor->GetProperty()->SetRenderPointsAsSpheres(true);
  m.end_points.actor->GetProperty()->SetPointSize(point_size * 2.4f);
  m.end_points.actor->GetProperty()->SetRenderPointsAsSpheres(true);
  m.directions.actor->GetProperty()->SetLineWidth(std::max(1.0f, point_size * 0.5f));
}

}  // namespace haptoscope::widgets
