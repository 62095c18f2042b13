#include "core/recognition/movable_motion.hpp"

#include <algorithm>
#include <numbers>

namespace haptoscope::recognition {

IcpParams movable_icp_params(const RecognitionParams& p, double limit_factor) {
  IcpParams icp = icp_params(p);
  icp.max_iterations = p.icp_max_iterations_movable;
  icp.max_translation = limit_factor * p.max_motion;
  icp.max_rotation = std::min(std::numbers::pi, limit_factor * p.max_motion_rotation);
  icp.max_correspondence_distance = std::max(icp.max_correspondence_distance, p.max_motion);
  return icp;
}

MotionIcpParams motion_icp_params(const RecognitionParams& p, const IcpParams& icp) {
  MotionIcpParams m;
  m.max_iterations = icp.max_iterations;
  m.max_correspondence_distance = icp.max_correspondence_distance;
  m.max_translation = icp.max_translation;
  m.max_rotation = icp.max_rotation;
  m.convergence = icp.convergence;
  m.sigma_t = p.max_motion / 3.0;
  m.sigma_r = p.max_motion_rotation / 3.0;
  m.sigma_point = p.sigma_point_movable;
  return m;
}

}  // namespace haptoscope::recognition
