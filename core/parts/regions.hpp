#pragma once
// Regions (thesis §9.3.1, §9.3.2): each independent cumulative edge is a region with the edge's id;
// its input cloud is segmented from PC_cum (the points within region_distance of the edge's points,
// k-d tree). Before the region filters update, every region gets a status against the previous
// update: New (a new id), Modified (its point count changed by more than modified_share), Unchanged,
// Merged (an alive region that absorbed others: CumulativeEdges::resolve of a previous id names it),
// Deleted (a previous region whose edge was merged into another).

#include <vector>

#include "core/features/fpfh.hpp"
#include "core/geometry/pose.hpp"
#include "core/mapping/cumulative_edges.hpp"
#include "core/parts/part_params.hpp"

namespace haptoscope::parts {

enum class RegionStatus { new_region, modified, unchanged, merged, deleted };
[[nodiscard]] const char* to_string(RegionStatus status);  // "new", "modified", ...

struct Region {
  int id = -1;  // the cumulative edge id (stable; a merge keeps the oldest id)
  RegionStatus status = RegionStatus::new_region;
  geometry::Cloud edge_points;           // the edge's (sparsely filtered) points
  geometry::Cloud points;                // the segmented input cloud (PC_cum points)
  std::vector<features::Fpfh> features;  // per point: its PC_cum feature, when update() was given them
  std::vector<Eigen::Vector3d> normals;  // per point: its PC_cum pad normal, when update() was given them
  int previous_points = 0;               // point count at the previous update (0 when New)
  std::vector<int> merged_from;          // Merged: the Deleted region ids it absorbed
  int merged_into = -1;                  // Deleted: the region id it went into
};

// The points of `cloud` within `distance` of a point of `edge_points`.
[[nodiscard]] geometry::Cloud segment_region(const geometry::Cloud& edge_points, const geometry::Cloud& cloud,
                                             double distance);
// Their indices in `cloud`, ascending.
[[nodiscard]] std::vector<int> segment_region_indices(const geometry::Cloud& edge_points,
                                                      const geometry::Cloud& cloud, double distance);

class RegionTracker {
 public:
  explicit RegionTracker(RegionParams params = {}) : params_(params) {}

  // The regions of this update with their statuses (alive regions ascending by id, then the
  // Deleted ones ascending). Edges with fewer than min_edge_points points, or whose segmented cloud
  // has fewer than min_region_points, are no region (yet).
  // `cumulative_features` (one per cumulative point, e.g. the Tactile-Image features of §9.1, or
  // nullptr) fills Region::features; `cumulative_normals` (one per cumulative point: the pads' normals,
  // mapping::StepMaps, or nullptr) fills Region::normals.
  std::vector<Region> update(const mapping::CumulativeEdges& edges, const geometry::Cloud& cumulative_cloud,
                             const std::vector<features::Fpfh>* cumulative_features = nullptr,
                             const std::vector<Eigen::Vector3d>* cumulative_normals = nullptr);

 private:
  RegionParams params_;
  std::vector<std::pair<int, int>> previous_;  // (id, point count) of the last update's alive regions
};

}  // namespace haptoscope::parts
