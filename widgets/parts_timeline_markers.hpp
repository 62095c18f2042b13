#pragma once
// The Timeline's request row (issue 6, thesis §8.5-8.6): the recogniser's requests to the explorer as
// recorded in the session (`record --strategy edge-following --db DB` writes each consumed request into
// the step's action: "request=explore-region:R" or "request=go-to-point:X,Y,Z"): a sky-blue diamond for
// "explore region R further", an orange one for "go to point p", at the step's position on the step
// slider; hover says what was asked, a click jumps to the step. Drawn only for sessions with requests.
// Noted for input scripts as "timeline.requests".

#include <optional>
#include <string>
#include <vector>

#include "core/exploration/exploration_request.hpp"
#include "core/session/session_types.hpp"
#include "widgets/panel.hpp"

namespace haptoscope::widgets {

struct RecordedRequest {
  int step = 0;
  exploration::ExplorationRequest request;
};

// The requests recorded in the session's step actions, in step order.
[[nodiscard]] std::vector<RecordedRequest> recorded_requests(const session::Session& session);

// "explore region 3 further" / "go to point (0.007, 0.079, 0.058) m".
[[nodiscard]] std::string describe_request(const exploration::ExplorationRequest& request);

void draw_request_markers(PanelContext& ctx, float slider_x, float slider_w, int steps);

}  // namespace haptoscope::widgets
