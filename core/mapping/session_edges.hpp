#pragma once
// Cumulative edges of a recorded session (thesis §8.2-8.3): every Tactile Image of the steps, in step
// order, through sensor::detect_edges and sensor::edges_to_world into mapping::CumulativeEdges — what
// the edge follower built while recording (explored flags aside: those live in the explorer), and what
// the viewer and the part recogniser rebuild from a session file. Plus the length of known segments
// (e.g. an object's true edges) that a set of edge points covers, for tests and experiments.

#include <vector>

#include "core/mapping/cumulative_edges.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_types.hpp"

namespace haptoscope::mapping {

// The Tactile Images of steps [0, up_to_step] (all steps when up_to_step < 0) whose sensor is in
// `sensors` and used_for_contact.
[[nodiscard]] CumulativeEdges cumulative_edges_of(const std::vector<session::Step>& steps,
                                                  const std::vector<session::SensorLayout>& sensors,
                                                  const sensor::EdgeDetectionParams& detection = {},
                                                  const CumulativeEdgeParams& params = {},
                                                  int up_to_step = -1);

struct Segment {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

// Share in [0, 1] of the total length of `segments` lying within `tolerance` of a point of `points`,
// measured on samples every `spacing` metres along each segment (0 when the segments have no length).
[[nodiscard]] double covered_length_share(const std::vector<Segment>& segments, const geometry::Cloud& points,
                                          double tolerance, double spacing = 0.001);

// The 12 edges of an axis-aligned box of the given side lengths centred at the origin, moved by T.
[[nodiscard]] std::vector<Segment> box_edges(const Eigen::Vector3d& size, const geometry::Pose& T);

}  // namespace haptoscope::mapping
