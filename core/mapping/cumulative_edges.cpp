#include "core/mapping/cumulative_edges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/voxel_grid.hpp"

namespace haptoscope::mapping {

namespace {

double point_cloud_distance(const Eigen::Vector3d& p, const geometry::Cloud& cloud) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& q : cloud) best = std::min(best, (p - q).squaredNorm());
  return std::sqrt(best);
}

// Two end points describe the same end (seen twice) when they are close and point the same way.
bool same_end(const CumulativeEndPoint& a, const CumulativeEndPoint& b, double distance) {
  return (a.position - b.position).norm() < distance && a.direction.dot(b.direction) > 0.5;
}

struct Member {
  const geometry::Cloud* points;
  const std::vector<CumulativeEndPoint>* end_points;
};

}  // namespace

bool CumulativeEdge::has_unexplored_end() const {
  return std::any_of(end_points.begin(), end_points.end(), [](const auto& e) { return !e.explored; });
}

double cloud_distance(const geometry::Cloud& a, const geometry::Cloud& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : a)
    for (const Eigen::Vector3d& q : b) best = std::min(best, (p - q).squaredNorm());
  return std::sqrt(best);
}

CumulativeEdges::CumulativeEdges(CumulativeEdgeParams params) : params_(params) {}

const CumulativeEdge* CumulativeEdges::find(int id) const {
  for (const CumulativeEdge& e : edges_)
    if (e.id == id) return &e;
  return nullptr;
}

int CumulativeEdges::resolve(int id) const {
  if (id < 0 || id >= static_cast<int>(merged_into_.size())) return -1;
  while (merged_into_[static_cast<std::size_t>(id)] != id) id = merged_into_[static_cast<std::size_t>(id)];
  return id;
}

bool CumulativeEdges::mark_explored(int id, std::size_t index) {
  for (CumulativeEdge& e : edges_) {
    if (e.id != id) continue;
    if (index >= e.end_points.size()) return false;
    e.end_points[index].explored = true;
    return true;
  }
  return false;
}

std::vector<int> CumulativeEdges::add(const std::vector<sensor::TactileEdge3d>& edges, int step) {
  std::vector<int> changed;
  const double reach = params_.merge_distance;
  for (const sensor::TactileEdge3d& input : edges) {
    if (input.points.empty()) continue;
    std::vector<CumulativeEndPoint> input_ends;
    for (const sensor::EdgeEndPoint3d& e : input.end_points)
      input_ends.push_back(
          CumulativeEndPoint{e.position, e.direction.normalized(), false, e.on_border, step});

    // The group: every cumulative edge within reach of the new edge (§8.3), plus the new edge.
    std::vector<std::size_t> group;
    for (std::size_t i = 0; i < edges_.size(); ++i)
      if (cloud_distance(input.points, edges_[i].points) < reach) group.push_back(i);
    std::vector<Member> members;
    for (std::size_t i : group) members.push_back(Member{&edges_[i].points, &edges_[i].end_points});
    members.push_back(Member{&input.points, &input_ends});

    // End points: one through which the members connect (it lies on another member's points) is
    // removed, unless that member has the same end there (the end was seen again): then it is kept
    // once, explored if either was.
    std::vector<CumulativeEndPoint> ends;
    for (std::size_t m = 0; m < members.size(); ++m) {
      for (const CumulativeEndPoint& end : *members[m].end_points) {
        bool connection = false;
        bool duplicate = false;
        for (std::size_t o = 0; o < members.size() && !connection; ++o) {
          if (o == m || point_cloud_distance(end.position, *members[o].points) >= reach) continue;
          const auto& others = *members[o].end_points;
          const bool seen_again = std::any_of(others.begin(), others.end(), [&](const CumulativeEndPoint& x) {
            return same_end(x, end, reach);
          });
          if (!seen_again) connection = true;
        }
        if (connection) continue;
        for (CumulativeEndPoint& kept : ends) {
          if (same_end(kept, end, reach)) {
            kept.explored = kept.explored || end.explored;
            kept.on_border = kept.on_border || end.on_border;
            duplicate = true;
          }
        }
        if (!duplicate) ends.push_back(end);
      }
    }

    geometry::Cloud points = input.points;
    int first_step = step;
    int observations = 1;
    for (std::size_t i : group) {
      points.insert(points.end(), edges_[i].points.begin(), edges_[i].points.end());
      first_step = std::min(first_step, edges_[i].first_step);
      observations += edges_[i].observations;
    }

    CumulativeEdge merged;
    merged.points = geometry::voxel_grid_filter(points, params_.point_leaf);
    merged.end_points = std::move(ends);
    merged.first_step = first_step;
    merged.last_step = step;
    merged.observations = observations;
    if (group.empty()) {
      merged.id = static_cast<int>(merged_into_.size());
      merged_into_.push_back(merged.id);
      edges_.push_back(std::move(merged));
      changed.push_back(edges_.back().id);
      continue;
    }
    merged.id = edges_[group.front()].id;  // edges_ is in ascending id order: the oldest
    for (std::size_t k = 1; k < group.size(); ++k) {
      const int gone = edges_[group[k]].id;
      merged_into_[static_cast<std::size_t>(gone)] = merged.id;
      changed.erase(std::remove(changed.begin(), changed.end(), gone), changed.end());
    }
    edges_[group.front()] = std::move(merged);
    for (std::size_t k = group.size(); k-- > 1;) edges_.erase(edges_.begin() + static_cast<long>(group[k]));
    changed.push_back(edges_[group.front()].id);
  }
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

}  // namespace haptoscope::mapping
