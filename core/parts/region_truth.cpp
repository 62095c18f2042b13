#include "core/parts/region_truth.hpp"

#include <algorithm>

namespace haptoscope::parts {

double part_pose_error(const PartDatabase& parts, int part, const geometry::Pose& T_a,
                       const geometry::Pose& T_b, int stride) {
  const auto& model = parts.parts.objects[static_cast<std::size_t>(part)].model;
  if (model.fine_points.empty()) return 0.0;
  const geometry::Pose T_ba = T_b.inverse(Eigen::Isometry) * T_a;
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < model.fine_points.size(); i += static_cast<std::size_t>(std::max(stride, 1))) {
    const Eigen::Vector3d q = T_ba * model.fine_points[i];
    // Beyond the field's box distance() is a lower bound; the k-d tree is exact everywhere.
    sum += model.distance_field.contains(q)
               ? model.distance_field.distance(q)
               : parts.parts.objects[static_cast<std::size_t>(part)].fine_tree.nearest(q).distance;
    ++n;
  }
  return sum / n;
}

RegionTruth region_truth(const geometry::Cloud& region_points, const std::vector<PartMatch>& matches,
                         const PartDatabase& parts, int true_object, const geometry::Pose& T_world_object,
                         double distance) {
  RegionTruth out;
  if (true_object < 0 || static_cast<std::size_t>(true_object) >= parts.of_object.size() ||
      region_points.empty())
    return out;
  std::vector<char> on_object(region_points.size(), 0);
  int best_count = 0;
  for (int part : parts.of_object[static_cast<std::size_t>(true_object)]) {
    const geometry::Pose T_part_world =
        (T_world_object * parts.info[static_cast<std::size_t>(part)].T_object_part).inverse(Eigen::Isometry);
    const auto& tree = parts.parts.objects[static_cast<std::size_t>(part)].fine_tree;
    int count = 0;
    for (std::size_t i = 0; i < region_points.size(); ++i)
      if (tree.nearest(T_part_world * region_points[i]).distance <= distance) {
        ++count;
        on_object[i] = 1;
      }
    if (count > best_count) {
      best_count = count;
      out.part = part;
    }
  }
  const auto n = static_cast<double>(region_points.size());
  out.share = best_count / n;
  out.object_share = static_cast<double>(std::count(on_object.begin(), on_object.end(), 1)) / n;
  if (out.part < 0) return out;
  for (std::size_t i = 0; i < matches.size(); ++i)
    if (matches[i].part == out.part) {
      out.rank = static_cast<int>(i);
      out.pose_error_m =
          part_pose_error(parts, out.part, matches[i].T_world_part,
                          T_world_object * parts.info[static_cast<std::size_t>(out.part)].T_object_part);
      break;
    }
  return out;
}

}  // namespace haptoscope::parts
