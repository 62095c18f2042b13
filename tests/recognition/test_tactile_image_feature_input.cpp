// The tactile_image_features switch (thesis §9.1): accepted by validate / --set, part of the parameter
// hash, and honoured by every method: with it, Batch RANSAC takes the step input's Tactile-Image
// features (StepInput::features, new_point_features for the movable method) instead of the FPFH of
// the contact cloud. All-zero features leave no triplet member (no hypothesis); without the switch the
// same input is recognised from the cloud's own FPFH.

#include <gtest/gtest.h>

#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/recognizer.hpp"
#include "recognizer_test_support.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

constexpr Method kMethods[] = {Method::batch_ransac, Method::batch_ransac_icp, Method::bricpsf,
                               Method::bricpsf_movable};

TEST(TactileImageFeatureInput, AcceptedAndPartOfTheParameterHash) {
  RecognitionParams p;
  const std::string off = params_hash(p);
  ASSERT_TRUE(set_param(p, "tactile_image_features=1").ok());
  EXPECT_TRUE(p.tactile_image_features);
  EXPECT_TRUE(validate(p).ok()) << validate(p).error().message;
  EXPECT_NE(params_hash(p), off);
  auto back = params_from_json(params_to_json(p));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(back->tactile_image_features);
  EXPECT_EQ(params_hash(*back), params_hash(p));
  ASSERT_TRUE(set_param(p, "tactile_image_features", "false").ok());
  EXPECT_EQ(params_hash(p), off);
}

std::size_t first_step_hypotheses(Method m, bool tactile, const Cloud& cloud,
                                  const std::vector<features::Fpfh>& feats) {
  RecognitionParams params = fast_params();
  params.num_hypotheses = 10;
  params.tactile_image_features = tactile;
  EXPECT_TRUE(validate(params).ok());
  auto r = make_recognizer(m, small_database(), params, 3);
  const Cloud free;
  StepInput in;
  in.step = 0;
  in.contact_cloud = &cloud;
  in.free_cloud = &free;
  in.new_points = &cloud;
  in.features = &feats;
  in.new_point_features = &feats;
  return r->step(in, nullptr).ranked.size();
}

TEST(TactileImageFeatureInput, EveryMethodTakesTheStepInputsFeaturesWhenSwitchedOn) {
  const Cloud cloud = transformed(object_cloud(small_database(), "mug"), random_pose(4));
  ASSERT_GT(cloud.size(), 40u);  // a valid movable step
  features::Fpfh zero;
  zero.fill(0.0f);
  const std::vector<features::Fpfh> zeros(cloud.size(), zero);
  const std::vector<features::Fpfh> own = input_features(cloud, fast_params()).features;
  for (const Method m : kMethods) {
    SCOPED_TRACE(to_string(m));
    EXPECT_EQ(first_step_hypotheses(m, true, cloud, zeros), 0u);   // the switch selects them
    EXPECT_GT(first_step_hypotheses(m, false, cloud, zeros), 0u);  // ignored without it
    EXPECT_GT(first_step_hypotheses(m, true, cloud, own), 0u);     // real features are used
    // Features of another size than the cloud are not used (the cloud's own FPFH instead).
    const std::vector<features::Fpfh> short_list(cloud.size() - 1, zero);
    EXPECT_GT(first_step_hypotheses(m, true, cloud, short_list), 0u);
  }
}

}  // namespace
}  // namespace haptoscope::recognition
