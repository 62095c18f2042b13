#pragma once
// When the interactive viewer draws its next frame (issue 5 §6). The GLFW loop (app/glfw_viewer.cpp)
// sleeps in glfwWaitEventsTimeout(frame_wait_seconds(...)) before each frame: an input event wakes it
// at once, and so does every step the engine publishes (ViewerModel::set_on_publish posts an empty
// event from the worker), so a new result is drawn without waiting for the timeout. While nothing can
// change on screen, the loop draws rarely and leaves the CPU to the engine's worker (on 2 cores
// llvmpipe's rasteriser threads and a back-to-back GUI thread would otherwise take both).
// bench_viewer_frame models the same loop with the same function.

namespace haptoscope::widgets {

struct PacingInput {
  bool playing = false;         // Timeline playback: frames at its rate
  bool engine_running = false;  // results arrive: each published step wakes the loop
  int frames_since_input = 0;   // frames drawn since the last input event (0: this one follows it)
};

// Frames drawn at once (no sleep) after an input event: a click, a drag or a key usually changes what
// the next frame shows (a released button, a hover, a resized window), so it is not delayed.
inline constexpr int kFramesAfterInput = 2;
inline constexpr double kPlayingWaitSeconds = 1.0 / 60.0;
// While the engine runs and nothing new is published: the progress bar and the log refresh this often.
inline constexpr double kRunningWaitSeconds = 0.25;
inline constexpr double kIdleWaitSeconds = 0.05;

// Seconds the loop may sleep before the next frame when no event and no published step comes.
[[nodiscard]] double frame_wait_seconds(const PacingInput& input);

}  // namespace haptoscope::widgets
