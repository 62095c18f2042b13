#include "widgets/scene_object_layers.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/geometry/kd_tree.hpp"
#include "core/sensor/sensor_model.hpp"

namespace haptoscope::widgets {

namespace {

constexpr Rgb kPadColour{150, 152, 168};
constexpr Rgb kFreeSpacePadColour{95, 98, 112};  // pads that only give free space (underwater preset)

// The pads of the step: one quad per sensel in the pad plane (z = 0, the foam base), in the world
// through the believed T_world_sensor; coloured by compression when `images`.
TriangleMesh pad_mesh(const session::Session& session, const session::Step& step, bool images,
                      std::vector<Rgb>& colours) {
  TriangleMesh mesh;
  for (const sensor::TactileImage& image : step.images) {
    const auto layout = std::find_if(session.sensors.begin(), session.sensors.end(),
                                     [&](const sensor::SensorLayout& l) { return l.id == image.sensor_id; });
    if (layout == session.sensors.end()) continue;
    const double hr = 0.5 * layout->pitch_row, hc = 0.5 * layout->pitch_col;
    for (std::size_t j = 0; j < layout->sensel_xy.size(); ++j) {
      const Eigen::Vector2d& c = layout->sensel_xy[j];
      const int base = static_cast<int>(mesh.vertices.size());
      for (const auto& [dx, dy] :
           std::array<std::array<double, 2>, 4>{{{-hr, -hc}, {hr, -hc}, {hr, hc}, {-hr, hc}}})
        mesh.vertices.push_back(image.T_world_sensor * Eigen::Vector3d(c.x() + dx, c.y() + dy, 0.0));
      mesh.triangles.emplace_back(base, base + 1, base + 2);
      mesh.triangles.emplace_back(base, base + 2, base + 3);
      Rgb colour = layout->used_for_contact ? kPadColour : kFreeSpacePadColour;
      if (images && j < image.signals.size()) {
        const double e = sensor::calibrated_signal(*layout, image, static_cast<int>(j));
        colour = viridis(std::clamp(e / layout->e_max, 0.0, 1.0));  // compression share (Eq 3.1)
      }
      colours.insert(colours.end(), 4, colour);
    }
  }
  return mesh;
}

}  // namespace

Rgb residual_colour(double t) {
  static constexpr std::array<std::array<double, 3>, 3> kStops = {
      {{235, 75, 55}, {240, 205, 120}, {85, 140, 215}}};
  if (!std::isfinite(t)) t = 1.0;
  const double x = std::clamp(t, 0.0, 1.0) * 2.0;
  const std::size_t i = x >= 1.0 ? 1 : 0;
  const double f = x - static_cast<double>(i);
  Rgb c{};
  for (std::size_t k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround(kStops[i][k] * (1.0 - f) + kStops[i + 1][k] * f));
  return c;
}

const geometry::KdTree& ContactTree::tree() const {
  if (prebuilt_ != nullptr && prebuilt_->size() == contacts_.size()) return *prebuilt_;
  if (!tree_) tree_.emplace(contacts_);
  return *tree_;
}

std::vector<Rgb> residual_colours(const std::vector<Eigen::Vector3d>& world_points,
                                  const geometry::Cloud& contacts, double range) {
  return residual_colours(world_points, ContactTree(contacts), range);
}

std::vector<Rgb> residual_colours(const std::vector<Eigen::Vector3d>& world_points,
                                  const ContactTree& contacts, double range) {
  std::vector<Rgb> out(world_points.size(), residual_colour(1.0));
  if (contacts.contacts().empty() || range <= 0.0 || world_points.empty()) return out;
  const geometry::KdTree& tree = contacts.tree();
  int hint = -1;
  for (std::size_t i = 0; i < world_points.size(); ++i) {
    const geometry::Neighbour n =
        hint >= 0 ? tree.nearest(world_points[i], hint) : tree.nearest(world_points[i]);
    hint = n.index;
    out[i] = residual_colour(n.distance / range);
  }
  return out;
}

SceneObjectLayers::SceneObjectLayers(vtkRenderer* renderer)
    : hypothesis_(std::make_unique<MeshLayer>(renderer)),
      ghost_(std::make_unique<MeshLayer>(renderer)),
      pads_(std::make_unique<MeshLayer>(renderer)) {}

bool SceneObjectLayers::rebuild(const ViewerModel& model, const recognition::TrackedHypothesis* shown,
                                const SceneSurfaceOptions& options, bool wait_for_meshes,
                                const ContactTree& contacts) {
  status_.clear();
  hypothesis_->clear();
  ghost_->clear();
  pads_->clear();
  const auto& snap = model.current();
  const database::Database* db = model.database();
  const session::Session* session = model.session();
  if (!snap) return true;
  bool complete = true;
  const auto mesh_of = [&](std::size_t object) -> const TriangleMesh* {
    const TriangleMesh* m = cache_.get(*db, model.database_path(), object, wait_for_meshes);
    if (!m && cache_.problem(object).empty()) complete = false;  // still loading
    if (!m && !cache_.problem(object).empty()) status_ = cache_.problem(object);
    return m;
  };
  if (db && shown && shown->hypothesis.object >= 0 &&
      static_cast<std::size_t>(shown->hypothesis.object) < db->objects.size()) {
    if (const TriangleMesh* m = mesh_of(static_cast<std::size_t>(shown->hypothesis.object))) {
      std::vector<Eigen::Vector3d> world(m->vertices.size());
      for (std::size_t i = 0; i < world.size(); ++i)
        world[i] = shown->hypothesis.T_world_object * m->vertices[i];
      hypothesis_->set_mesh(*m, residual_colours(world, contacts, 1e-3 * options.residual_range_mm),
                            kHypothesisColour, shown->hypothesis.T_world_object);
    }
  }
  const session::GroundTruth* truth = model.ground_truth();  // annotated over recorded (issue 7)
  if (db && truth && static_cast<std::size_t>(snap->step) < truth->T_world_object.size()) {
    if (const auto object = db->find(truth->object))
      if (const TriangleMesh* m = mesh_of(*object))
        ghost_->set_mesh(*m, {}, kGroundTruthColour,
                         truth->T_world_object[static_cast<std::size_t>(snap->step)]);
  }
  if (session && static_cast<std::size_t>(snap->step) < session->steps.size()) {
    std::vector<Rgb> colours;
    const TriangleMesh pads =
        pad_mesh(*session, session->steps[static_cast<std::size_t>(snap->step)], options.pad_images, colours);
    pads_->set_mesh(pads, colours, kPadColour);
  }
  return complete;
}

void SceneObjectLayers::apply_style(const SceneSurfaceOptions& options, bool hypothesis_visible) {
  hypothesis_->set_style(1.0f, true);
  ghost_->set_style(std::clamp(options.ghost_opacity, 0.02f, 1.0f), true);
  pads_->set_style(0.9f, !options.pad_images);
  hypothesis_->set_visible(hypothesis_visible && options.mesh);
  ghost_->set_visible(options.ghost);
  pads_->set_visible(options.pads);
}

}  // namespace haptoscope::widgets
