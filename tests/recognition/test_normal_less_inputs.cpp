// Inputs without pad normals or viewpoints (StepInput with new_points only; BatchRansacInput with no
// normals): the normals are then estimated from the cloud (PCA at normal_radius, flipped away from its
// centroid; batch_ransac.hpp input_normals) and feed the geometric candidates' point-pair angles
// (geometric_triples.hpp). The movable method's real sessions take this path too: the engine passes
// no normals for PC_new,t. Checks that it gives hypotheses, and the right object on a noiseless
// full-object input, with every registration geometric and through the movable method at the defaults.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/recognizer.hpp"
#include "recognizer_test_support.hpp"
#include "small_database.hpp"

namespace haptoscope::recognition {
namespace {

using namespace test_support;

// The smallest §11 pose error of the object's hypotheses among the first `top`.
double closest_pose_error(const std::vector<Hypothesis>& hyps, int object, const Cloud& model,
                          const Pose& truth, std::size_t top) {
  double closest = 1e9;
  for (std::size_t k = 0; k < std::min(top, hyps.size()); ++k)
    if (hyps[k].object == object)
      closest = std::min(closest, pose_error(model, truth, hyps[k].T_world_object));
  return closest;
}

// Every registration geometric (G = R), normals estimated from a noiseless full-object cloud: the
// geometric candidates alone find the object (the pad-normal case: test_geometric_triples.cpp).
TEST(NormalLessInputs, EveryRegistrationGeometricWithEstimatedNormalsFindsTheObject) {
  const database::Database& db = small_database();
  for (const char* name : {"blocks", "mug"}) {
    const int object = index_of(db, name);
    const Cloud& model = db.objects[static_cast<std::size_t>(object)].model.fine_points;
    for (const std::uint64_t seed : {5u, 6u}) {
      const Pose truth = random_pose(seed);
      const Cloud input = transformed(object_cloud(db, name, 0.003), truth);
      const Cloud free;
      RecognitionParams params = fast_params();
      params.geometric_registrations = params.registrations_per_triplet;
      params.use_free_space = false;
      BatchRansacInput in{input, free};  // no normals, no viewpoints, no features
      BatchRansacStats stats;
      const std::vector<Hypothesis> hyps = batch_ransac(in, db, params, seed, nullptr, &stats);
      ASSERT_FALSE(hyps.empty()) << name << " seed " << seed << ": " << stats.message;
      EXPECT_EQ(stats.eligible_points, static_cast<int>(input.size())) << "every point has a normal";
      EXPECT_GT(stats.registrations, stats.failed_registrations) << name << " seed " << seed;
      EXPECT_EQ(hyps.front().object, object) << name << " seed " << seed;
      EXPECT_LT(closest_pose_error(hyps, object, model, truth, 10), 0.01) << name << " seed " << seed;
    }
  }
}

// The movable method at its defaults (geometric_registrations_movable > 0) on one step of a noiseless
// full-object PC_new,t without normals: hypotheses, the right object on top within 1 cm (§11; a new
// hypothesis is a triplet registration without ICP: 2.5-4.0 mm at the r9 / r10 test streams).
TEST(NormalLessInputs, MovableMethodAtDefaultsRecognisesANoiselessFullObject) {
  const RecognitionParams params;  // the defaults, as `haptoscope run` uses them
  ASSERT_GT(params.geometric_registrations_movable, 0) << "the defaults use the geometric candidates";
  const database::Database& db = small_database();
  for (const char* name : {"blocks", "mug"}) {
    const int object = index_of(db, name);
    const Cloud& model = db.objects[static_cast<std::size_t>(object)].model.fine_points;
    const Pose truth = random_pose(77);
    const Cloud pc_new = transformed(object_cloud(db, name, 0.003), truth);
    auto r = make_recognizer(Method::bricpsf_movable, db, params, 9);
    StepInput in;
    in.step = 0;
    in.new_points = &pc_new;  // no normals, no viewpoints, no features
    const StepOutput out = r->step(in, nullptr);
    ASSERT_FALSE(out.ranked.empty()) << name;
    const Hypothesis& top = out.ranked.front().hypothesis;
    const double err = pose_error(model, truth, top.T_world_object);
    std::printf("%s: %zu hypotheses, top-1 %s, pose error %.1f mm\n", name, out.ranked.size(),
                db.objects[static_cast<std::size_t>(top.object)].info.name.c_str(), 1e3 * err);
    EXPECT_EQ(top.object, object) << name;
    EXPECT_LT(err, 0.01) << name;
  }
}

}  // namespace
}  // namespace haptoscope::recognition
