#pragma once
// PNG files of rendered frames (VTK's PNG writer).

#include <cstdint>
#include <span>
#include <string>

#include "core/common/result.hpp"

namespace haptoscope::widgets {

// rgba: width*height*4 bytes, top row first. Written as RGB (the frame is opaque).
[[nodiscard]] Status write_png(const std::string& path, int width, int height,
                               std::span<const std::uint8_t> rgba);

}  // namespace haptoscope::widgets
