#include "widgets/heatmap_texture.hpp"

#include <GL/glew.h>

#include <cstdint>

namespace haptoscope::widgets {

HeatmapTexture::~HeatmapTexture() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
}

void HeatmapTexture::draw(ImDrawList* draw_list, const HeatmapInput& input) {
  if (!valid_ || !(input == shown_)) {
    const HeatmapRaster raster = rasterize_heatmap(input);
    if (texture_ == 0) glGenTextures(1, &texture_);
    GLint previous = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // drawn 1:1: no filtering
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    // ImU32 is R, G, B, A in memory order on this (little-endian) platform: GL_RGBA bytes.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, raster.width, raster.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 raster.pixels.empty() ? nullptr : raster.pixels.data());
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous));
    shown_ = input;
    x0_ = raster.x0;
    y0_ = raster.y0;
    width_ = raster.width;
    height_ = raster.height;
    valid_ = true;
    ++uploads_;
  }
  if (width_ <= 0 || height_ <= 0) return;
  const ImVec2 a(static_cast<float>(x0_), static_cast<float>(y0_));
  const ImVec2 b(a.x + static_cast<float>(width_), a.y + static_cast<float>(height_));
  draw_list->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(texture_)), a, b);
}

}  // namespace haptoscope::widgets
