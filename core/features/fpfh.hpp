#pragma once
// Surface normals and FPFH features (METHOD.md §3). PCL stays inside pcl_features.cpp: this header
// and its callers see only Eigen and std types.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::features {

inline constexpr int kFpfhSize = 33;  // 3 x 11 bins (PCL FPFHSignature33)
using Fpfh = std::array<float, kFpfhSize>;

struct FeatureParams {
  double normal_radius = 0.007;   // 7 mm for 12x6 sensors (§6.1.3); the chapter-4 study used 10 mm
  double feature_radius = 0.010;  // 10 mm (§6.1.3); the chapter-4 study used 15 mm
  int threads = 1;                // OpenMP threads of the PCL estimators; 0 = all cores. Results do not
                                  // depend on it (every point is computed independently).
};

// Normals by PCA over the neighbours within normal_radius (PCL NormalEstimationOMP). Each normal is
// flipped towards its viewpoint: viewpoints.size() == points.size() gives one per point (e.g. the
// sensor or scanner position at recording time), a single viewpoint applies to all points, and no
// viewpoint flips every normal away from the cloud's centroid. Points with fewer than 3 neighbours
// get a zero normal. Throws std::invalid_argument for any other viewpoints.size().
[[nodiscard]] std::vector<Eigen::Vector3d> estimate_normals(const geometry::Cloud& points,
                                                            double normal_radius,
                                                            const geometry::Cloud& viewpoints = {},
                                                            int threads = 1);

// FPFH of `query_indices` (all points when empty), in that order, using every point of `points` as
// support (PCL FPFHEstimationOMP, radius search). Points with a zero or non-finite normal are not
// used as support, and a query point without a valid normal or without neighbours gets an all-zero
// histogram. Throws std::invalid_argument if normals.size() != points.size() or an index is out of range.
[[nodiscard]] std::vector<Fpfh> compute_fpfh(const geometry::Cloud& points,
                                             const std::vector<Eigen::Vector3d>& normals,
                                             double feature_radius,
                                             const std::vector<int>& query_indices = {}, int threads = 1);

// Normals then FPFH with `params` (flip as in estimate_normals).
[[nodiscard]] std::vector<Fpfh> compute_fpfh(const geometry::Cloud& points, const FeatureParams& params,
                                             const geometry::Cloud& viewpoints = {},
                                             const std::vector<int>& query_indices = {});

[[nodiscard]] double feature_distance(const Fpfh& a, const Fpfh& b);  // Euclidean

}  // namespace haptoscope::features
