#pragma once
// Contact points of one step with a surface normal and a patch-border flag per point, from each
// Tactile Image (METHOD.md §3, §4.3). The pad's pose is known at recording time: a contact sensel
// touches the surface where the surface faces the pad, so the outward surface normal there is the
// pad's normal, -z of the pad frame (sensor_types.hpp: z = outward normal of the pad). It needs no
// neighbours (the 5 mm cumulative cloud holds ~5 within the 7 mm normal radius) and no orientation
// guess (flipping away from the centroid is wrong on concave objects). Measured against the true
// normals on the 45-object ground sessions (bench_query_normals, docs/accuracy.md) it gives twice the
// correct feature correspondences of PCA on the cumulative cloud, and more than a plane fitted to
// each image's own sensel heights (the 20 % sensel noise tilts a 5 mm-pitch fit by 10-25 degrees).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/geometry/pose.hpp"
#include "core/mapping/mapping_params.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::mapping {

struct ContactSamples {
  geometry::Cloud points;                // world frame, identical to step_contact_points(contact_only)
  std::vector<Eigen::Vector3d> normals;  // unit outward surface normal per point (world frame): the pad's -z
  std::vector<std::uint8_t> border;      // 1: the sensel is on its contact patch's border (§4.3)
  std::vector<int> image;                // the point's Tactile Image: its slot in Step::images
  std::vector<std::uint8_t> image_border;  // 1: the sensel is on the Tactile Image's border (§9.1.1)
};

// Per contact point of one image (contact_points_local order): 1 when one of its 4 grid neighbours is
// not in contact or lies outside the pad (the patch border, where a feature sees half its support).
[[nodiscard]] std::vector<std::uint8_t> patch_border(const std::vector<sensor::ContactPoint>& points,
                                                     const session::SensorLayout& layout);

// Every Tactile Image of the step whose pad is used_for_contact, in the order and with the Eq 3.2
// noise seeds of step_contact_points.
[[nodiscard]] ContactSamples step_contact_samples(const session::Step& step,
                                                  const std::vector<session::SensorLayout>& sensors,
                                                  const MappingParams& params);

}  // namespace haptoscope::mapping
