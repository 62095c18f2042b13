// EGL as the alternative headless provider (issue 5 §1): `--gl egl` (or HAPTOSCOPE_GL=egl) renders
// through haptoscope-render-egl (Mesa's surfaceless platform, a pbuffer) with the same frame code;
// on this machine its images are the OSMesa ones byte for byte (DESIGN.md "Rendering").

#include <opencv2/imgproc.hpp>

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

int differing_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || a.size() != b.size()) return -1;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff.reshape(1));
}

TEST(ViewerEgl, EglRendersTheSameImageAsOsMesa) {
  const fs::path scratch = scratch_dir();
  for (const std::string panel : {"window", "scene"}) {
    auto osmesa = render(session_args(scratch) + " --step 2 --panel " + panel + " --size 800x560 --out " +
                         (scratch / (panel + "_osmesa.png")).string());
    ASSERT_EQ(osmesa.exit_code, 0) << osmesa.output;
    auto egl = render(session_args(scratch) + " --step 2 --panel " + panel +
                      " --size 800x560 --gl egl --out " + (scratch / (panel + "_egl.png")).string());
    ASSERT_EQ(egl.exit_code, 0) << egl.output;
    const cv::Mat a = read_png(scratch / (panel + "_osmesa.png")),
                  b = read_png(scratch / (panel + "_egl.png"));
    ASSERT_EQ(a.cols, 800);
    ASSERT_EQ(b.cols, 800);
    EXPECT_EQ(differing_pixels(a, b), 0) << panel;
    // Not an empty frame: the 3-D view and the panels are drawn (many distinct colours).
    cv::Mat grey;
    cv::cvtColor(b, grey, cv::COLOR_BGR2GRAY);
    double low = 0, high = 0;
    cv::minMaxLoc(grey, &low, &high);
    EXPECT_GT(high - low, 100) << panel;
  }
  // The environment variable chooses it too, and `figure` takes --gl.
  auto env =
      run_command("env -u DISPLAY HAPTOSCOPE_GL=egl " + std::string(HAPTOSCOPE_RENDER_EXE) + " figure " +
                  (scratch / "scene_osmesa.json").string() + " --out " + (scratch / "env.png").string());
  ASSERT_EQ(env.exit_code, 0) << env.output;
  EXPECT_EQ(differing_pixels(read_png(scratch / "scene_osmesa.png"), read_png(scratch / "env.png")), 0);
  auto bad =
      figure((scratch / "scene_osmesa.json").string() + " --gl vulkan --out " + (scratch / "v.png").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--gl: expected osmesa or egl, got \"vulkan\""), std::string::npos) << bad.output;
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
