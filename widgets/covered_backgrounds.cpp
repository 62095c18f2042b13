#include "widgets/covered_backgrounds.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

namespace haptoscope::widgets {

namespace {

struct Box {
  float x0, y0, x1, y1;
};

bool overlaps(const Box& a, const Box& b) { return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1; }

Box clip_box(const ImVec4& r) { return {r.x, r.y, r.z, r.w}; }

// Where a draw command can have touched pixels: its vertices' bounding box within its clip rectangle
// (a window's decorations are drawn under the whole display's clip rectangle, so that alone says little).
bool touched_box(const ImDrawList& list, const ImDrawCmd& cmd, Box& out) {
  if (cmd.UserCallback != nullptr) {  // a callback may draw anywhere it is clipped to
    out = clip_box(cmd.ClipRect);
    return true;
  }
  if (cmd.ElemCount == 0) return false;
  Box b{1e30f, 1e30f, -1e30f, -1e30f};
  const ImDrawIdx* idx = list.IdxBuffer.Data + cmd.IdxOffset;
  for (unsigned e = 0; e < cmd.ElemCount; ++e) {
    const ImVec2 p = list.VtxBuffer.Data[cmd.VtxOffset + idx[e]].pos;
    b = {std::min(b.x0, p.x), std::min(b.y0, p.y), std::max(b.x1, p.x), std::max(b.y1, p.y)};
  }
  const Box c = clip_box(cmd.ClipRect);
  out = {std::max(b.x0, c.x0), std::max(b.y0, c.y0), std::min(b.x1, c.x1), std::min(b.y1, c.y1)};
  return out.x0 < out.x1 && out.y0 < out.y1;
}

// The rectangle of the list's first primitive when it is ImGui's PrimRect in `colour` on the white pixel.
bool background_rect(const ImDrawList& list, ImU32 colour, Box& out) {
  if (list.CmdBuffer.Size == 0) return false;
  const ImDrawCmd& cmd = list.CmdBuffer[0];
  if (cmd.UserCallback != nullptr || cmd.ElemCount < 6) return false;
  if (cmd.TextureId != ImGui::GetIO().Fonts->TexID) return false;
  if (static_cast<int>(cmd.IdxOffset + 6) > list.IdxBuffer.Size) return false;
  const ImDrawIdx* idx = list.IdxBuffer.Data + cmd.IdxOffset;
  const unsigned v = cmd.VtxOffset + idx[0];
  // PrimRect: (a b c) (a c d) with a top-left, b top-right, c bottom-right, d bottom-left
  if (idx[1] != idx[0] + 1 || idx[2] != idx[0] + 2 || idx[3] != idx[0] || idx[4] != idx[0] + 2 ||
      idx[5] != idx[0] + 3)
    return false;
  if (static_cast<int>(v + 4) > list.VtxBuffer.Size) return false;
  const ImDrawVert* q = list.VtxBuffer.Data + v;
  const ImVec2 white = ImGui::GetIO().Fonts->TexUvWhitePixel;
  for (int k = 0; k < 4; ++k)
    if (q[k].col != colour || q[k].uv.x != white.x || q[k].uv.y != white.y) return false;
  if (q[0].pos.y != q[1].pos.y || q[1].pos.x != q[2].pos.x || q[2].pos.y != q[3].pos.y ||
      q[3].pos.x != q[0].pos.x || q[0].pos.x >= q[2].pos.x || q[0].pos.y >= q[2].pos.y)
    return false;
  const Box clip = clip_box(cmd.ClipRect);
  out = {std::max(q[0].pos.x, clip.x0), std::max(q[0].pos.y, clip.y0), std::min(q[2].pos.x, clip.x1),
         std::min(q[2].pos.y, clip.y1)};
  return true;
}

// Redraws the background quad (the first 6 indices of the list's first command) only over `keep`: its
// 4 vertices move to keep[0], each further rectangle gets 4 copies and 6 indices right after them.
void reduce_background(ImDrawList& list, const std::vector<Box>& keep) {
  ImDrawCmd& first = list.CmdBuffer[0];
  if (keep.empty()) {
    first.IdxOffset += 6;
    first.ElemCount -= 6;
    return;
  }
  const unsigned base = first.VtxOffset + list.IdxBuffer[static_cast<int>(first.IdxOffset)];
  const ImDrawVert model = list.VtxBuffer[static_cast<int>(base)];
  auto place = [&](unsigned v, const Box& b) {
    const ImVec2 corners[4] = {{b.x0, b.y0}, {b.x1, b.y0}, {b.x1, b.y1}, {b.x0, b.y1}};
    for (unsigned k = 0; k < 4; ++k) {
      ImDrawVert vert = model;
      vert.pos = corners[k];
      list.VtxBuffer[static_cast<int>(v + k)] = vert;
    }
  };
  place(base, keep[0]);
  std::vector<ImDrawIdx> extra;
  for (std::size_t r = 1; r < keep.size(); ++r) {
    const unsigned v = static_cast<unsigned>(list.VtxBuffer.Size);
    list.VtxBuffer.resize(list.VtxBuffer.Size + 4);
    place(v, keep[r]);
    const auto i = static_cast<ImDrawIdx>(v - first.VtxOffset);
    for (ImDrawIdx k : {0, 1, 2, 0, 2, 3}) extra.push_back(static_cast<ImDrawIdx>(i + k));
  }
  if (extra.empty()) return;
  const int at = static_cast<int>(first.IdxOffset) + 6, n = static_cast<int>(extra.size());
  const int tail = list.IdxBuffer.Size - at;
  list.IdxBuffer.resize(list.IdxBuffer.Size + n);
  std::memmove(list.IdxBuffer.Data + at + n, list.IdxBuffer.Data + at,
               sizeof(ImDrawIdx) * static_cast<std::size_t>(tail));
  std::memcpy(list.IdxBuffer.Data + at, extra.data(), sizeof(ImDrawIdx) * extra.size());
  first.ElemCount += static_cast<unsigned>(extra.size());
  for (int c = 1; c < list.CmdBuffer.Size; ++c)
    list.CmdBuffer[c].IdxOffset += static_cast<unsigned>(extra.size());
}

// Room for the copies: the list's last vertex index (relative to the first command's VtxOffset) must
// stay within ImDrawIdx.
bool fits_indices(const ImDrawList& list, std::size_t rects) {
  const std::size_t last = static_cast<std::size_t>(list.VtxBuffer.Size) + 4 * rects;
  return last - list.CmdBuffer[0].VtxOffset <= static_cast<std::size_t>(static_cast<ImDrawIdx>(-1));
}

constexpr std::size_t kMaxKeptRects = 8;

}  // namespace

CoveredBackgrounds drop_backgrounds_over_clear(ImDrawData& draw_data, ImU32 background) {
  CoveredBackgrounds result;
  if ((background >> IM_COL32_A_SHIFT & 0xFF) != 0xFF) return result;  // only an opaque colour is exact
  std::vector<Box> earlier;  // what the lists drawn so far can have touched, per draw command
  for (int l = 0; l < draw_data.CmdListsCount; ++l) {
    ImDrawList& list = *draw_data.CmdLists[l];
    ++result.windows;
    Box bg{};
    if (background_rect(list, background, bg)) {
      // Where earlier content lies under the background, the background must still paint over it; each
      // such rectangle grown by a pixel (over-painting the clear colour with itself changes nothing).
      std::vector<Box> keep;
      double kept_area = 0;
      for (const Box& b : earlier) {
        if (!overlaps(b, bg)) continue;
        const Box k{std::max(bg.x0, b.x0 - 1), std::max(bg.y0, b.y0 - 1), std::min(bg.x1, b.x1 + 1),
                    std::min(bg.y1, b.y1 + 1)};
        keep.push_back(k);
        kept_area += static_cast<double>(k.x1 - k.x0) * (k.y1 - k.y0);
      }
      const double area = static_cast<double>(bg.x1 - bg.x0) * (bg.y1 - bg.y0);
      if (keep.size() <= kMaxKeptRects && kept_area < 0.5 * area && fits_indices(list, keep.size())) {
        reduce_background(list, keep);
        ++result.dropped;
      }
    }
    Box touched{};
    for (const ImDrawCmd& cmd : list.CmdBuffer)
      if (touched_box(list, cmd, touched)) earlier.push_back(touched);
  }
  return result;
}

}  // namespace haptoscope::widgets
