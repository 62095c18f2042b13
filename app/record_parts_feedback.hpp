#pragma once
// The part recogniser as the edge follower's request source (record --strategy edge-following --db DB).

#include <cstdint>
#include <string>

#include "core/common/result.hpp"
#include "core/recording/recorder.hpp"

namespace haptoscope::app {

// Loads DB and its parts (an error when it has none) and returns a request source that owns them.
[[nodiscard]] Result<recording::RequestSource> parts_request_source(const std::string& db_path,
                                                                    std::uint64_t seed);

}  // namespace haptoscope::app
