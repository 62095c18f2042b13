#pragma once
// The movable method's motion-estimate parameters (METHOD.md §7, thesis §5.5.2), derived from the
// recognition parameters in one place for bricpsf_movable.cpp and bench_movable_diagnose.
//
// The object may move up to max_motion / max_motion_rotation per step and the hypothesis pose may need
// correcting on top of that, and Eq 5.5 penalises estimates beyond twice the maximum motion — so the
// ICP limit is `limit_factor` (3 for the method) times the maximum motion (the penalty band (2x, 3x]
// stays reachable), and pairs are accepted up to at least the maximum motion. The MAP estimate
// (motion_icp.hpp) takes the same limits, pairs, iterations and stopping rule; its prior is the motion
// model the maximum motion stands for (max_motion = 3 sigma_t, max_motion_rotation = 3 sigma_r).

#include "core/recognition/icp.hpp"
#include "core/recognition/motion_icp.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {

// The ICP of the motion estimate: icp_params() with icp_max_iterations_movable iterations and the
// limits above.
[[nodiscard]] IcpParams movable_icp_params(const RecognitionParams& p, double limit_factor = 3.0);

// The MAP motion estimate's parameters from that ICP's and the motion prior of `p`.
[[nodiscard]] MotionIcpParams motion_icp_params(const RecognitionParams& p, const IcpParams& icp);

}  // namespace haptoscope::recognition
