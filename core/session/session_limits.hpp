#pragma once
// Bounds the reader checks before allocating, and the writer enforces so that every file it writes
// can be read back (sessions/FORMAT.md "Limits").

#include <cstddef>

namespace haptoscope::session::detail {

inline constexpr std::size_t kMaxSensels = 4096;           // rows * cols of one pad
inline constexpr std::size_t kMaxSensors = 64;             // sensors table rows
inline constexpr std::size_t kMaxSteps = 100000;           // steps table rows
inline constexpr std::size_t kMaxImagesPerStep = 64;       // tactile_images rows of one step
inline constexpr std::size_t kMaxFreePoints = 2000000;     // free_space.points per step
inline constexpr std::size_t kMaxFreeRays = 2000000;       // free_space rays per step
inline constexpr std::size_t kMaxCurveSamples = 1024;      // signal curve samples
inline constexpr std::size_t kMaxJointAngles = 64;         // joint angles per tactile image
inline constexpr std::size_t kMaxRecordingParams = 64;     // recording_params rows (format 3)
inline constexpr std::size_t kMaxRecordingParamName = 64;  // bytes of a recording_params.name
inline constexpr std::size_t kMaxTextBytes = 1 << 20;      // any TEXT value
inline constexpr int kMaxBlobBytes = 32 * 1024 * 1024;     // SQLITE_LIMIT_LENGTH of the reader

}  // namespace haptoscope::session::detail
