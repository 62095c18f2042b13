// Leaving out the window backgrounds that only repaint the clear colour (widgets/covered_backgrounds.hpp)
// changes no pixel: the whole window and single panels, rendered through the real OSMesa path with the
// backgrounds left out (the default) and with every background drawn (HAPTOSCOPE_ALL_BACKGROUNDS), are
// byte-identical. That the backgrounds are found and dropped on real draw data is
// tests/widgets/test_covered_backgrounds.cpp.

#include <opencv2/core.hpp>

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

cv::Mat render_with(const fs::path& scratch, const std::string& what, bool all_backgrounds) {
  const fs::path out = scratch / (what + (all_backgrounds ? "_all.png" : "_skip.png"));
  const std::string env =
      all_backgrounds ? "env -u DISPLAY HAPTOSCOPE_ALL_BACKGROUNDS=1 " : "env -u DISPLAY ";
  const std::string panel = what == "window" ? " --size 1600x1000" : " --panel " + what + " --size 700x500";
  auto r = run_command(env + HAPTOSCOPE_RENDER_EXE + " render " + session_args(scratch) + " --step 2" +
                       panel + " --out " + out.string() + " " + kLightParams);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_png(out);
}

TEST(ViewerBackgrounds, LeavingOutCoveredBackgroundsChangesNoPixel) {
  const fs::path scratch = scratch_dir();
  for (const std::string what : {"window", "parameters", "tactile", "hypotheses"}) {
    const cv::Mat skipped = render_with(scratch, what, false), all = render_with(scratch, what, true);
    ASSERT_FALSE(skipped.empty()) << what;
    ASSERT_EQ(skipped.size(), all.size()) << what;
    cv::Mat diff;
    cv::absdiff(skipped, all, diff);
    EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << what << ": pixels differ";
  }
}

}  // namespace
}  // namespace haptoscope::viewer_test
