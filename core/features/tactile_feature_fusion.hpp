#pragma once
// Tactile-Image features on the points of the cumulative contact cloud PC_cum (thesis §9.1.2,
// METHOD.md §3). Each Tactile Image's contact sensels are a dense local surface: their FPFH is
// computed from that image's points only, with the pad normal as every point's normal (the pad touches
// the surface where the surface faces it; mapping/contact_normals.hpp). The image's points are then
// fused into PC_cum (mapping::ContactMap, one point per voxel_leaf cube) and each PC_cum point's
// feature is the running mean of Eq 9.1 over the images that observed it:
//   f_new = (counter f_old + f') / (counter + 1),   counter = images fused into the point so far.
// Several sensels of one image in the same PC_cum point count as one observation (their mean feature).
// Sensels on the Tactile Image's border update nothing (§9.1.1: beyond the border the image has no
// information, so the border looks like an edge). A point observed only by border sensels has an
// all-zero feature (Batch RANSAC never takes it as a triplet member).

#include <cstdint>
#include <vector>

#include "core/features/fpfh.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::features {

// Eq 9.1 on every bin: f = (counter f + observed) / (counter + 1). counter >= 0 (0: f becomes observed).
void running_mean_update(Fpfh& f, int counter, const Fpfh& observed);

// 1 for the sensels of contact points (row-major index row * cols + col) on the first or last row or
// column of a rows x cols Tactile Image.
[[nodiscard]] std::vector<std::uint8_t> image_border(const std::vector<int>& sensels, int rows, int cols);

// The FPFH of one Tactile Image's contact points (world frame) from these points only, with the given
// unit normals (one per point: the pad normal) and support radius `feature_radius`. Throws
// std::invalid_argument when normals.size() != points.size().
[[nodiscard]] std::vector<Fpfh> image_features(const geometry::Cloud& points,
                                               const std::vector<Eigen::Vector3d>& normals,
                                               double feature_radius);

// The normals an image's features use: the pad normals as given (normal_radius <= 0), or PCA over the
// image's own points within normal_radius, each flipped to the side of its pad normal (the pad normal
// where a point has fewer than 3 neighbours). The variant bench_feature_rank compares.
[[nodiscard]] std::vector<Eigen::Vector3d> image_normals(const geometry::Cloud& points,
                                                         const std::vector<Eigen::Vector3d>& pad_normals,
                                                         double normal_radius);

class TactileFeatureFusion {
 public:
  // Grows to `points` cumulative points (new ones: all-zero feature, counter 0); never shrinks.
  void resize(std::size_t points);

  // Fuses one image (Eq 9.1): per contact point of the image, the index of the PC_cum point it was
  // fused into (-1: none), its image feature, and 1 = border sensel (ignored). Sizes must match and
  // indices must be < size() (std::invalid_argument otherwise).
  void add_image(const std::vector<int>& cloud_index, const std::vector<Fpfh>& features,
                 const std::vector<std::uint8_t>& border);

  [[nodiscard]] const std::vector<Fpfh>& features() const { return features_; }  // per PC_cum point
  [[nodiscard]] const std::vector<int>& counters() const { return counters_; }   // images per point
  [[nodiscard]] std::size_t size() const { return features_.size(); }

 private:
  std::vector<Fpfh> features_;
  std::vector<int> counters_;
};

}  // namespace haptoscope::features
