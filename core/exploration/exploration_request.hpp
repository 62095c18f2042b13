#pragma once
// Feedback from recognition to the explorer (thesis §8.5, §8.6, METHOD.md §8): "keep exploring
// region r" or "explore from a new 3-D point". The part recogniser (issue 6, later) produces these;
// the edge follower consumes them and the recorder writes each consumed request into the step's
// action text (format below), so the viewer can show them on the timeline.

#include <Eigen/Core>
#include <optional>
#include <string>

namespace haptoscope::exploration {

struct ExplorationRequest {
  enum class Kind { explore_region, go_to_point };
  Kind kind = Kind::explore_region;
  int region = -1;                                  // explore_region: cumulative edge id (= region id)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // go_to_point: world point (believed frame, m)
};

// The action-text form: "request=explore-region:R" or "request=go-to-point:X,Y,Z" (metres, %.6g).
[[nodiscard]] std::string format_request(const ExplorationRequest& request);

// The request inside an action text (a ';'-separated list of fields, one of them "request=..."),
// nullopt when there is none or it is malformed.
[[nodiscard]] std::optional<ExplorationRequest> parse_request(const std::string& action);

}  // namespace haptoscope::exploration
