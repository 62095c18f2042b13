// The selected hypothesis in the 3-D Scene through the real OSMesa path: with only the hypothesis
// layer shown, the rendered pixels are where the selected hypothesis's object points project at its
// stored pose with the recorded camera (pinhole projection computed here), and not where the top-1's
// differently placed object would be. The hypotheses come from the run the renderer stored in the
// session; the object points from the database.

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "core/database/database.hpp"
#include "core/session/results_store.hpp"
#include "tests/viewer/scene_projection.hpp"
#include "tests/viewer/stored_run_key.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

geometry::Pose pose_of(const std::array<double, 16>& row_major) {
  geometry::Pose T = geometry::Pose::Identity();
  T.matrix() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(row_major.data());
  return T;
}

// Pixels within `radius` of the projection of some point at T (the expected coverage), in the view.
cv::Mat expected_mask(const View& view, const geometry::Cloud& points, const geometry::Pose& T, int radius,
                      cv::Size size, int& projected) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  projected = 0;
  for (const auto& p : points) {
    double px = 0, py = 0;
    if (!project(view, T * p, px, py)) continue;
    if (px < view.x || py < view.y || px >= view.x + view.w || py >= view.y + view.h) continue;
    ++projected;
    cv::circle(mask, cv::Point(static_cast<int>(px), static_cast<int>(py)), radius, cv::Scalar(255), -1);
  }
  return mask;
}

double overlap(const cv::Mat& a, const cv::Mat& b) {  // intersection over union of two masks
  cv::Mat i, u;
  cv::bitwise_and(a, b, i);
  cv::bitwise_or(a, b, u);
  const int n = cv::countNonZero(u);
  return n > 0 ? static_cast<double>(cv::countNonZero(i)) / n : 0.0;
}

TEST(ViewerSelection, SelectedHypothesisCoversWhereItsObjectProjects) {
  const fs::path scratch = scratch_dir();
  constexpr int kStep = 2;
  auto first = render(session_args(scratch) + " --step " + std::to_string(kStep) +
                      " --panel scene --size 520x440 --out " + (scratch / "first.png").string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  nlohmann::json recipe = read_json(scratch / "first.json");
  auto run =
      session::load_results((scratch / "box.hsession").string(), recipe.at("method").get<std::string>(),
                            stored_params_hash(scratch / "box.hsession", recipe));
  ASSERT_TRUE(run) << run.error().message;
  ASSERT_TRUE(run->has_value()) << "the render stored no run";
  const auto& hypotheses = (*run)->steps.at(kStep).hypotheses;
  ASSERT_GE(hypotheses.size(), 2u);
  auto db = database::load_database((data_dir() / "objects.hdb").string());
  ASSERT_TRUE(db) << db.error().message;
  auto points_of = [&](const session::StoredHypothesis& h) -> const geometry::Cloud& {
    const auto index = db->find(h.object);
    EXPECT_TRUE(index.has_value()) << h.object;
    return db->objects.at(index.value_or(0)).model.fine_points;
  };

  const View view = view_from_recipe(recipe);
  const cv::Size size(520, 440);
  int projected = 0;
  const cv::Mat top1 = expected_mask(view, points_of(hypotheses[0]), pose_of(hypotheses[0].T_world_object), 3,
                                     size, projected);
  // Select the hypothesis whose footprint differs most from the top-1's (the scene's default).
  std::size_t chosen = 1;
  double chosen_overlap = 2.0;
  for (std::size_t i = 1; i < hypotheses.size(); ++i) {
    const double o = overlap(top1, expected_mask(view, points_of(hypotheses[i]),
                                                 pose_of(hypotheses[i].T_world_object), 3, size, projected));
    if (projected >= 100 && o < chosen_overlap) chosen_overlap = o, chosen = i;  // in view, elsewhere
  }
  ASSERT_LT(chosen_overlap, 0.5)
      << "every hypothesis covers the top-1's region: the test cannot tell them apart";
  const auto& selected = hypotheses[chosen];

  // Only the hypothesis layer, the chosen one selected, the same camera (the recipe's).
  recipe["selected_hypothesis"] = selected.id;
  // (Surfaces off where the scene has them: the object mesh and the pads; the object's points on.)
  for (const char* layer :
       {"contacts", "current_step", "free_space", "ground_truth", "mesh", "pads", "pad_images"})
    recipe["panel_settings"]["scene"]["layers"][layer] = false;
  recipe["panel_settings"]["scene"]["layers"]["hypothesis"] = true;
  recipe["panel_settings"]["scene"]["layers"]["hypothesis_points"] = true;
  write_json(scratch / "edited.json", recipe);
  auto f = figure((scratch / "edited.json").string() + " --out " + (scratch / "selected.png").string());
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const nlohmann::json shown = read_json(scratch / "selected.json");
  EXPECT_EQ(shown["selected_hypothesis"], selected.id);
  const cv::Mat image = read_png(scratch / "selected.png");
  ASSERT_EQ(image.size(), size);
  const View rendered_view = view_from_recipe(shown);
  ASSERT_NEAR(rendered_view.x, view.x, 0.5);
  ASSERT_NEAR(rendered_view.w, view.w, 0.5);

  cv::Mat drawn(size, CV_8U, cv::Scalar(0));
  for (int y = static_cast<int>(view.y) + 1; y < static_cast<int>(view.y + view.h) - 1; ++y)
    for (int x = static_cast<int>(view.x) + 1; x < static_cast<int>(view.x + view.w) - 1; ++x)
      if (!is_background(image.at<cv::Vec3b>(y, x))) drawn.at<std::uint8_t>(y, x) = 255;
  const int drawn_pixels = cv::countNonZero(drawn);
  const cv::Mat expected =
      expected_mask(view, points_of(selected), pose_of(selected.T_world_object), 3, size, projected);
  ASSERT_GT(projected, 100) << "the selected object should be in view";
  ASSERT_GT(drawn_pixels, 300);

  // Nearly every drawn pixel lies within 3 px of a projected point of the selected object ...
  cv::Mat stray;
  cv::bitwise_and(drawn, ~expected, stray);
  EXPECT_LT(cv::countNonZero(stray), drawn_pixels / 50) << cv::countNonZero(stray) << " of " << drawn_pixels
                                                        << " drawn pixels are away from the selected object";
  // ... and nearly every point's projection has a drawn pixel within 1 px (the points are 2.5 px).
  cv::Mat drawn_near;
  cv::dilate(drawn, drawn_near, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  const cv::Mat centres =
      expected_mask(view, points_of(selected), pose_of(selected.T_world_object), 0, size, projected);
  cv::Mat covered;
  cv::bitwise_and(centres, drawn_near, covered);
  EXPECT_GE(cv::countNonZero(covered), cv::countNonZero(centres) * 95 / 100)
      << cv::countNonZero(covered) << " of " << cv::countNonZero(centres) << " projected pixels drawn";
  // Not the top-1's region: the selection is what the layer shows.
  cv::Mat on_top1;
  cv::bitwise_and(drawn, top1, on_top1);
  EXPECT_LT(cv::countNonZero(on_top1), drawn_pixels * 3 / 4)
      << "the drawn pixels look like the top-1's object, not the selection's";
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
