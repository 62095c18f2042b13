#include "core/recognition/step_offsets.hpp"

#include <Eigen/Cholesky>

namespace haptoscope::recognition {

std::vector<Eigen::Vector3d> estimate_step_offsets(std::span<const geometry::Vec3> contact_world,
                                                   std::span<const int> point_group, int groups,
                                                   const geometry::KdTree& object_tree,
                                                   std::span<const Eigen::Vector3d> object_normals,
                                                   const geometry::Pose& T_world_object,
                                                   const StepOffsetParams& params) {
  const auto G = static_cast<std::size_t>(std::max(0, groups));
  std::vector<Eigen::Vector3d> offsets(G, Eigen::Vector3d::Zero());
  if (G == 0 || point_group.size() != contact_world.size() || object_tree.empty() ||
      object_normals.size() != object_tree.size() || !(params.sigma_eef > 0.0) || !(params.sigma_point > 0.0))
    return offsets;

  // Object frame: the prior is isotropic, so an offset o' there is R^T o in the world.
  const geometry::Pose T_object_world = T_world_object.inverse(Eigen::Isometry);
  const Eigen::Matrix3d R = T_world_object.linear();

  // The points each step's offset is fitted on: every stride-th point of the step (cloud order).
  std::vector<int> count(G, 0), seen(G, 0);
  for (const int grp : point_group)
    if (grp >= 0 && static_cast<std::size_t>(grp) < G) ++count[static_cast<std::size_t>(grp)];
  std::vector<int> used;
  used.reserve(contact_world.size());
  for (std::size_t i = 0; i < point_group.size(); ++i) {
    const int grp = point_group[i];
    if (grp < 0 || static_cast<std::size_t>(grp) >= G) continue;
    const auto k = static_cast<std::size_t>(grp);
    const int m = params.max_points_per_step;
    const int stride = m > 0 ? (count[k] + m - 1) / m : 1;
    if (seen[k]++ % stride == 0) used.push_back(static_cast<int>(i));
  }

  const double prior = (params.sigma_point * params.sigma_point) / (params.sigma_eef * params.sigma_eef);
  const double max_d = params.max_correspondence_distance;
  const geometry::Cloud& model = object_tree.points();
  geometry::Cloud p;  // the used points in the object frame
  p.reserve(used.size());
  for (const int i : used) p.push_back(T_object_world * contact_world[static_cast<std::size_t>(i)]);
  std::vector<int> hints(p.size(), -1);
  std::vector<Eigen::Vector3d> o(G, Eigen::Vector3d::Zero());  // object frame
  std::vector<Eigen::Matrix3d> H(G);
  std::vector<Eigen::Vector3d> g(G);
  for (int it = 0; it < params.iterations; ++it) {
    for (std::size_t k = 0; k < G; ++k) {
      H[k] = prior * Eigen::Matrix3d::Identity();  // sigma_point^2 times the MAP normal equations
      g[k].setZero();
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto k = static_cast<std::size_t>(point_group[static_cast<std::size_t>(used[i])]);
      const geometry::Vec3 s = p[i] + o[k];
      // Bounded search: a pair beyond max_correspondence_distance is dropped anyway (as icp.cpp).
      const geometry::Neighbour nb = object_tree.nearest_within(s, max_d, hints[i]);
      if (nb.index < 0) continue;
      hints[i] = nb.index;
      const Eigen::Vector3d& n = object_normals[static_cast<std::size_t>(nb.index)];
      const Eigen::Matrix3d nn = n * n.transpose();
      H[k] += nn;
      g[k] += nn * (model[static_cast<std::size_t>(nb.index)] - p[i]);
    }
    for (std::size_t k = 0; k < G; ++k) o[k] = H[k].ldlt().solve(g[k]);
  }
  for (std::size_t k = 0; k < G; ++k) offsets[k] = R * o[k];
  return offsets;
}

geometry::Cloud apply_step_offsets(std::span<const geometry::Vec3> contact_world,
                                   std::span<const int> point_group,
                                   std::span<const Eigen::Vector3d> offsets) {
  geometry::Cloud out(contact_world.begin(), contact_world.end());
  if (point_group.size() != contact_world.size()) return out;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int grp = point_group[i];
    if (grp >= 0 && static_cast<std::size_t>(grp) < offsets.size())
      out[i] += offsets[static_cast<std::size_t>(grp)];
  }
  return out;
}

void PointSteps::update(std::size_t cloud_size, int step) {
  if (cloud_size < steps_.size()) {
    steps_.clear();
    group_.clear();
    groups_ = 0;
  }
  if (cloud_size == steps_.size()) return;
  const int group = groups_++;
  steps_.resize(cloud_size, step);
  group_.resize(cloud_size, group);
}

}  // namespace haptoscope::recognition
