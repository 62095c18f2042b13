// The Tactile Images colour bar's tick labels (widgets/colour_bar_labels.hpp) and the free-space opacity
// slider's fit (widgets/slider_fit.hpp), with a fixed width per character (the panel passes ImGui's).
#include <gtest/gtest.h>

#include <array>

#include "widgets/colour_bar_labels.hpp"
#include "widgets/slider_fit.hpp"

namespace haptoscope::widgets {
namespace {

const TextWidth kEightPerChar = [](const std::string& t) { return 8.0f * static_cast<float>(t.size()); };
constexpr float kGap = 15.0f;

void expect_no_overlap(const std::vector<BarLabel>& labels, float width) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_GE(labels[i].x0, 0.0f) << labels[i].text << " at width " << width;
    EXPECT_LE(labels[i].x1, width) << labels[i].text << " at width " << width;
    EXPECT_FLOAT_EQ(labels[i].x1 - labels[i].x0, kEightPerChar(labels[i].text));
    for (std::size_t j = i + 1; j < labels.size(); ++j)
      EXPECT_TRUE(labels[i].x1 + kGap <= labels[j].x0 || labels[j].x1 + kGap <= labels[i].x0)
          << labels[i].text << " [" << labels[i].x0 << ", " << labels[i].x1 << "] and " << labels[j].text
          << " [" << labels[j].x0 << ", " << labels[j].x1 << "] at width " << width;
  }
}

TEST(ColourBarLabels, NeverOverlapAndStayInsideTheBarAtAnyWidth) {
  for (float width : {12.0f, 40.0f, 60.0f, 100.0f, 160.0f, 240.0f, 320.0f, 640.0f, 1600.0f})
    for (double foam_mm : {4.0, 3.0, 2.5, 12.0})
      expect_no_overlap(colour_bar_labels(foam_mm, width, kGap, kEightPerChar), width);
}

TEST(ColourBarLabels, WideBarsGetFinerTicksThanNarrowOnes) {
  const auto wide = colour_bar_labels(4.0, 1600.0f, kGap, kEightPerChar);
  const auto medium = colour_bar_labels(4.0, 320.0f, kGap, kEightPerChar);
  const auto narrow = colour_bar_labels(4.0, 60.0f, kGap, kEightPerChar);
  ASSERT_EQ(wide.size(), 9u);  // every 0.5 mm: 0, 0.5, ..., 4 mm
  EXPECT_EQ(wide.front().text, "0");
  EXPECT_EQ(wide[1].text, "0.5");
  EXPECT_EQ(wide.back().text, "4 mm");
  EXPECT_LT(medium.size(), wide.size());
  EXPECT_GE(medium.size(), 3u);
  ASSERT_EQ(narrow.size(), 2u);  // the ends only: "0" and "4 mm"
  EXPECT_EQ(narrow.back().text, "4 mm");
  EXPECT_FLOAT_EQ(narrow.back().x1, 60.0f);  // right-aligned at the bar's end
  // Each label sits under its value (centred, clamped into the bar).
  for (const BarLabel& l : wide) {
    const float centre = static_cast<float>(1600.0 * l.value_mm / 4.0);
    EXPECT_TRUE(l.x0 <= centre && centre <= l.x1) << l.text;
  }
}

TEST(ColourBarLabels, TooNarrowForBothEndsShowsZeroAloneThenNothing) {
  const auto zero = colour_bar_labels(4.0, 40.0f, kGap, kEightPerChar);
  ASSERT_EQ(zero.size(), 1u);
  EXPECT_EQ(zero.front().text, "0 mm");
  EXPECT_TRUE(colour_bar_labels(4.0, 20.0f, kGap, kEightPerChar).empty());
  EXPECT_TRUE(colour_bar_labels(0.0, 600.0f, kGap, kEightPerChar).empty());
}

TEST(ColourBarLabels, AnEndNotOnAStepIsLabelledAndTheCrowdingTickDropped) {
  const auto labels = colour_bar_labels(2.7, 1000.0f, kGap, kEightPerChar);
  ASSERT_GE(labels.size(), 3u);
  EXPECT_EQ(labels.back().text, "2.7 mm");
  EXPECT_DOUBLE_EQ(labels.back().value_mm, 2.7);
  EXPECT_DOUBLE_EQ(labels[labels.size() - 2].value_mm, 2.0);  // 2.5 would crowd 2.7
}

constexpr std::array<const char*, 2> kFormats = {"opacity %.2f", "%.2f"};

TEST(SliderFit, TheFrameHoldsTheWholeTextWhenTheRowAllows) {
  const SliderFit fit = fit_slider(kFormats, 1.0f, 500.0f, 4.0f, kEightPerChar);
  EXPECT_STREQ(fit.format, "opacity %.2f");
  EXPECT_FLOAT_EQ(fit.text_width, 8.0f * 12);  // "opacity 1.00"
  EXPECT_FLOAT_EQ(fit.width, fit.text_width + 8.0f);
}

TEST(SliderFit, ANarrowRowTakesTheShortFormatThenClipsOnlyWhenNothingFits) {
  const SliderFit short_fit = fit_slider(kFormats, 1.0f, 60.0f, 4.0f, kEightPerChar);
  EXPECT_STREQ(short_fit.format, "%.2f");
  EXPECT_LE(short_fit.text_width + 8.0f, short_fit.width);
  EXPECT_LE(short_fit.width, 60.0f);
  const SliderFit tiny = fit_slider(kFormats, 1.0f, 20.0f, 4.0f, kEightPerChar);
  EXPECT_STREQ(tiny.format, "%.2f");
  EXPECT_FLOAT_EQ(tiny.width, 20.0f);
}

}  // namespace
}  // namespace haptoscope::widgets
