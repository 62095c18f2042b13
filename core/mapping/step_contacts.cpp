#include "core/mapping/step_contacts.hpp"

#include "core/sensor/sensor_model.hpp"

namespace haptoscope::mapping {

geometry::Cloud step_contact_points(const session::Step& step,
                                    const std::vector<session::SensorLayout>& sensors,
                                    const MappingParams& params, bool contact_only) {
  sensor::SensorModelParams model;
  model.contact_threshold = params.contact_threshold;
  model.sigma_sensel = params.sigma_sensel;
  geometry::Cloud out;
  for (std::size_t slot = 0; slot < step.images.size(); ++slot) {
    const sensor::TactileImage& image = step.images[slot];
    const session::SensorLayout* layout = nullptr;
    for (const auto& l : sensors)
      if (l.id == image.sensor_id) layout = &l;
    if (layout == nullptr || (contact_only && !layout->used_for_contact)) continue;
    const unsigned long long seed =
        (static_cast<unsigned long long>(step.index) << 16U) ^ static_cast<unsigned long long>(slot);
    // Eq 3.3: P_world = T_world_sensor P_local, T_world_sensor the believed pose of the pad.
    const geometry::Cloud points = sensor::contact_points_world(image, *layout, model, seed);
    out.insert(out.end(), points.begin(), points.end());
  }
  return out;
}

}  // namespace haptoscope::mapping
