#pragma once
// Edge following with one tactile sensor (thesis §8.4, §8.5, METHOD.md §8), executed in simulation:
//  - Approach: along a random direction through the approximate object centroid, the pad's contact
//    plane perpendicular to the direction and facing the centroid, until contact.
//  - Slide-Along-Surface: back off, translate by slide_distance in a random direction of the pad plane,
//    approach again; repeated until an edge appears. With the periphery test on, an image whose edges
//    were all contact peripheries leads to an end approach instead (EdgeFollowingParams::end_approach).
//  - Follow: the unexplored end point of the cumulative edges closest to the sensor (the edge being
//    followed first); back off, translate along the end point's direction, approach again; the end
//    point is flagged explored.
//  - Jitter: after every press the pad is turned onto the plane of its contact heights and pressed
//    again (maximises the contact area, what a compliant low-level controller does); if still fewer
//    than jitter_below of the sensels touch: back off, rotate the pad incrementally about its two
//    in-plane axes (within jitter_max), approach again; the pose with the most contact sensels wins.
//  - Feedback (ExplorationRequest): explore region r further (follow its closest unexplored end), or
//    go to a 3-D point (approach along the line from that point to the centroid of the contact cloud).
// The explorer plans from what the robot measured (believed frame: contact cloud, cumulative edges)
// and moves the simulated pad in the true world (core/sim), as the recorder's other strategies do.

#include <optional>
#include <string>

#include "core/common/rng.hpp"
#include "core/exploration/exploration_request.hpp"
#include "core/geometry/pose.hpp"
#include "core/mapping/cumulative_edges.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/sim/ray_caster.hpp"

namespace haptoscope::exploration {

struct EdgeFollowingParams {
  double s_objmax = 0.20;           // m: approaches start 2 s_objmax from the centroid (as WUC, §3.6)
  double target_compression = 0.6;  // the pad presses until its deepest sensel reaches this
  double back_off = 0.015;          // m: back-off before a translation, and the approach distance after
  double follow_advance = 0.015;    // m: the pad centre goes this far past the followed end point
  double slide_distance = 0.02;     // m: one Slide-Along-Surface translation (§8.5 "pre-set amount")
  double jitter_max = 0.785;        // rad (45 deg): Jitter range about each in-plane pad axis (§8.4)
  int jitter_increments = 3;        // Jitter angles: +-k jitter_max / jitter_increments, k = 1..this
  double jitter_below = 0.25;       // Jitter when fewer than this share of the sensels touch
  int align_iterations = 3;         // turns of the pad onto the plane of its contact after a press
  int approach_attempts = 8;        // random approach directions tried in one step before giving up
  mapping::CumulativeEdgeParams edges;
  sensor::EdgeDetectionParams detection;
  // Tactile-Image edges whose compression rises inward by more than this are contact peripheries on a
  // curved surface, not object edges, and are not followed (sensor/edge_periphery.hpp). Not in the
  // thesis (project choice, docs/parts.md "Session 8": on the round objects 145 of 187 edges lie on the
  // smooth sides, so the follower circles there and rarely reaches a rim). >= 1: every edge (default;
  // `record --edge-max-rise X`).
  double edge_max_rise = 1.0;
  // End approach (not in the thesis; project choice, docs/parts.md "Session 9"): when the last image's
  // edges were all contact peripheries (a curved surface: a cylinder's, cone's or tube's side, whose
  // peripheries run along the surface's straight direction) and no unexplored end point is left, the
  // pad does not slide in a random direction but approaches along that direction, from outside the
  // object, towards the line end_inset inside the periphery: it lands on the end face (a disc, an
  // annulus, a rim) with its long axis across the rim, so the rim shows as a face ending at an edge,
  // which is then followed. The two ends are taken in turn. Only acts when edge_max_rise < 1.
  bool end_approach = true;
  double end_inset = 0.01;  // m: how far inside the periphery (along the pad normal) the approach aims
};

// One step's motion, as executed (TRUE pad pose) and described.
struct EdgeFollowingMove {
  geometry::Pose T_world_pad = geometry::Pose::Identity();
  bool touched = false;
  std::string action;      // "approach", "slide", "follow-edge", each "+jitter" when jittered,
                           // "-missed" when no contact was found
  int followed_edge = -1;  // cumulative edge id being followed (-1: none)
};

class EdgeFollower {
 public:
  EdgeFollower(const sensor::SensorLayout& layout, EdgeFollowingParams params = {});

  // Plans and executes the next step's motion. `believed_cloud`: the contact cloud measured so far
  // (its centroid is the object centroid estimate); `approximate_centroid`: the known approximate
  // object position used before the first contact. A request, when given, overrides the own choice.
  [[nodiscard]] EdgeFollowingMove next(const sim::RayCaster& object, const geometry::Cloud& believed_cloud,
                                       const Eigen::Vector3d& approximate_centroid,
                                       const std::optional<ExplorationRequest>& request, Rng& rng);

  // The Tactile Image recorded after the move (believed pose): its edges join the cumulative edges.
  // Returns the ids of the cumulative edges it changed.
  std::vector<int> observe(const sensor::TactileImage& image, int step);

  [[nodiscard]] const mapping::CumulativeEdges& edges() const { return edges_; }
  [[nodiscard]] const EdgeFollowingParams& params() const { return params_; }

 private:
  struct Target {
    int edge = -1;
    std::size_t end = 0;
  };
  [[nodiscard]] std::optional<Target> closest_unexplored(const Eigen::Vector3d& sensor_position) const;
  [[nodiscard]] EdgeFollowingMove press_or_jitter(const sim::RayCaster& object, const geometry::Pose& start,
                                                  const std::string& action) const;
  [[nodiscard]] EdgeFollowingMove approach(const sim::RayCaster& object, const Eigen::Vector3d& centroid,
                                           const Eigen::Vector3d& direction, const std::string& action) const;

  sensor::SensorLayout layout_;
  EdgeFollowingParams params_;
  mapping::CumulativeEdges edges_;
  std::optional<geometry::Pose> last_pad_;  // true pose of the last touching move
  int current_edge_ = -1;
  // The last image's longest contact periphery when the periphery test dropped every edge of it
  // (end_approach): its mean point and principal direction (believed world frame).
  struct Periphery {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  };
  std::optional<Periphery> periphery_;
  double end_sign_ = 1.0;  // which end the next end approach goes to (alternates)
};

}  // namespace haptoscope::exploration
