#pragma once
// One database object (METHOD.md §3): surface clouds at two resolutions built by autonomous
// scanning, normals, one FPFH per coarse point, a dense distance field over the fine cloud.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/database/database_params.hpp"
#include "core/features/fpfh.hpp"
#include "core/geometry/distance_field.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::database {

// Wall-clock seconds per build stage (not part of the content hash: they vary between runs).
struct StageTimes {
  double load = 0.0, reach = 0.0, scan = 0.0, merge = 0.0, normals = 0.0, features = 0.0,
         distance_field = 0.0, write = 0.0;
  StageTimes& operator+=(const StageTimes& o);
  [[nodiscard]] double total() const {
    return load + reach + scan + merge + normals + features + distance_field + write;
  }
};

struct ObjectModel {
  geometry::Cloud fine_points;                // voxel leaf fine_leaf (evaluation, ICP, the distance field)
  std::vector<Eigen::Vector3d> fine_normals;  // unit, oriented towards the scanner that saw the point
  geometry::Cloud coarse_points;              // voxel leaf coarse_leaf, one feature per point
  std::vector<Eigen::Vector3d> coarse_normals;
  std::vector<features::Fpfh> features;
  geometry::DistanceField distance_field;
  double coverage = 0.0;   // share of the mesh area within coverage_distance of a fine point
  double reachable = 0.0;  // share of the mesh area that a scanner outside the object can see
  // Share of the reachable area within coverage_distance of a fine point (the coverage target's figure).
  double coverage_of_reachable = 0.0;
  int scan_iterations = 0;
  int scan_hits = 0;
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  // bounding-box sides of the mesh (m)
  double surface_area = 0.0;                         // m^2
  std::size_t triangles = 0;
  StageTimes times;
};

// Reports each stage as it starts ("reachability", "scan", "merge", "normals", "features",
// "distance field").
using StageCallback = std::function<void(const char* stage)>;

// Builds the model of a loaded mesh (object frame). `seed` drives every random stream.
[[nodiscard]] ObjectModel build_object_model(const sim::Mesh& mesh, const DatabaseParams& params,
                                             std::uint64_t seed, const StageCallback& on_stage = {});

}  // namespace haptoscope::database
