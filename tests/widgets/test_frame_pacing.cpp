// The interactive viewer's frame pacing (widgets/frame_pacing.hpp, issue 5 §6): frames right after
// an input event are drawn at once, playback at its rate; while the engine runs and nothing is
// published the loop sleeps kRunningWaitSeconds (each published step wakes it), when idle
// kIdleWaitSeconds.

#include <gtest/gtest.h>

#include "widgets/frame_pacing.hpp"

namespace haptoscope::widgets {
namespace {

TEST(FramePacing, FramesAfterInputAreDrawnAtOnceWhateverElseHappens) {
  for (const bool playing : {false, true})
    for (const bool running : {false, true})
      for (int f = 0; f < kFramesAfterInput; ++f)
        EXPECT_EQ(frame_wait_seconds({playing, running, f}), 0.0)
            << "playing " << playing << ", running " << running << ", frame " << f;
}

TEST(FramePacing, WithoutInputPlaybackThenTheEngineThenIdleDecideTheSleep) {
  const int quiet = kFramesAfterInput;  // the first frame no longer following an input event
  EXPECT_EQ(frame_wait_seconds({true, false, quiet}), kPlayingWaitSeconds);
  EXPECT_EQ(frame_wait_seconds({true, true, quiet}), kPlayingWaitSeconds);  // playback keeps its rate
  EXPECT_EQ(frame_wait_seconds({false, true, quiet}), kRunningWaitSeconds);
  EXPECT_EQ(frame_wait_seconds({false, false, quiet}), kIdleWaitSeconds);
  EXPECT_EQ(frame_wait_seconds({false, true, 1000}), kRunningWaitSeconds);
  // Playback is at least 60 frames/s; waiting for results sleeps longer than playback and idle.
  EXPECT_LE(kPlayingWaitSeconds, 1.0 / 60.0 + 1e-12);
  EXPECT_GT(kRunningWaitSeconds, kIdleWaitSeconds);
  EXPECT_GT(kIdleWaitSeconds, kPlayingWaitSeconds);
}

}  // namespace
}  // namespace haptoscope::widgets
