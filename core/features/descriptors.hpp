#pragma once
// Local shape descriptors compared in the thesis's feature study (§4.1): PFH, SHOT and Spin Images
// next to FPFH (fpfh.hpp). PCL stays inside pcl_descriptors.cpp: this header sees only Eigen and std.

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "core/features/fpfh.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::features {

enum class Descriptor { fpfh, pfh, shot, spin_image };

inline constexpr int kPfhSize = 125;        // 5^3 bins (PCL PFHSignature125)
inline constexpr int kShotSize = 352;       // 32 sectors x 11 cosine bins (PCL SHOT352)
inline constexpr int kSpinImageWidth = 8;   // bins along one dimension (PCL default)
inline constexpr int kSpinImageSize = 153;  // (8 + 1) x (2 * 8 + 1) bins (pcl::Histogram<153>)

inline constexpr Descriptor kAllDescriptors[] = {Descriptor::fpfh, Descriptor::pfh, Descriptor::shot,
                                                 Descriptor::spin_image};

[[nodiscard]] int descriptor_size(Descriptor d);               // 33, 125, 352, 153
[[nodiscard]] std::string_view descriptor_name(Descriptor d);  // "FPFH", "PFH", "SHOT", "Spin Images"
[[nodiscard]] std::string_view descriptor_id(Descriptor d);    // "fpfh", "pfh", "shot", "spin_images"

// Descriptor `d` of `query_indices` (in that order), with every point of `points` as support within
// `feature_radius` (PCL defaults otherwise, as in the thesis):
//   fpfh        compute_fpfh (FPFHEstimationOMP), 33 values;
//   pfh         PFHEstimation, 125 values;
//   shot        SHOTEstimationOMP, 352 values, local reference frame radius = feature_radius (PCL's
//               "lrf radius 0");
//   spin_image  SpinImageEstimation<..., Histogram<153>>, image width 8, support angle cosine 0. In
//               PCL the support angle is given as a cosine, and 0 switches the normal-angle filter off
//               (the constructor's "when 0, this is bogus, so not applied"): every neighbour is in the
//               support whatever its normal. This is what the thesis calls a "0 degree support angle".
// Query points without a valid normal, or for which PCL returns non-finite values, get all zeros.
// `normals` must be one per point (estimate_normals); throws std::invalid_argument otherwise or for an
// out-of-range index. threads: OpenMP threads of FPFH and SHOT (0 = all cores); PFH and Spin Images
// run on one thread. Results do not depend on `threads`.
[[nodiscard]] std::vector<std::vector<float>> compute_descriptor(Descriptor d, const geometry::Cloud& points,
                                                                 const std::vector<Eigen::Vector3d>& normals,
                                                                 double feature_radius,
                                                                 const std::vector<int>& query_indices,
                                                                 int threads = 1);

}  // namespace haptoscope::features
