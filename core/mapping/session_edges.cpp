#include "core/mapping/session_edges.hpp"

#include <cmath>

#include "core/geometry/kd_tree.hpp"

namespace haptoscope::mapping {

CumulativeEdges cumulative_edges_of(const std::vector<session::Step>& steps,
                                    const std::vector<session::SensorLayout>& sensors,
                                    const sensor::EdgeDetectionParams& detection,
                                    const CumulativeEdgeParams& params, int up_to_step) {
  CumulativeEdges edges(params);
  sensor::SensorModelParams model;
  model.contact_threshold = detection.contact_threshold;
  for (const session::Step& step : steps) {
    if (up_to_step >= 0 && step.index > up_to_step) break;
    for (const sensor::TactileImage& image : step.images) {
      const session::SensorLayout* layout = nullptr;
      for (const auto& l : sensors)
        if (l.id == image.sensor_id) layout = &l;
      if (layout == nullptr || !layout->used_for_contact) continue;
      const auto edges2 = sensor::detect_edges(image, *layout, detection);
      edges.add(sensor::edges_to_world(edges2, image, *layout, model), step.index);
    }
  }
  return edges;
}

double covered_length_share(const std::vector<Segment>& segments, const geometry::Cloud& points,
                            double tolerance, double spacing) {
  const geometry::KdTree tree(points);
  double total = 0.0, covered = 0.0;
  for (const Segment& s : segments) {
    const double length = (s.b - s.a).norm();
    if (!(length > 0.0)) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
    const double piece = length / n;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = s.a + (s.b - s.a) * ((i + 0.5) / n);  // sample at the piece's middle
      total += piece;
      if (!tree.empty() && tree.nearest(p).distance <= tolerance) covered += piece;
    }
  }
  return total > 0.0 ? covered / total : 0.0;
}

std::vector<Segment> box_edges(const Eigen::Vector3d& size, const geometry::Pose& T) {
  const Eigen::Vector3d h = size / 2.0;
  auto corner = [&](int i) {
    return Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  };
  std::vector<Segment> out;
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) out.push_back(Segment{T * corner(i), T * corner(i | bit)});
  return out;
}

}  // namespace haptoscope::mapping
