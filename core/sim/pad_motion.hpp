#pragma once
// Motions of a single free-flying tactile sensor link (edge following, §8.4-8.5): press the pad along
// its normal onto the object, and count its contact sensels. TRUE poses, as everywhere in core/sim.

#include <optional>

#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_types.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::sim {

struct PadPress {
  geometry::Pose T_world_pad = geometry::Pose::Identity();  // where the pad stopped
  double travel = 0.0;                                      // m moved along the pad normal (+z)
};

// Moves the pad from `start` straight along its +z (the outward pad normal, towards the object) until
// its deepest sensel reaches `target_compression` in (0, 1]. One ray per sensel from its foam base
// along +z gives the free distance d_j; the pad stops after t = min_j d_j - z_max (1 - target), at
// most max_travel. nullopt when no sensel ray meets the object within max_travel + z_max (a miss) or
// when the pad would have to move backwards (it starts pressed deeper than the target).
[[nodiscard]] std::optional<PadPress> press_pad(const sensor::SensorLayout& layout,
                                                const geometry::Pose& start, const RayCaster& object,
                                                double max_travel, double target_compression);

// Sensels whose noiseless compression (pad_compressions) exceeds `threshold` (a share of the foam).
[[nodiscard]] int pad_contact_sensels(const sensor::SensorLayout& layout, const geometry::Pose& T_world_pad,
                                      const RayCaster& object, double threshold = 0.1);

}  // namespace haptoscope::sim
