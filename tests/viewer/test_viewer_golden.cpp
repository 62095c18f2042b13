// Golden PNGs of the key panels at a fixed step, rendered through the real OSMesa path and compared
// with a per-pixel tolerance budget (golden_compare.hpp; tests/data/golden/README.md). The input is
// the committed session tests/data/golden/box_ground.hsession (so a changed recorder does not change
// it) and the database the viewer tests build. On a failure the actual image and a diff image are
// written to <build>/tests/golden_failures/. scripts/update-goldens regenerates the goldens
// (HAPTOSCOPE_UPDATE_GOLDENS=DIR makes these tests write their renders into DIR instead).

#include <cstdlib>

#include "tests/viewer/golden_compare.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

const fs::path kGoldenDir = fs::path(HAPTOSCOPE_TEST_DATA_DIR) / "golden";

struct GoldenCase {
  const char* panel;
  int step;
  const char* size;
};

// Step 2 of 4: a cumulative cloud of earlier steps plus this step's points, hypotheses with history.
const GoldenCase kCases[] = {
    {"timeline", 2, "900x150"},   {"tactile", 2, "640x420"}, {"scene", 2, "560x440"},
    {"hypotheses", 2, "960x320"}, {"plots", 2, "560x440"},
};

std::string golden_name(const GoldenCase& c) {
  return std::string(c.panel) + "_step" + std::to_string(c.step);
}

// A scratch folder with a copy of the golden session (renders store results in it).
fs::path golden_scratch() {
  const fs::path d = scratch_dir();
  fs::copy_file(kGoldenDir / "box_ground.hsession", d / "golden.hsession");
  return d;
}

// Renders one case into `out`; the exit code and output are checked.
bool render_case(const fs::path& scratch, const GoldenCase& c, const fs::path& out) {
  auto r = render((scratch / "golden.hsession").string() + " --db " + (data_dir() / "objects.hdb").string() +
                  " --step " + std::to_string(c.step) + " --panel " + c.panel + " --size " + c.size +
                  " --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.exit_code == 0;
}

TEST(ViewerGolden, CompareCountsOnlyPixelsBeyondTheChannelTolerance) {
  const GoldenBudget budget;  // 8 of 255, 0.1 %
  cv::Mat golden(100, 100, CV_8UC3, cv::Scalar(40, 50, 60));
  cv::Mat actual = golden.clone();
  actual.at<cv::Vec3b>(3, 4)[1] += 8;  // at the tolerance: same
  actual.at<cv::Vec3b>(5, 6)[2] += 9;  // beyond: differs
  GoldenComparison c = compare_to_golden(actual, golden, budget);
  EXPECT_TRUE(c.same_size);
  EXPECT_EQ(c.differing, 1);
  EXPECT_EQ(c.max_channel_diff, 9);
  EXPECT_TRUE(c.within(budget));  // 1 of 10000 pixels = 0.01 %
  EXPECT_EQ(c.diff_image.at<cv::Vec3b>(5, 6), cv::Vec3b(0, 0, 255));
  for (int x = 0; x < 10; ++x) actual.at<cv::Vec3b>(50, x) = cv::Vec3b(255, 255, 255);
  c = compare_to_golden(actual, golden, budget);
  EXPECT_EQ(c.differing, 11);
  EXPECT_FALSE(c.within(budget)) << "11 of 10000 pixels is over 0.1 %";
  EXPECT_FALSE(compare_to_golden(cv::Mat(100, 99, CV_8UC3), golden, budget).within(budget));
}

TEST(ViewerGolden, KeyPanelsMatchTheirGoldens) {
  const fs::path scratch = golden_scratch();
  const char* update_dir = std::getenv("HAPTOSCOPE_UPDATE_GOLDENS");
  const fs::path failures = fs::path(HAPTOSCOPE_BINARY_DIR) / "tests" / "golden_failures";
  const GoldenBudget budget;
  for (const GoldenCase& c : kCases) {
    const std::string name = golden_name(c);
    SCOPED_TRACE(name);
    if (update_dir) {
      fs::create_directories(update_dir);
      render_case(scratch, c, fs::path(update_dir) / (name + ".png"));
      fs::remove(fs::path(update_dir) / (name + ".json"));  // the recipe names scratch paths
      continue;
    }
    const fs::path golden_path = kGoldenDir / (name + ".png");
    ASSERT_TRUE(fs::exists(golden_path)) << golden_path << " is missing: run scripts/update-goldens";
    const fs::path actual_path = scratch / (name + ".png");
    if (!render_case(scratch, c, actual_path)) continue;
    const cv::Mat actual = read_png(actual_path), golden = read_png(golden_path);
    const GoldenComparison cmp = compare_to_golden(actual, golden, budget);
    if (cmp.within(budget)) continue;
    fs::create_directories(failures);
    const fs::path kept = failures / (name + ".actual.png"), diff = failures / (name + ".diff.png");
    fs::copy_file(actual_path, kept, fs::copy_options::overwrite_existing);
    if (!cmp.diff_image.empty()) cv::imwrite(diff.string(), cmp.diff_image);
    ADD_FAILURE() << "golden " << golden_path.string() << ": "
                  << (cmp.same_size
                          ? std::to_string(cmp.differing) + " of " + std::to_string(cmp.total) + " pixels (" +
                                std::to_string(100.0 * cmp.fraction()) + " %) differ by more than " +
                                std::to_string(budget.channel_tolerance) + " in a channel (budget " +
                                std::to_string(100.0 * budget.max_differing_fraction) +
                                " %); largest channel difference " + std::to_string(cmp.max_channel_diff)
                          : "size " + std::to_string(actual.cols) + "x" + std::to_string(actual.rows) +
                                ", golden " + std::to_string(golden.cols) + "x" + std::to_string(golden.rows))
                  << "\n  actual: " << kept.string() << "\n  diff (red: beyond tolerance): " << diff.string()
                  << "\n  if the change is intended, run scripts/update-goldens and look at the new PNGs";
  }
  fs::remove_all(scratch);
}

// The budget is tight enough to tell neighbouring steps apart in the panel with the fewest changing
// pixels between steps (the timeline: a slider knob and a step number).
TEST(ViewerGolden, BudgetTellsAnotherStepFromTheGolden) {
  if (std::getenv("HAPTOSCOPE_UPDATE_GOLDENS")) GTEST_SKIP() << "updating goldens";
  const fs::path scratch = golden_scratch();
  const GoldenBudget budget;
  for (const GoldenCase& c : {kCases[0], kCases[1]}) {
    SCOPED_TRACE(c.panel);
    const fs::path golden_path = kGoldenDir / (golden_name(c) + ".png");
    ASSERT_TRUE(fs::exists(golden_path)) << golden_path << " is missing: run scripts/update-goldens";
    GoldenCase other = c;
    other.step = c.step + 1;
    const fs::path out = scratch / (golden_name(other) + ".png");
    ASSERT_TRUE(render_case(scratch, other, out));
    const GoldenComparison cmp = compare_to_golden(read_png(out), read_png(golden_path), budget);
    EXPECT_TRUE(cmp.same_size);
    EXPECT_FALSE(cmp.within(budget)) << "step " << other.step << " passes as step " << c.step << ": only "
                                     << cmp.differing << " pixels differ";
  }
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
