#pragma once
// Contact points of one exploration step in the believed world frame (Eq 3.3).

#include <vector>

#include "core/geometry/pose.hpp"
#include "core/mapping/mapping_params.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::mapping {

// Eq 3.3 for every Tactile Image of the step whose pad is used_for_contact (contact_only = true) or
// for every pad (contact_only = false: all touches, for the occupancy map). Images in step order,
// sensels in sensel order; an image whose sensor id is not in `sensors` is skipped. With
// params.sigma_sensel > 0 the Eq 3.2 noise seed is derived from (step.index, image slot).
[[nodiscard]] geometry::Cloud step_contact_points(const session::Step& step,
                                                  const std::vector<session::SensorLayout>& sensors,
                                                  const MappingParams& params, bool contact_only = true);

}  // namespace haptoscope::mapping
