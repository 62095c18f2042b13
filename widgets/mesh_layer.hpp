#pragma once
// One triangle-mesh layer of a VtkView: triangles with one colour per vertex (or one colour for all),
// opacity, lighting, visibility. set_mesh() replaces the data (call it when the snapshot changes, not
// every frame). Used for the hypothesis's object, the ground-truth ghost and the sensor pads.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/geometry/pose.hpp"
#include "widgets/colormap.hpp"

class vtkRenderer;

namespace haptoscope::widgets {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
};

class MeshLayer {
 public:
  explicit MeshLayer(vtkRenderer* renderer);
  ~MeshLayer();
  MeshLayer(const MeshLayer&) = delete;
  MeshLayer& operator=(const MeshLayer&) = delete;

  // colours: one per vertex, or empty to use `uniform`. T maps the vertices into the world.
  void set_mesh(const TriangleMesh& mesh, const std::vector<Rgb>& colours, Rgb uniform,
                const geometry::Pose& T = geometry::Pose::Identity());
  void clear();
  void set_style(float opacity, bool lighting);
  void set_visible(bool visible);
  [[nodiscard]] std::size_t triangles() const { return triangles_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t triangles_ = 0;
};

}  // namespace haptoscope::widgets
