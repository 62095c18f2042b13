// An edited ground truth is the viewer's ground truth everywhere (issue 7), through the real OSMesa
// path: after `annotate --import` moves the object's pose at step 1 by 2 cm along world x, the 3-D
// Scene's ghost (rendered alone) moves by the projection of that shift (the test projects with the
// recipe's camera itself), the Hypotheses table's pose errors are those against the edited pose
// (brute force over the database's fine points), and the Plots CSV follows it; an undo inside the
// viewer (Ctrl+Z, no re-run) brings the table back to the recorded pose's errors.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/database/database.hpp"
#include "core/session/session_store.hpp"
#include "tests/viewer/scene_projection.hpp"
#include "tests/viewer/viewer_test_support.hpp"

namespace haptoscope::viewer_test {
namespace {

nlohmann::json row_major(const Eigen::Matrix4d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 16; ++i) a.push_back(m(i / 4, i % 4));
  return a;
}

Eigen::Matrix4d matrix_of(const nlohmann::json& j) {
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = j[static_cast<std::size_t>(i)].get<double>();
  return m;
}

// Centroid (pixels) of the non-background pixels of the scene's view rect; count in `n`.
Eigen::Vector2d drawn_centroid(const cv::Mat& bgr, const View& v, int& n) {
  Eigen::Vector2d sum(0, 0);
  n = 0;
  for (int y = static_cast<int>(v.y); y < static_cast<int>(v.y + v.h) && y < bgr.rows; ++y)
    for (int x = static_cast<int>(v.x); x < static_cast<int>(v.x + v.w) && x < bgr.cols; ++x)
      if (!is_background(bgr.at<cv::Vec3b>(y, x))) {
        sum += Eigen::Vector2d(x, y);
        ++n;
      }
  return n > 0 ? Eigen::Vector2d(sum / n) : sum;
}

// Mean over the object's fine points of |T_true p - T_est p| (METHOD.md §11), in mm.
double pose_error_mm(const geometry::Cloud& points, const Eigen::Matrix4d& T_true,
                     const Eigen::Matrix4d& T_est) {
  double sum = 0;
  for (const auto& p : points) {
    const Eigen::Vector4d h(p.x(), p.y(), p.z(), 1.0);
    sum += (T_true * h - T_est * h).head<3>().norm();
  }
  return 1000.0 * sum / static_cast<double>(points.size());
}

// The Hypotheses table's rows (rank, object, pose_error_mm) of a render at step 1.
nlohmann::json table_rows(const fs::path& scratch, const std::string& name, const std::string& input = "") {
  auto r =
      render(session_args(scratch) + " --step 1 --panel hypotheses --size 900x600" +
             (input.empty() ? "" : " --input " + input) + " --out " + (scratch / (name + ".png")).string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_json(scratch / (name + ".json"))["panel_settings"]["hypotheses"]["rows"];
}

// Checked by hand too (box session, step 1, +2 cm along x): the ghost moved right by the projected
// shift, the true object's rows went 47.97/20.63/36.93/45.10 mm -> 49.48/20.54/41.16/48.20 mm, and
// Ctrl+Z brought back 47.97/20.63/36.93/45.10.
TEST(ViewerGroundTruthEdit, TheGhostThePoseErrorsAndThePlotsFollowTheEditedGroundTruth) {
  const fs::path scratch = scratch_dir();
  const fs::path session_path = scratch / "box.hsession";
  auto session = session::read_session(session_path.string());
  ASSERT_TRUE(session.ok()) << session.error().message;
  ASSERT_TRUE(session->has_ground_truth);
  const Eigen::Matrix4d recorded = session->ground_truth.T_world_object[1].matrix();
  Eigen::Matrix4d moved = recorded;
  moved(0, 3) += 0.02;  // 2 cm along world x

  // The scene with the ghost alone (every other layer off), camera fixed by the recipe.
  auto look = render(session_args(scratch) + " --step 1 --panel scene --size 640x480 --out " +
                     (scratch / "look.png").string());
  ASSERT_EQ(look.exit_code, 0) << look.output;
  nlohmann::json recipe = read_json(scratch / "look.json");
  auto& layers = recipe["panel_settings"]["scene"]["layers"];
  for (const char* off : {"contacts", "current_step", "free_space", "hypothesis", "pads", "mesh"})
    layers[off] = false;
  layers["ground_truth"] = true;
  write_json(scratch / "ghost.json", recipe);
  auto before = figure((scratch / "ghost.json").string() + " --out " + (scratch / "before.png").string());
  ASSERT_EQ(before.exit_code, 0) << before.output;
  const nlohmann::json table_before = table_rows(scratch, "table_before");

  // Edit the ground truth of step 1 only (one import, one edit).
  const nlohmann::json edit = {{"format", "haptoscope.annotations.v1"},
                               {"ground_truth",
                                {{"object", session->ground_truth.object},
                                 {"poses", {{{"step", 1}, {"T_world_object", row_major(moved)}}}}}}};
  write_json(scratch / "edit.json", edit);
  auto imported = run_command(std::string(HAPTOSCOPE_EXE) + " annotate " + session_path.string() +
                              " --import " + (scratch / "edit.json").string());
  ASSERT_EQ(imported.exit_code, 0) << imported.output;
  auto after = figure((scratch / "ghost.json").string() + " --out " + (scratch / "after.png").string());
  ASSERT_EQ(after.exit_code, 0) << after.output;

  // Pixels: the ghost's image moved by the projected shift of the object's origin.
  const View view = view_from_recipe(recipe);
  int n_before = 0, n_after = 0;
  const Eigen::Vector2d c_before = drawn_centroid(read_png(scratch / "before.png"), view, n_before);
  const Eigen::Vector2d c_after = drawn_centroid(read_png(scratch / "after.png"), view, n_after);
  ASSERT_GT(n_before, 200) << "no ghost drawn";
  ASSERT_GT(n_after, 200) << "no ghost drawn after the edit";
  double ox = 0, oy = 0, mx = 0, my = 0;
  ASSERT_TRUE(project(view, recorded.block<3, 1>(0, 3), ox, oy));
  ASSERT_TRUE(project(view, moved.block<3, 1>(0, 3), mx, my));
  const Eigen::Vector2d expected(mx - ox, my - oy);
  ASSERT_GT(expected.norm(), 10.0) << "the shift is seen end-on";
  const Eigen::Vector2d seen = c_after - c_before;
  EXPECT_LT((seen - expected).norm(), 0.15 * expected.norm() + 2.0)
      << "ghost moved (" << seen.transpose() << ") px, the edit projects to (" << expected.transpose() << ")";

  // The Hypotheses table: pose errors against the edited pose (brute force over the fine points).
  auto db = database::load_database((data_dir() / "objects.hdb").string());
  ASSERT_TRUE(db.ok()) << db.error().message;
  const auto truth = db->find(session->ground_truth.object);
  ASSERT_TRUE(truth.has_value());
  const auto& points = db->objects[*truth].model.fine_points;
  // The stored run as JSON (in a subshell: its stderr, the cache note, is dropped).
  auto run = run_command("sh -c '" + std::string(HAPTOSCOPE_EXE) + " run " + session_args(scratch) + " " +
                         kLightParams + " --json 2>/dev/null'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto hypotheses = nlohmann::json::parse(run.output)["steps"][1]["hypotheses"];
  const nlohmann::json table_after = table_rows(scratch, "table_after");
  ASSERT_EQ(table_after.size(), table_before.size());
  int compared = 0;
  double largest_change = 0.0;  // mm, over the rows
  for (std::size_t i = 0; i < table_after.size(); ++i) {
    if (table_after[i]["pose_error_mm"].is_null()) continue;  // another object
    const Eigen::Matrix4d T_est = matrix_of(hypotheses[i]["T_world_object"]);
    EXPECT_EQ(table_after[i]["object"], hypotheses[i]["object"]);
    EXPECT_NEAR(table_after[i]["pose_error_mm"].get<double>(), pose_error_mm(points, moved, T_est), 1e-3)
        << i;
    EXPECT_NEAR(table_before[i]["pose_error_mm"].get<double>(), pose_error_mm(points, recorded, T_est), 1e-3)
        << i;
    largest_change = std::max(largest_change, std::abs(table_after[i]["pose_error_mm"].get<double>() -
                                                       table_before[i]["pose_error_mm"].get<double>()));
    ++compared;
  }
  EXPECT_GT(compared, 0) << "no hypothesis of the true object in the table";
  EXPECT_GT(largest_change, 1.0) << "the table's pose errors did not change with the ground truth";

  // Plots: the top-1 pose error at step 1 is against the edited pose too.
  auto csv_run =
      render(session_args(scratch) + " --step 1 --panel plots --out " + (scratch / "plots.csv").string());
  ASSERT_EQ(csv_run.exit_code, 0) << csv_run.output;
  std::ifstream csv(scratch / "plots.csv");
  std::string line;
  std::getline(csv, line);  // header: step,true_rank,top1_weight,pose_error_mm
  std::vector<double> errors;
  while (std::getline(csv, line)) errors.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  ASSERT_GE(errors.size(), 2u);
  // METHOD.md §11: bounded at 40 mm, and the bound itself when the top-1 is another object.
  const double top1 =
      hypotheses[0]["object"] == session->ground_truth.object
          ? std::min(pose_error_mm(points, moved, matrix_of(hypotheses[0]["T_world_object"])), 40.0)
          : 40.0;
  EXPECT_NEAR(errors[1], top1, 1e-3);

  // Ctrl+Z inside the viewer (no re-run): the table is back at the recorded pose's errors.
  write_json(scratch / "undo.json", {{{"frames", 2}}, {{"key", "Z"}, {"ctrl", true}}, {{"frames", 2}}});
  const nlohmann::json table_undone = table_rows(scratch, "table_undone", (scratch / "undo.json").string());
  ASSERT_EQ(table_undone.size(), table_before.size());
  for (std::size_t i = 0; i < table_undone.size(); ++i) {
    if (table_before[i]["pose_error_mm"].is_null()) continue;
    EXPECT_NEAR(table_undone[i]["pose_error_mm"].get<double>(),
                table_before[i]["pose_error_mm"].get<double>(), 1e-9)
        << i;
  }
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace haptoscope::viewer_test
