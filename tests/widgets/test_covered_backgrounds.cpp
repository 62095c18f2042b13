// Window backgrounds reduced to where an earlier window drew (else they only repaint the clear colour)
// (widgets/covered_backgrounds.hpp), on real ImGui draw data (a context without GL: only the font
// atlas is built). The image-level check (byte-identical frames through OSMesa) is in
// tests/viewer/test_viewer_backgrounds.cpp.
#include <gtest/gtest.h>
#include <imgui.h>

#include <vector>

#include "widgets/covered_backgrounds.hpp"

namespace haptoscope::widgets {
namespace {

struct ImGuiFrame {
  ImGuiFrame() {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(800, 600);
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(1)));
    ImGui::GetStyle().WindowRounding = 0.0f;
    ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 1.0f;
    ImGui::NewFrame();
  }
  ~ImGuiFrame() { ImGui::DestroyContext(); }
  static void window(const char* name, float x, float y, float w, float h) {
    ImGui::SetNextWindowPos(ImVec2(x, y));
    ImGui::SetNextWindowSize(ImVec2(w, h));
    ImGui::Begin(name, nullptr, ImGuiWindowFlags_NoSavedSettings);
    ImGui::TextUnformatted("content");
    ImGui::End();
  }
  static ImDrawData& render() {
    ImGui::Render();
    return *ImGui::GetDrawData();
  }
};

struct Quad {
  float x0, y0, x1, y1;
  [[nodiscard]] bool contains(float x, float y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  [[nodiscard]] double area() const { return static_cast<double>(x1 - x0) * (y1 - y0); }
};

// The axis-aligned quads in `colour` on the white pixel at the start of the list's first command.
std::vector<Quad> leading_quads(const ImDrawList& list, ImU32 colour) {
  std::vector<Quad> quads;
  const ImDrawCmd& cmd = list.CmdBuffer[0];
  for (unsigned e = 0; e + 6 <= cmd.ElemCount; e += 6) {
    const ImDrawVert* v[6];
    for (int k = 0; k < 6; ++k)
      v[k] = &list.VtxBuffer[static_cast<int>(cmd.VtxOffset +
                                              list.IdxBuffer[static_cast<int>(cmd.IdxOffset + e + k)])];
    bool same = true;
    for (const ImDrawVert* x : v)
      same = same && x->col == colour && x->uv.x == ImGui::GetIO().Fonts->TexUvWhitePixel.x;
    if (!same) break;
    quads.push_back({v[0]->pos.x, v[0]->pos.y, v[2]->pos.x, v[2]->pos.y});
  }
  return quads;
}

bool covered(const std::vector<Quad>& quads, float x, float y) {
  for (const Quad& q : quads)
    if (q.contains(x, y)) return true;
  return false;
}

TEST(CoveredBackgrounds, BackgroundsStayOnlyWhereAnEarlierWindowDrew) {
  ImGuiFrame frame;
  ImGuiFrame::window("left", 0, 0, 400, 300);
  ImGuiFrame::window("right", 400, 0, 400, 300);
  ImGuiFrame::window("over both", 300, 200, 200, 200);  // drawn after (above) both, overlaps them
  ImDrawData& d = ImGuiFrame::render();
  ASSERT_EQ(d.CmdListsCount, 3);
  const ImU32 bg = ImGui::GetColorU32(ImGuiCol_WindowBg);
  std::vector<std::vector<Quad>> before;
  for (int l = 0; l < 3; ++l) before.push_back(leading_quads(*d.CmdLists[l], bg));
  for (const auto& q : before) ASSERT_EQ(q.size(), 1u);  // each window's background, whole
  const CoveredBackgrounds r = drop_backgrounds_over_clear(d, bg);
  EXPECT_EQ(r.windows, 3);
  EXPECT_EQ(r.dropped, 3);
  // left: nothing was drawn before it, so no background is drawn
  EXPECT_TRUE(leading_quads(*d.CmdLists[0], bg).empty());
  // right: only a thin strip along its left border, where the left window's border (anti-aliased) lies
  const std::vector<Quad> right = leading_quads(*d.CmdLists[1], bg);
  double right_area = 0;
  for (const Quad& q : right) right_area += q.area();
  EXPECT_GT(right_area, 0.0);
  EXPECT_LT(right_area, 0.02 * before[1][0].area());
  for (float y = before[1][0].y0 + 0.5f; y < before[1][0].y1; y += 7)
    EXPECT_TRUE(covered(right, 400.5f, y)) << y;
  EXPECT_FALSE(covered(right, 600, 150));
  // over both: its background stays over everything the two windows drew beneath it, not elsewhere
  const std::vector<Quad> over = leading_quads(*d.CmdLists[2], bg);
  const Quad whole = before[2][0];
  for (float y = whole.y0 + 0.5f; y < whole.y1; y += 3)
    for (float x = whole.x0 + 0.5f; x < whole.x1; x += 3)
      if (y < 300) {
        EXPECT_TRUE(covered(over, x, y)) << x << "," << y;
      }
  EXPECT_FALSE(covered(over, 400, 350));  // below the two windows: the clear colour is already there
  // the draw data still refers to valid vertices and indices
  for (int l = 0; l < 3; ++l) {
    const ImDrawList& list = *d.CmdLists[l];
    for (const ImDrawCmd& c : list.CmdBuffer) {
      ASSERT_LE(static_cast<int>(c.IdxOffset + c.ElemCount), list.IdxBuffer.Size);
      for (unsigned e = 0; e < c.ElemCount; ++e)
        ASSERT_LT(static_cast<int>(c.VtxOffset + list.IdxBuffer[static_cast<int>(c.IdxOffset + e)]),
                  list.VtxBuffer.Size);
    }
  }
}

TEST(CoveredBackgrounds, NothingIsDroppedForAnotherOrATranslucentColour) {
  {
    ImGuiFrame frame;
    ImGuiFrame::window("a", 0, 0, 400, 300);
    ImDrawData& d = ImGuiFrame::render();
    EXPECT_EQ(drop_backgrounds_over_clear(d, IM_COL32(1, 2, 3, 255)).dropped, 0);  // not its colour
    const ImU32 translucent = ImGui::GetColorU32(ImGuiCol_WindowBg) & ~IM_COL32_A_MASK;
    EXPECT_EQ(drop_backgrounds_over_clear(d, translucent | (200u << IM_COL32_A_SHIFT)).dropped, 0);
  }
  {
    ImGuiFrame frame;
    ImGui::GetStyle().WindowRounding = 6.0f;  // a rounded background is not a 4-vertex rectangle
    ImGuiFrame::window("rounded", 0, 0, 400, 300);
    ImDrawData& d = ImGuiFrame::render();
    EXPECT_EQ(drop_backgrounds_over_clear(d, ImGui::GetColorU32(ImGuiCol_WindowBg)).dropped, 0);
  }
}

}  // namespace
}  // namespace haptoscope::widgets
