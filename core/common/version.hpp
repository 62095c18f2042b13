#pragma once

namespace haptoscope {

// Tool version written into every session file's metadata.
inline constexpr const char* kToolVersion = "0.1.0";

}  // namespace haptoscope
