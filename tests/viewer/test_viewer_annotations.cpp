// The Annotations and A/B comparison panels through the real OSMesa path (haptoscope-render with
// scripted ImGui input, --input): a click on "accept hypothesis" writes the same ground truth to the
// session file as `haptoscope annotate --accept-hypothesis` does from the stored results; Ctrl+Z undoes
// it and Ctrl+Shift+Z redoes it; a session another editor holds opens read-only (banner, no edits);
// labelling a step invalid makes the results stale until Re-run; the A/B panel draws two different
// curves for two parameter sets.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>

#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

nlohmann::json annotations_of(const fs::path& session) {
  auto r = run_command(std::string(HAPTOSCOPE_EXE) + " annotate " + session.string() + " --list --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output, nullptr, false);
}

CommandRun render_with_input(const fs::path& scratch, const std::string& panel, int step,
                             const nlohmann::json& script, const std::string& out) {
  write_json(scratch / "script.json", script);
  return render(session_args(scratch) + " --step " + std::to_string(step) + " --panel " + panel +
                " --size 600x900 --input " + (scratch / "script.json").string() + " --out " +
                (scratch / out).string());
}

// Pixels within `tol` of an RGB colour (the image is BGR).
int count_colour(const cv::Mat& bgr, int r, int g, int b, int tol = 12) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[0] - b) <= tol) ++n;
    }
  return n;
}

TEST(ViewerAnnotations, AcceptHypothesisWritesTheGroundTruthAndUndoRedoRestoreIt) {
  const fs::path scratch = scratch_dir();
  ASSERT_TRUE(annotations_of(scratch / "box.hsession")["ground_truth"]["poses"].empty());

  auto accepted =
      render_with_input(scratch, "annotations", 2,
                        {{{"frames", 2}}, {{"click", "annotations.accept"}}, {{"frames", 2}}}, "a.png");
  ASSERT_EQ(accepted.exit_code, 0) << accepted.output;
  const nlohmann::json after = annotations_of(scratch / "box.hsession");
  ASSERT_EQ(after["ground_truth"]["object"], "box");
  const auto& poses = after["ground_truth"]["poses"];
  ASSERT_EQ(poses.size(), 2u) << after.dump(2);  // step 2 and, propagated (static object), step 3
  EXPECT_EQ(poses[0]["step"], 2);
  EXPECT_EQ(poses[1]["step"], 3);
  EXPECT_EQ(poses[0]["T_world_object"], poses[1]["T_world_object"]);

  // Reference: the CLI accepts the top-1 of the stored run at step 2 on a fresh copy of the session.
  fs::copy_file(data_dir() / "box.hsession", scratch / "cli.hsession");
  auto cli = run_command(std::string(HAPTOSCOPE_EXE) + " annotate " + (scratch / "cli.hsession").string() +
                         " --accept-hypothesis 2:1 --propagate --method bricpsf " + kLightParams);
  ASSERT_EQ(cli.exit_code, 0) << cli.output;
  const nlohmann::json reference = annotations_of(scratch / "cli.hsession");
  ASSERT_EQ(reference["ground_truth"]["poses"].size(), 2u);
  for (int i = 0; i < 16; ++i)
    EXPECT_NEAR(poses[0]["T_world_object"][i].get<double>(),
                reference["ground_truth"]["poses"][0]["T_world_object"][i].get<double>(), 1e-9)
        << "matrix entry " << i;
  EXPECT_EQ(reference["ground_truth"]["object"], "box");

  auto undone = render_with_input(scratch, "annotations", 2,
                                  {{{"frames", 2}}, {{"key", "Z"}, {"ctrl", true}}}, "u.png");
  ASSERT_EQ(undone.exit_code, 0) << undone.output;
  const nlohmann::json after_undo = annotations_of(scratch / "box.hsession");
  EXPECT_TRUE(after_undo["ground_truth"]["poses"].empty()) << after_undo.dump(2);
  EXPECT_TRUE(after_undo["ground_truth"]["object"].is_null()) << after_undo.dump(2);

  auto redone = render_with_input(
      scratch, "annotations", 2, {{{"frames", 2}}, {{"key", "Z"}, {"ctrl", true}, {"shift", true}}}, "r.png");
  ASSERT_EQ(redone.exit_code, 0) << redone.output;
  EXPECT_EQ(annotations_of(scratch / "box.hsession")["ground_truth"], after["ground_truth"]);
  fs::remove_all(scratch);
}

TEST(ViewerAnnotations, ASessionAnotherEditorHoldsOpensReadOnlyWithABanner) {
  const fs::path scratch = scratch_dir();
  // Another editor: the advisory flock on the sidecar (core/annotation/annotation_lock.hpp).
  const std::string sidecar = (scratch / "box.hsession").string() + "-annotating";
  const int fd = ::open(sidecar.c_str(), O_CREAT | O_RDWR, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  auto r = render_with_input(scratch, "annotations", 2, {{{"frames", 2}}, {{"click", "annotations.accept"}}},
                             "ro.png");
  ::flock(fd, LOCK_UN);
  ::close(fd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(annotations_of(scratch / "box.hsession")["ground_truth"]["poses"].empty())
      << "edits must be off";
  const cv::Mat image = read_png(scratch / "ro.png");
  ASSERT_FALSE(image.empty());
  EXPECT_GT(count_colour(image, 255, 199, 76, 30), 50) << "the read-only banner (amber text) is missing";

  // Without the other editor: no banner.
  auto w = render(session_args(scratch) + " --step 2 --panel annotations --size 600x900 --out " +
                  (scratch / "rw.png").string());
  ASSERT_EQ(w.exit_code, 0) << w.output;
  EXPECT_LT(count_colour(read_png(scratch / "rw.png"), 255, 199, 76, 30), 5);
  fs::remove_all(scratch);
}

TEST(ViewerAnnotations, AnInvalidStepMakesTheResultsStaleUntilReRun) {
  const fs::path scratch = scratch_dir();
  auto stale = render_with_input(
      scratch, "annotations", 1,
      {{{"frames", 2}}, {{"click", "annotations.step_label.invalid"}}, {{"frames", 2}}}, "stale.png");
  ASSERT_EQ(stale.exit_code, 0) << stale.output;
  EXPECT_EQ(annotations_of(scratch / "box.hsession")["step_labels"][0]["label"], "invalid");
  EXPECT_GT(count_colour(read_png(scratch / "stale.png"), 255, 140, 64, 30), 50)
      << "no \"results stale\" banner";

  // A new viewer runs the annotated session with the new annotation hash: not stale.
  auto fresh = render(session_args(scratch) + " --step 1 --panel annotations --size 600x900 --out " +
                      (scratch / "fresh.png").string());
  ASSERT_EQ(fresh.exit_code, 0) << fresh.output;
  EXPECT_LT(count_colour(read_png(scratch / "fresh.png"), 255, 140, 64, 30), 5);
  // Undo, then Re-run in the same viewer clears the banner again.
  auto rerun = render_with_input(scratch, "annotations", 1,
                                 {{{"frames", 2}},
                                  {{"click", "annotations.undo"}},
                                  {{"frames", 2}},
                                  {{"click", "annotations.rerun"}},
                                  {{"frames", 2}}},
                                 "rerun.png");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_TRUE(annotations_of(scratch / "box.hsession")["step_labels"].empty());
  EXPECT_LT(count_colour(read_png(scratch / "rerun.png"), 255, 140, 64, 30), 5);
  fs::remove_all(scratch);
}

TEST(ViewerAbCompare, TwoParameterSetsGiveTwoDifferentCurvesOnOnePlot) {
  const fs::path scratch = scratch_dir();
  auto first = render(session_args(scratch) + " --step 3 --panel ab_compare --size 900x600 --out " +
                      (scratch / "first.png").string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  nlohmann::json recipe = read_json(scratch / "first.json");
  ASSERT_TRUE(recipe["panel_settings"].contains("ab_compare"));
  auto& ab = recipe["panel_settings"]["ab_compare"];
  ab["b_method"] = "bricpsf";  // the same method as A with another parameter set
  ab["b_params"]["num_triplets"] = 1;
  ab["b_params"]["registrations_per_triplet"] = 5;
  write_json(scratch / "ab.json", recipe);
  auto f = figure((scratch / "ab.json").string() + " --out " + (scratch / "ab.png").string());
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const nlohmann::json out = read_json(scratch / "ab.json");
  const auto& curves = out["panel_settings"]["ab_compare"]["curves"];
  ASSERT_EQ(curves["a"].size(), 4u);
  ASSERT_EQ(curves["b"].size(), 4u);
  EXPECT_EQ(out["panel_settings"]["ab_compare"]["b_params"]["num_triplets"], 1);
  EXPECT_NE(curves["a"], curves["b"]) << curves.dump();

  const cv::Mat image = read_png(scratch / "ab.png");
  ASSERT_FALSE(image.empty());
  const int orange = count_colour(image, 255, 140, 40), blue = count_colour(image, 60, 170, 255);
  EXPECT_GT(orange, 100) << "curve A";
  EXPECT_GT(blue, 100) << "curve B";
  // Not empty: the panel draws text and a plot, far from a uniform background.
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 20.0);
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
