#include "core/session/session_store.hpp"

namespace haptoscope::session {

geometry::Pose true_sensor_pose(const Session& session, std::size_t step_index, const TactileImage& image) {
  const Step& step = session.steps.at(step_index);
  const geometry::Pose& T_world_eef_true = session.ground_truth.T_world_eef.at(step_index);
  // The pad's pose relative to the wrist comes from the finger kinematics, which carry no EEF error.
  return T_world_eef_true * step.T_world_eef.inverse() * image.T_world_sensor;
}

}  // namespace haptoscope::session
