// PFH, SHOT and Spin Images through PCL (implements core/features/descriptors.hpp). With
// pcl_features.cpp, the only translation units that include PCL feature headers (DESIGN.md).
#include <pcl/features/pfh.h>
#include <pcl/features/shot_omp.h>
#include <pcl/features/spin_image.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/features/descriptors.hpp"

namespace haptoscope::features {

namespace {

using PointCloud = pcl::PointCloud<pcl::PointXYZ>;
using NormalCloud = pcl::PointCloud<pcl::Normal>;
using SpinImage = pcl::Histogram<kSpinImageSize>;

static_assert(sizeof(pcl::PFHSignature125::histogram) / sizeof(float) == kPfhSize);
static_assert(sizeof(pcl::SHOT352::descriptor) / sizeof(float) == kShotSize);
static_assert((kSpinImageWidth + 1) * (2 * kSpinImageWidth + 1) == kSpinImageSize);

unsigned pcl_threads(int threads) { return threads <= 0 ? 0u : static_cast<unsigned>(threads); }

bool valid_normal(const Eigen::Vector3d& n) { return n.allFinite() && n.squaredNorm() > 0.0; }

// Points whose normal is invalid become NaN (PCL's search skips them as support) and get a NaN normal.
struct PclInput {
  PointCloud::Ptr points = std::make_shared<PointCloud>();
  NormalCloud::Ptr normals = std::make_shared<NormalCloud>();
};

PclInput to_pcl(const geometry::Cloud& points, const std::vector<Eigen::Vector3d>& normals) {
  PclInput in;
  in.points->resize(points.size());
  in.normals->resize(points.size());
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  bool dense = true;
  for (std::size_t i = 0; i < points.size(); ++i) {
    pcl::PointXYZ& q = (*in.points)[i];
    pcl::Normal& m = (*in.normals)[i];
    if (!valid_normal(normals[i])) {
      q.x = q.y = q.z = kNaN;
      m.normal_x = m.normal_y = m.normal_z = kNaN;
      dense = false;
      continue;
    }
    q.x = static_cast<float>(points[i].x());
    q.y = static_cast<float>(points[i].y());
    q.z = static_cast<float>(points[i].z());
    const Eigen::Vector3f n = normals[i].normalized().cast<float>();
    m.normal_x = n.x();
    m.normal_y = n.y();
    m.normal_z = n.z();
  }
  in.points->is_dense = dense;
  in.normals->is_dense = dense;
  return in;
}

// Copies PCL's output for `slots` (positions in `features`); a non-finite histogram stays all zero.
template <class Out, class Get>
void copy_out(const pcl::PointCloud<Out>& out, const std::vector<std::size_t>& slots, int size, Get get,
              std::vector<std::vector<float>>& features) {
  if (out.size() != slots.size()) return;  // PCL refused the input: all zero
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const float* h = get(out[i]);
    bool finite = true;
    for (int d = 0; d < size; ++d) finite = finite && std::isfinite(h[d]);
    if (finite) features[slots[i]].assign(h, h + size);
  }
}

template <class Estimator>
void configure(Estimator& e, const PclInput& in, double radius, const std::vector<int>& queries) {
  e.setInputCloud(in.points);  // surface = input: every point is support
  e.setInputNormals(in.normals);
  e.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  e.setRadiusSearch(radius);
  e.setIndices(std::make_shared<pcl::Indices>(queries.begin(), queries.end()));
}

}  // namespace

int descriptor_size(Descriptor d) {
  switch (d) {
    case Descriptor::fpfh:
      return kFpfhSize;
    case Descriptor::pfh:
      return kPfhSize;
    case Descriptor::shot:
      return kShotSize;
    case Descriptor::spin_image:
      return kSpinImageSize;
  }
  return 0;
}

std::string_view descriptor_name(Descriptor d) {
  switch (d) {
    case Descriptor::fpfh:
      return "FPFH";
    case Descriptor::pfh:
      return "PFH";
    case Descriptor::shot:
      return "SHOT";
    case Descriptor::spin_image:
      return "Spin Images";
  }
  return "";
}

std::string_view descriptor_id(Descriptor d) {
  switch (d) {
    case Descriptor::fpfh:
      return "fpfh";
    case Descriptor::pfh:
      return "pfh";
    case Descriptor::shot:
      return "shot";
    case Descriptor::spin_image:
      return "spin_images";
  }
  return "";
}

std::vector<std::vector<float>> compute_descriptor(Descriptor d, const geometry::Cloud& points,
                                                   const std::vector<Eigen::Vector3d>& normals,
                                                   double feature_radius,
                                                   const std::vector<int>& query_indices, int threads) {
  if (normals.size() != points.size()) {
    throw std::invalid_argument("compute_descriptor: " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(points.size()) + " points");
  }
  for (int i : query_indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= points.size()) {
      throw std::invalid_argument("compute_descriptor: query index " + std::to_string(i) + " outside [0, " +
                                  std::to_string(points.size()) + ")");
    }
  }
  const int size = descriptor_size(d);
  std::vector<std::vector<float>> features(query_indices.size(),
                                           std::vector<float>(static_cast<std::size_t>(size), 0.0f));
  if (query_indices.empty()) return features;

  if (d == Descriptor::fpfh) {
    const std::vector<Fpfh> f = compute_fpfh(points, normals, feature_radius, query_indices, threads);
    for (std::size_t i = 0; i < f.size(); ++i) features[i].assign(f[i].begin(), f[i].end());
    return features;
  }

  // Only queries with a valid normal go to PCL (their points are finite in the PCL cloud).
  std::vector<int> queries;
  std::vector<std::size_t> slots;
  for (std::size_t k = 0; k < query_indices.size(); ++k) {
    if (!valid_normal(normals[static_cast<std::size_t>(query_indices[k])])) continue;
    queries.push_back(query_indices[k]);
    slots.push_back(k);
  }
  if (queries.empty()) return features;
  const PclInput in = to_pcl(points, normals);

  switch (d) {
    case Descriptor::pfh: {
      pcl::PFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::PFHSignature125> e;
      configure(e, in, feature_radius, queries);
      pcl::PointCloud<pcl::PFHSignature125> out;
      e.compute(out);
      copy_out(
          out, slots, size, [](const pcl::PFHSignature125& s) { return s.histogram; }, features);
      break;
    }
    case Descriptor::shot: {
      pcl::SHOTEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> e(pcl_threads(threads));
      configure(e, in, feature_radius, queries);
      e.setLRFRadius(0.0f);  // 0: the local reference frame uses the feature radius (PCL default)
      pcl::PointCloud<pcl::SHOT352> out;
      e.compute(out);
      copy_out(
          out, slots, size, [](const pcl::SHOT352& s) { return s.descriptor; }, features);
      break;
    }
    case Descriptor::spin_image: {
      // image width 8, support angle cosine 0 (= no normal-angle filter), no minimum neighbour count.
      pcl::SpinImageEstimation<pcl::PointXYZ, pcl::Normal, SpinImage> e(kSpinImageWidth, 0.0, 0);
      configure(e, in, feature_radius, queries);  // normals must match the input cloud: they do
      pcl::PointCloud<SpinImage> out;
      e.compute(out);
      copy_out(
          out, slots, size, [](const SpinImage& s) { return s.histogram; }, features);
      break;
    }
    case Descriptor::fpfh:
      break;  // handled above
  }
  return features;
}

}  // namespace haptoscope::features
