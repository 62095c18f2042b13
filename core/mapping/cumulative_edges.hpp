#pragma once
// Cumulative 3-D edges (METHOD.md §8, thesis §8.3): every edge seen in a Tactile Image joins the
// cumulative edges it comes close to; several cumulative edges within reach of one new edge merge
// into one; end points through which edges connect are removed; every end point carries an
// "explored" flag for edge following (§8.4). Each independent cumulative edge will later define a
// region / object part (§9).
//
// Plain values for the viewer and the explorer; ids are stable: an edge keeps its id while it grows,
// and a merge keeps the smallest (oldest) id of the merged edges; merged ids are never reused.

#include <vector>

#include "core/geometry/pose.hpp"
#include "core/sensor/tactile_edges.hpp"

namespace haptoscope::mapping {

struct CumulativeEdgeParams {
  double merge_distance = 0.004;  // m: a new edge joins a cumulative edge when any of its points is
                                  // closer than this to any of that edge's points (§8.3 "preset
                                  // threshold"; not given in the thesis: ~1.5 hi-res sensel pitches)
  double point_leaf = 0.002;      // m: voxel-grid leaf of each cumulative edge's points
};

struct CumulativeEndPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // world
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // world unit vector the edge propagates along
  bool explored = false;   // set when the explorer has tried to follow the edge along this end point
  bool on_border = false;  // seen at the border of its Tactile Image (the edge likely continues)
  int step = 0;            // step the end point was observed at
};

struct CumulativeEdge {
  int id = 0;
  geometry::Cloud points;  // world, voxel-filtered with point_leaf
  std::vector<CumulativeEndPoint> end_points;
  int first_step = 0;
  int last_step = 0;
  int observations = 0;  // Tactile-Image edges merged into it

  [[nodiscard]] bool has_unexplored_end() const;
};

class CumulativeEdges {
 public:
  explicit CumulativeEdges(CumulativeEdgeParams params = {});

  // Adds the edges of one Tactile Image (world frame, sensor::edges_to_world) observed at `step`.
  // For each new edge: the cumulative edges with a point closer than merge_distance to one of its
  // points are grouped with it; the group becomes one edge with the smallest id (a new id when the
  // group is only the new edge). An end point of a group member lying within merge_distance of the
  // points of another member is a connection and is removed, unless that member has an end point of
  // its own there pointing the same way (the same end seen again: kept once, explored if either was);
  // the other end points are kept (union).
  // Returns the ids of the cumulative edges that changed, ascending.
  std::vector<int> add(const std::vector<sensor::TactileEdge3d>& edges, int step);

  [[nodiscard]] const std::vector<CumulativeEdge>& edges() const { return edges_; }  // ascending id
  [[nodiscard]] const CumulativeEdge* find(int id) const;                            // nullptr if none
  // Where the edge with id `merged` went (itself while it exists); -1 for an id never issued.
  [[nodiscard]] int resolve(int id) const;

  // Sets the explored flag of end point `index` of edge `id`; false when there is no such end point.
  bool mark_explored(int id, std::size_t index);

  [[nodiscard]] const CumulativeEdgeParams& params() const { return params_; }

 private:
  CumulativeEdgeParams params_;
  std::vector<CumulativeEdge> edges_;
  std::vector<int> merged_into_;  // per issued id: the id it was merged into (itself if alive)
};

// Smallest distance between a point of `a` and a point of `b` (infinity when one is empty).
[[nodiscard]] double cloud_distance(const geometry::Cloud& a, const geometry::Cloud& b);

}  // namespace haptoscope::mapping
