#pragma once
// The 3-D Scene's surface layers (issue 5 §2): the shown hypothesis's object as a mesh at its pose,
// coloured by the distance of each vertex to the contact cloud (residual); the ground-truth object as
// a translucent ghost mesh; the sensor pads of the step at their believed poses, optionally showing
// their Tactile Images (compression, viridis). Meshes come from the ObjectMeshCache (loaded once, in
// the background; headless renders wait).

#include <memory>
#include <optional>
#include <string>

#include "core/geometry/kd_tree.hpp"
#include "core/geometry/pose.hpp"
#include "widgets/mesh_layer.hpp"
#include "widgets/object_mesh_cache.hpp"
#include "widgets/viewer_model.hpp"

class vtkRenderer;

namespace haptoscope::widgets {

// Residual colour ramp, t = distance / range in [0, 1]: red (on a contact) - sand - blue (far).
[[nodiscard]] Rgb residual_colour(double t);

// The contact cloud's k-d tree: the snapshot's own (built in the engine's worker), else built on first
// use, so one build serves every residual colouring of a snapshot (the mesh and the points of the
// shown hypothesis). `contacts` and `prebuilt` (a tree over `contacts`) must outlive it.
class ContactTree {
 public:
  explicit ContactTree(const geometry::Cloud& contacts, const geometry::KdTree* prebuilt = nullptr)
      : contacts_(contacts), prebuilt_(prebuilt) {}
  [[nodiscard]] const geometry::Cloud& contacts() const { return contacts_; }
  [[nodiscard]] const geometry::KdTree& tree() const;
  [[nodiscard]] bool built_here() const { return tree_.has_value(); }  // not prebuilt

 private:
  const geometry::Cloud& contacts_;
  const geometry::KdTree* prebuilt_;
  mutable std::optional<geometry::KdTree> tree_;
};

// Per point, the residual colour of its distance (m) to the nearest contact point; `range` is the
// distance that maps to the far end. All far colour when there are no contacts.
[[nodiscard]] std::vector<Rgb> residual_colours(const std::vector<Eigen::Vector3d>& world_points,
                                                const ContactTree& contacts, double range);
[[nodiscard]] std::vector<Rgb> residual_colours(const std::vector<Eigen::Vector3d>& world_points,
                                                const geometry::Cloud& contacts, double range);

struct SceneSurfaceOptions {
  bool mesh = true;         // the hypothesis's object as a mesh
  bool ghost = false;       // the ground-truth object as a ghost mesh
  bool pads = true;         // the step's sensor pads at their believed poses
  bool pad_images = false;  // the pads show their Tactile Images
  float residual_range_mm = 10.0f;
  float ghost_opacity = 0.25f;
};

class SceneObjectLayers {
 public:
  explicit SceneObjectLayers(vtkRenderer* renderer);
  // Rebuilds every layer for the snapshot (the model's current one) and the shown hypothesis;
  // `contacts` is the snapshot's contact cloud. Returns false when a mesh is still loading (call
  // again on a later frame).
  bool rebuild(const ViewerModel& model, const recognition::TrackedHypothesis* shown,
               const SceneSurfaceOptions& options, bool wait_for_meshes, const ContactTree& contacts);
  void apply_style(const SceneSurfaceOptions& options, bool hypothesis_visible);
  [[nodiscard]] const std::string& status() const { return status_; }  // why a mesh is missing
  [[nodiscard]] bool has_hypothesis() const { return hypothesis_->triangles() > 0; }
  [[nodiscard]] bool has_ghost() const { return ghost_->triangles() > 0; }
  [[nodiscard]] ObjectMeshCache& cache() { return cache_; }

 private:
  std::unique_ptr<MeshLayer> hypothesis_, ghost_, pads_;
  ObjectMeshCache cache_;
  std::string status_;
};

}  // namespace haptoscope::widgets
