#include "widgets/frame_pacing.hpp"

namespace haptoscope::widgets {

double frame_wait_seconds(const PacingInput& input) {
  if (input.frames_since_input < kFramesAfterInput) return 0.0;
  if (input.playing) return kPlayingWaitSeconds;
  if (input.engine_running) return kRunningWaitSeconds;
  return kIdleWaitSeconds;
}

}  // namespace haptoscope::widgets
