// The only translation unit of the project that includes PCL feature headers (DESIGN.md: one PCL
// features TU costs 20-30 s and ~1.2 GB to compile). Implements core/features/fpfh.hpp.
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/features/fpfh.hpp"

namespace haptoscope::features {

namespace {

using PointCloud = pcl::PointCloud<pcl::PointXYZ>;
using NormalCloud = pcl::PointCloud<pcl::Normal>;

unsigned pcl_threads(int threads) { return threads <= 0 ? 0u : static_cast<unsigned>(threads); }

bool valid_normal(const Eigen::Vector3d& n) { return n.allFinite() && n.squaredNorm() > 0.0; }

// Points whose normal is invalid become NaN so that PCL's search skips them as support.
PointCloud::Ptr to_pcl(const geometry::Cloud& points, const std::vector<Eigen::Vector3d>* normals = nullptr) {
  auto cloud = std::make_shared<PointCloud>();
  cloud->resize(points.size());
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  bool dense = true;
  for (std::size_t i = 0; i < points.size(); ++i) {
    pcl::PointXYZ& q = (*cloud)[i];
    if (normals != nullptr && !valid_normal((*normals)[i])) {
      q.x = q.y = q.z = kNaN;
      dense = false;
    } else {
      q.x = static_cast<float>(points[i].x());
      q.y = static_cast<float>(points[i].y());
      q.z = static_cast<float>(points[i].z());
    }
  }
  cloud->is_dense = dense;
  return cloud;
}

}  // namespace

std::vector<Eigen::Vector3d> estimate_normals(const geometry::Cloud& points, double normal_radius,
                                              const geometry::Cloud& viewpoints, int threads) {
  if (!viewpoints.empty() && viewpoints.size() != 1 && viewpoints.size() != points.size()) {
    throw std::invalid_argument("estimate_normals: " + std::to_string(viewpoints.size()) +
                                " viewpoints for " + std::to_string(points.size()) +
                                " points (expected 0, 1 or one per point)");
  }
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());
  if (points.empty()) return normals;

  const PointCloud::Ptr cloud = to_pcl(points);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimator(pcl_threads(threads));
  estimator.setInputCloud(cloud);
  estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimator.setRadiusSearch(normal_radius);
  NormalCloud out;
  estimator.compute(out);

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());

  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3d n(out[i].normal_x, out[i].normal_y, out[i].normal_z);
    if (!n.allFinite() || n.squaredNorm() == 0.0) continue;  // fewer than 3 neighbours: stays zero
    n.normalize();
    // Towards the viewpoint, or away from the centroid.
    const Eigen::Vector3d towards = viewpoints.empty()       ? Eigen::Vector3d(points[i] - centroid)
                                    : viewpoints.size() == 1 ? Eigen::Vector3d(viewpoints[0] - points[i])
                                                             : Eigen::Vector3d(viewpoints[i] - points[i]);
    if (n.dot(towards) < 0.0) n = -n;
    normals[i] = n;
  }
  return normals;
}

std::vector<Fpfh> compute_fpfh(const geometry::Cloud& points, const std::vector<Eigen::Vector3d>& normals,
                               double feature_radius, const std::vector<int>& query_indices, int threads) {
  if (normals.size() != points.size()) {
    throw std::invalid_argument("compute_fpfh: " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(points.size()) + " points");
  }
  for (int i : query_indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= points.size()) {
      throw std::invalid_argument("compute_fpfh: query index " + std::to_string(i) + " outside [0, " +
                                  std::to_string(points.size()) + ")");
    }
  }
  const std::size_t n_out = query_indices.empty() ? points.size() : query_indices.size();
  std::vector<Fpfh> features(n_out);
  for (Fpfh& f : features) f.fill(0.0f);
  if (points.empty() || n_out == 0) return features;

  const PointCloud::Ptr cloud = to_pcl(points, &normals);
  auto pcl_normals = std::make_shared<NormalCloud>();
  pcl_normals->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3f n = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    if (valid_normal(normals[i])) n = normals[i].normalized().cast<float>();
    (*pcl_normals)[i].normal_x = n.x();
    (*pcl_normals)[i].normal_y = n.y();
    (*pcl_normals)[i].normal_z = n.z();
  }

  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> estimator(pcl_threads(threads));
  estimator.setInputCloud(cloud);  // surface = input: every point is support
  estimator.setInputNormals(pcl_normals);
  estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimator.setRadiusSearch(feature_radius);
  if (!query_indices.empty()) {
    estimator.setIndices(std::make_shared<pcl::Indices>(query_indices.begin(), query_indices.end()));
  }
  pcl::PointCloud<pcl::FPFHSignature33> out;
  estimator.compute(out);
  if (out.size() != n_out) return features;  // PCL refused the input (e.g. no finite point): all zero

  for (std::size_t i = 0; i < n_out; ++i) {
    const float* h = out[i].histogram;
    bool finite = true;
    for (int d = 0; d < kFpfhSize; ++d) finite = finite && std::isfinite(h[d]);
    if (!finite) continue;  // no neighbours / no valid normal: stays zero
    for (int d = 0; d < kFpfhSize; ++d) features[i][static_cast<std::size_t>(d)] = h[d];
  }
  return features;
}

}  // namespace haptoscope::features
