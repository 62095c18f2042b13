#include "core/engine/movable_maps.hpp"

#include "core/engine/engine.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/mapping/step_contacts.hpp"

namespace haptoscope::engine {

geometry::Cloud rebuild_movable_map(const session::Session& session,
                                    const recognition::RecognitionParams& params,
                                    const recognition::TrackedHypothesis& hypothesis, int step) {
  int origin = hypothesis.hypothesis.origin_step;
  if (origin < 0 && !hypothesis.history.empty()) origin = hypothesis.history.front().step;
  geometry::Cloud map;
  if (origin < 0 || origin > step) return map;
  const mapping::MappingParams mparams = mapping_params_for(params);
  for (int s = origin; s <= step && s < static_cast<int>(session.steps.size()); ++s) {
    const session::Step& measured = session.steps[static_cast<std::size_t>(s)];
    if (!measured.valid) continue;  // the object is taken as not moved: the map stays
    const geometry::Cloud pc_new = mapping::step_contact_points(measured, session.sensors, mparams);
    if (static_cast<int>(pc_new.size()) <= params.min_valid_points) continue;
    if (s == origin) {
      map = geometry::voxel_grid_filter(pc_new, params.voxel_leaf);  // a new hypothesis: map = PC_new
      continue;
    }
    geometry::Pose correction = geometry::Pose::Identity();
    for (const recognition::HypothesisStepRecord& r : hypothesis.history)
      if (r.step == s) correction = r.icp_correction;
    geometry::Cloud merged;
    merged.reserve(map.size() + pc_new.size());
    for (const geometry::Vec3& p : map) merged.push_back(correction * p);  // dT map
    merged.insert(merged.end(), pc_new.begin(), pc_new.end());             // ∪ PC_new
    map = geometry::voxel_grid_filter(merged, params.voxel_leaf);
  }
  return map;
}

}  // namespace haptoscope::engine
