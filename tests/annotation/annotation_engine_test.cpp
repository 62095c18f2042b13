// Annotations feed the engine: masked sensels make no contact points (brute-force count of the
// Eq 3.1 criterion), invalid steps are skipped by the real BRICPSF, metrics use the edited ground
// truth, and the annotation hash in the cache key marks stored results stale.

#include "core/annotation/annotated_session.hpp"
#include "core/engine/engine.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/sensor/sensor_model.hpp"
#include "tests/annotation/annotation_test_util.hpp"
#include "tests/engine/recorded_box_fixture.hpp"

namespace haptoscope::annotation::test {
namespace {

using recognition::Method;
using recognition::RecognitionParams;

// One recorded session (box, ground preset, 5 steps) and a database (box, slab) for the suite
// (tests/engine/recorded_box_fixture.hpp).
class AnnotatedEngine : public haptoscope::test::RecordedBoxTest<5, 11> {
 protected:
  // Runs BRICPSF on `s` and returns every snapshot.
  std::vector<std::shared_ptr<const engine::StepResult>> run(const session::Session& s,
                                                             const std::string& hash,
                                                             engine::RunSummary* summary = nullptr) {
    engine::Engine e;
    engine::RunOptions options;
    options.maps = false;
    options.annotation_hash = hash;
    Status st = e.start(s, *db_, Method::bricpsf, small_params(), std::nullopt, options);
    EXPECT_TRUE(st.ok()) << st.error().message;
    const engine::RunSummary sum = e.wait();
    EXPECT_EQ(sum.state, engine::RunState::finished) << sum.error;
    if (summary) *summary = sum;
    std::vector<std::shared_ptr<const engine::StepResult>> out;
    for (int k = 0; k < e.published(); ++k) out.push_back(e.at(k));
    return out;
  }
};

// Brute force of Eq 3.1: sensels of the image with a calibrated signal above the threshold.
std::size_t contacting_sensels(const session::TactileImage& image, const session::SensorLayout& layout,
                               double threshold) {
  std::size_t n = 0;
  for (int j = 0; j < layout.rows * layout.cols; ++j)
    if (sensor::calibrated_signal(layout, image, j) > threshold * layout.e_max) ++n;
  return n;
}

TEST_F(AnnotatedEngine, MaskingEveryContactingPadRemovesTheStepsContactPoints) {
  const mapping::MappingParams mp = engine::mapping_params_for(small_params());
  // The step with the most contact points, and its pads' shares.
  std::size_t best = 0, best_points = 0;
  for (std::size_t k = 0; k < session_.steps.size(); ++k) {
    const std::size_t n = mapping::step_contact_points(session_.steps[k], session_.sensors, mp).size();
    if (n > best_points) best = k, best_points = n;
  }
  ASSERT_GT(best_points, 0u) << "the recorded session touches nothing";
  const session::Step& step = session_.steps[best];

  Annotations a = default_annotations();
  std::size_t expected_removed = 0;
  int masked_pad = -1;
  for (const session::TactileImage& image : step.images) {
    const session::SensorLayout* layout = nullptr;
    for (const auto& l : session_.sensors)
      if (l.id == image.sensor_id) layout = &l;
    ASSERT_NE(layout, nullptr);
    const std::size_t contacts = contacting_sensels(image, *layout, mp.contact_threshold);
    if (!layout->used_for_contact || contacts == 0) continue;
    if (masked_pad < 0) {  // first: mask only this pad, the others keep their points
      masked_pad = layout->id;
      expected_removed = contacts;
    }
    std::vector<int> all(static_cast<std::size_t>(layout->rows * layout->cols));
    for (std::size_t j = 0; j < all.size(); ++j) all[j] = static_cast<int>(j);
    a.sensel_masks[layout->id] = all;
  }
  ASSERT_GE(masked_pad, 0);
  // Every contacting pad masked: no contact point is left.
  session::Session all_masked = annotated_session(session_, a);
  EXPECT_EQ(mapping::step_contact_points(all_masked.steps[best], all_masked.sensors, mp).size(), 0u);
  // Only the first contacting pad masked: exactly its sensels' points go (Eq 3.1 count).
  Annotations one = default_annotations();
  one.sensel_masks[masked_pad] = a.sensel_masks[masked_pad];
  session::Session one_masked = annotated_session(session_, one);
  EXPECT_EQ(mapping::step_contact_points(one_masked.steps[best], one_masked.sensors, mp).size(),
            best_points - expected_removed);
  // The measurements in the original are untouched.
  EXPECT_EQ(mapping::step_contact_points(session_.steps[best], session_.sensors, mp).size(), best_points);
}

TEST_F(AnnotatedEngine, InvalidStepsAreSkippedByRecognition) {
  Annotations a = default_annotations();
  a.step_labels[2] = kLabelInvalid;
  const session::Session annotated = annotated_session(session_, a);
  ASSERT_TRUE(session_.steps[2].valid);
  EXPECT_FALSE(annotated.steps[2].valid);
  const auto plain = run(session_, "");
  const auto skipped = run(annotated, results_hash(session_, a));
  ASSERT_EQ(skipped.size(), session_.steps.size());
  EXPECT_FALSE(skipped[2]->valid);
  // BRICPSF keeps its state on an invalid step: the same hypotheses, ids and weights as after step 1.
  ASSERT_EQ(skipped[2]->hypotheses.size(), skipped[1]->hypotheses.size());
  for (std::size_t i = 0; i < skipped[2]->hypotheses.size(); ++i) {
    EXPECT_EQ(skipped[2]->hypotheses[i].hypothesis.id, skipped[1]->hypotheses[i].hypothesis.id);
    EXPECT_EQ(skipped[2]->hypotheses[i].hypothesis.evaluation.weight,
              skipped[1]->hypotheses[i].hypothesis.evaluation.weight);
  }
  // Without the label step 2 updates the state (so the check above can fail).
  ASSERT_TRUE(plain[2]->valid);
  bool changed = plain[2]->hypotheses.size() != plain[1]->hypotheses.size();
  for (std::size_t i = 0; !changed && i < plain[2]->hypotheses.size(); ++i)
    changed = plain[2]->hypotheses[i].hypothesis.evaluation.weight !=
              plain[1]->hypotheses[i].hypothesis.evaluation.weight;
  EXPECT_TRUE(changed);
}

TEST_F(AnnotatedEngine, MetricsUseTheEditedGroundTruth) {
  Annotations a = default_annotations();
  geometry::Pose moved = session_.ground_truth.T_world_object[3];
  moved.pretranslate(geometry::Vec3(0.01, 0.0, 0.0));  // 1 cm off the recorded pose
  a.ground_truth_object = session_.ground_truth.object;
  a.ground_truth_poses[3] = moved;
  const session::Session annotated = annotated_session(session_, a);
  EXPECT_TRUE(annotated.ground_truth.T_world_object[3].matrix() == moved.matrix());
  EXPECT_TRUE(annotated.ground_truth.T_world_object[2].matrix() ==
              session_.ground_truth.T_world_object[2].matrix());
  EXPECT_EQ(results_hash(session_, a), "");  // ground truth does not change stored results
  const auto r = run(annotated, "");
  ASSERT_TRUE(r[3]->metrics.has_value());
  ASSERT_FALSE(r[3]->hypotheses.empty());
  if (r[3]->metrics->correct) {
    const double expected =
        std::min(engine::position_error(moved, r[3]->hypotheses[0].hypothesis.T_world_object),
                 engine::kPositionErrorBound);
    EXPECT_DOUBLE_EQ(r[3]->metrics->position_error_m, expected);
  }
}

TEST_F(AnnotatedEngine, StoredResultsOfOtherAnnotationsAreStale) {
  // The engine keys a run by its effective parameters (engine/session_params.hpp).
  const std::string method = "bricpsf", params = recognition::params_hash(engine::effective_params(
                                            small_params(), Method::bricpsf, session_.metadata));
  auto none = stored_results_state(path_, method, params, "");
  ASSERT_TRUE(none.ok()) << none.error().message;
  EXPECT_EQ(*none, StoredResults::none);
  engine::RunSummary first;
  run(session_, "", &first);
  EXPECT_TRUE(first.stored) << first.store_error;
  EXPECT_EQ(*stored_results_state(path_, method, params, ""), StoredResults::current);

  Annotations a = default_annotations();
  a.sensel_masks[session_.sensors[0].id] = {0, 1, 2};
  const std::string hash = results_hash(session_, a);
  ASSERT_EQ(hash.size(), 16u);
  EXPECT_EQ(*stored_results_state(path_, method, params, hash), StoredResults::stale);
  Annotations relabel = default_annotations();
  relabel.step_labels[1] = "slip";  // a label without meaning for the engine
  EXPECT_EQ(results_hash(session_, relabel), "");

  engine::RunSummary second;
  run(annotated_session(session_, a), hash, &second);
  EXPECT_FALSE(second.from_cache);  // the stale run was not served
  EXPECT_TRUE(second.stored);
  EXPECT_EQ(*stored_results_state(path_, method, params, hash), StoredResults::current);
  engine::RunSummary third;
  run(annotated_session(session_, a), hash, &third);
  EXPECT_TRUE(third.from_cache);
}

}  // namespace
}  // namespace haptoscope::annotation::test
