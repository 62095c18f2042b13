#include "core/parts/regions.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/kd_tree.hpp"

namespace haptoscope::parts {

const char* to_string(RegionStatus status) {
  switch (status) {
    case RegionStatus::new_region:
      return "new";
    case RegionStatus::modified:
      return "modified";
    case RegionStatus::unchanged:
      return "unchanged";
    case RegionStatus::merged:
      return "merged";
    case RegionStatus::deleted:
      return "deleted";
  }
  return "?";
}

std::vector<int> segment_region_indices(const geometry::Cloud& edge_points, const geometry::Cloud& cloud,
                                        double distance) {
  std::vector<int> out;
  if (edge_points.empty()) return out;
  const geometry::KdTree tree(edge_points);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (tree.nearest(cloud[i]).distance <= distance) out.push_back(static_cast<int>(i));
  return out;
}

geometry::Cloud segment_region(const geometry::Cloud& edge_points, const geometry::Cloud& cloud,
                               double distance) {
  geometry::Cloud out;
  for (int i : segment_region_indices(edge_points, cloud, distance))
    out.push_back(cloud[static_cast<std::size_t>(i)]);
  return out;
}

std::vector<Region> RegionTracker::update(const mapping::CumulativeEdges& edges,
                                          const geometry::Cloud& cumulative_cloud,
                                          const std::vector<features::Fpfh>* cumulative_features,
                                          const std::vector<Eigen::Vector3d>* cumulative_normals) {
  const bool with_normals =
      cumulative_normals != nullptr && cumulative_normals->size() == cumulative_cloud.size();
  const bool with_features =
      cumulative_features != nullptr && cumulative_features->size() == cumulative_cloud.size();
  std::vector<Region> alive;
  for (const mapping::CumulativeEdge& e : edges.edges()) {
    if (static_cast<int>(e.points.size()) < params_.min_edge_points) continue;
    Region r;
    r.id = e.id;
    r.edge_points = e.points;
    for (int i : segment_region_indices(e.points, cumulative_cloud, params_.region_distance)) {
      r.points.push_back(cumulative_cloud[static_cast<std::size_t>(i)]);
      if (with_features) r.features.push_back((*cumulative_features)[static_cast<std::size_t>(i)]);
      if (with_normals) r.normals.push_back((*cumulative_normals)[static_cast<std::size_t>(i)]);
    }
    if (static_cast<int>(r.points.size()) < params_.min_region_points) continue;
    alive.push_back(std::move(r));
  }
  const auto previous_count = [&](int id) -> int {
    for (const auto& [pid, n] : previous_)
      if (pid == id) return n;
    return -1;
  };
  std::vector<Region> deleted;
  for (const auto& [pid, n] : previous_) {
    const int now = edges.resolve(pid);
    const bool still = std::any_of(alive.begin(), alive.end(), [&](const Region& r) { return r.id == pid; });
    if (still) continue;
    Region d;
    d.id = pid;
    d.status = RegionStatus::deleted;
    d.previous_points = n;
    d.merged_into = now != pid ? now : -1;
    deleted.push_back(std::move(d));
  }
  for (Region& r : alive) {
    const int before = previous_count(r.id);
    for (const Region& d : deleted)
      if (d.merged_into == r.id) r.merged_from.push_back(d.id);
    r.previous_points = std::max(before, 0);
    if (!r.merged_from.empty())
      r.status = RegionStatus::merged;
    else if (before < 0)
      r.status = RegionStatus::new_region;
    else if (std::abs(static_cast<double>(r.points.size()) - before) >
             params_.modified_share * std::max(before, 1))
      r.status = RegionStatus::modified;
    else
      r.status = RegionStatus::unchanged;
  }
  previous_.clear();
  for (const Region& r : alive) previous_.emplace_back(r.id, static_cast<int>(r.points.size()));
  for (Region& d : deleted) alive.push_back(std::move(d));
  return alive;
}

}  // namespace haptoscope::parts
