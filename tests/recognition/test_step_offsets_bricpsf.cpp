// BRICPSF (static) with sigma_eef > 0 (step_offsets.hpp): each step's patch of PC_cum carries its own
// EEF offset; with the correction the evolved top hypothesis is evaluated on the patches moved back, so
// its contact error falls well below the uncorrected run's, and the run stays deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "recognizer_test_support.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

// PC_cum of three steps: the object's points (at `truth`) in three slabs along the object's x axis, slab
// s appended at step s and shifted by offsets[s] (world), as the contact map appends new voxels.
std::vector<Cloud> growing_clouds(const Cloud& object_points, const Pose& truth,
                                  const std::vector<Vec3>& offsets) {
  Cloud sorted = object_points;
  std::sort(sorted.begin(), sorted.end(), [](const Vec3& a, const Vec3& b) { return a.x() < b.x(); });
  std::vector<Cloud> out;
  Cloud cum;
  const std::size_t n = sorted.size();
  for (std::size_t s = 0; s < offsets.size(); ++s) {
    for (std::size_t i = s * n / offsets.size(); i < (s + 1) * n / offsets.size(); ++i)
      cum.push_back(truth * sorted[i] + offsets[s]);
    out.push_back(cum);
  }
  return out;
}

std::vector<StepOutput> run_growing(const database::Database& db, const RecognitionParams& params,
                                    const std::vector<Cloud>& clouds) {
  auto r = make_recognizer(Method::bricpsf, db, params, 5);
  std::vector<StepOutput> out;
  const Cloud free;
  for (std::size_t t = 0; t < clouds.size(); ++t) {
    StepInput in;
    in.step = static_cast<int>(t);
    in.contact_cloud = &clouds[t];
    in.free_cloud = &free;
    out.push_back(r->step(in, nullptr));
  }
  return out;
}

TEST(BricpsfStepOffsets, CorrectedEvaluationFitsThePatchesAndIsDeterministic) {
  const database::Database& db = small_database();
  const int blocks = index_of(db, "blocks");
  const Pose truth = random_pose(321);
  const std::vector<Vec3> offsets{Vec3(0, 0, 0), Vec3(0.008, -0.006, 0.005), Vec3(-0.007, 0.004, -0.008)};
  const std::vector<Cloud> clouds = growing_clouds(object_cloud(db, "blocks"), truth, offsets);
  RecognitionParams params = fast_params();
  params.registrations_per_triplet = 200;
  params.num_hypotheses = 20;
  params.use_free_space = false;
  params.d_outlier = 0.02;  // a contact error that tells millimetres apart
  RecognitionParams corrected = params;
  corrected.sigma_eef = 0.01;

  const std::vector<StepOutput> plain = run_growing(db, params, clouds);
  const std::vector<StepOutput> fixed = run_growing(db, corrected, clouds);
  const StepOutput& a = plain.back();
  const StepOutput& b = fixed.back();
  ASSERT_FALSE(a.ranked.empty());
  ASSERT_FALSE(b.ranked.empty());
  ASSERT_EQ(a.ranked.front().hypothesis.object, blocks);
  ASSERT_EQ(b.ranked.front().hypothesis.object, blocks);
  const double e_plain = a.ranked.front().hypothesis.evaluation.mean_contact_error;
  const double e_fixed = b.ranked.front().hypothesis.evaluation.mean_contact_error;
  EXPECT_LT(e_fixed, 0.5 * e_plain) << "plain " << e_plain << " corrected " << e_fixed;
  // The state stays ranked best first.
  for (std::size_t i = 1; i < b.ranked.size(); ++i)
    EXPECT_FALSE(ranks_before(b.ranked[i].hypothesis, b.ranked[i - 1].hypothesis));

  const std::vector<StepOutput> again = run_growing(db, corrected, clouds);
  for (std::size_t t = 0; t < again.size(); ++t) expect_same_ranked(fixed[t], again[t]);
}

}  // namespace
}  // namespace haptoscope::recognition
