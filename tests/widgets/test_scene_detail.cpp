// The 3-D Scene's detail while a run streams (widgets/scene_detail.hpp, issue 5 §6): only the
// interactive viewer, only while the engine runs and the view follows the newest step, and only when
// the older contacts exceed the point budget does a frame draw fewer of them; then it draws at most the
// budget (ceil stride), never fewer than needed; the contact layer then holds exactly every stride-th
// older point with its colour, and going back to stride 1 equals a build from scratch.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "widgets/contact_layer.hpp"
#include "widgets/scene_detail.hpp"
#include "widgets/vtk_view.hpp"

namespace haptoscope::widgets {
namespace {

SceneDetailInput streaming(std::size_t older) { return {true, true, true, older}; }

TEST(SceneDetail, FullCloudUnlessTheInteractiveViewFollowsAStreamingRunOverBudget) {
  const std::size_t many = 5 * kStreamingPointBudget;
  for (const bool progressive : {false, true})
    for (const bool running : {false, true})
      for (const bool following : {false, true}) {
        const SceneDetail d = scene_detail({progressive, running, following, many});
        const bool reduced = progressive && running && following;
        EXPECT_EQ(d.reduced, reduced) << progressive << running << following;
        if (!reduced) {
          EXPECT_EQ(d.older_stride, 1u);
          EXPECT_EQ(d.older_point_scale, 1.0f);
        }
      }
  EXPECT_FALSE(scene_detail(streaming(kStreamingPointBudget)).reduced);  // fits: drawn whole
  EXPECT_EQ(scene_detail(streaming(kStreamingPointBudget)).older_stride, 1u);
  EXPECT_FALSE(scene_detail(streaming(0)).reduced);
  EXPECT_FALSE(scene_detail(streaming(many), 0).reduced);  // no budget: no reduction
}

TEST(SceneDetail, StrideIsTheSmallestThatKeepsTheDrawnPointsWithinTheBudget) {
  for (const std::size_t budget : {1u, 7u, 1000u, 10000u})
    for (std::size_t older = budget + 1; older < budget * 9; older += budget / 3 + 1) {
      const SceneDetail d = scene_detail(streaming(older), budget);
      ASSERT_TRUE(d.reduced);
      const std::size_t drawn = (older + d.older_stride - 1) / d.older_stride;  // indices 0, k, 2k ...
      EXPECT_LE(drawn, budget) << older << " / " << budget;
      const std::size_t k = d.older_stride - 1;
      EXPECT_GT((older + k - 1) / k, budget) << "stride " << d.older_stride << " is not the smallest";
    }
  // 51,648 points (bench_viewer_frame's step 39) at the default budget: 1 in 6.
  EXPECT_EQ(scene_detail(streaming(51648)).older_stride, 6u);
}

TEST(SceneDetail, ReducedPointsGrowWithTheAreaTheyStandForUpToTheCap) {
  EXPECT_FLOAT_EQ(scene_detail(streaming(20), 10).older_point_scale, std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(scene_detail(streaming(2000), 10).older_point_scale, kMaxStreamingPointScale);
  for (std::size_t older = 11; older < 200; ++older) {
    const float scale = scene_detail(streaming(older), 10).older_point_scale;
    EXPECT_GT(scale, 1.0f);
    EXPECT_LE(scale, kMaxStreamingPointScale);
  }
}

TEST(ContactLayer, AStrideShowsEveryStrideThOlderPointAndStrideOneTheWholeCloudAgain) {
  auto snap = std::make_shared<engine::StepResult>();
  snap->steps = 5;
  snap->step = 4;
  for (int s = 0; s < 5; ++s)
    for (int k = 0; k < 7; ++k) {
      snap->cumulative_cloud.emplace_back(0.01 * s, 0.002 * k, 0.001 * (s + k));
      snap->acquired_step.push_back(s);
    }
  VtkView view;
  ContactLayer layer(view.renderer());
  const ContactSplit full = split_contacts(*snap, false);
  ASSERT_EQ(full.older.size(), 28u);  // steps 0-3
  for (const std::size_t stride : {3u, 1u, 5u, 5u, 1u}) {
    const ContactSplit split = layer.update(*snap, false, stride);
    EXPECT_EQ(split.older.size(), full.older.size()) << "the returned split is whole";
    EXPECT_EQ(split.current, full.current);
    const PointLayer& shown = layer.layer();
    ASSERT_EQ(shown.size(), (full.older.size() + stride - 1) / stride) << "stride " << stride;
    EXPECT_EQ(shown.vertex_cells(), shown.size());
    for (std::size_t i = 0; i < shown.size(); ++i) {
      EXPECT_EQ(shown.point(i), full.older[i * stride]) << "stride " << stride << " point " << i;
      EXPECT_EQ(shown.colour(i), full.older_colours[i * stride]) << "stride " << stride << " point " << i;
    }
  }
  EXPECT_EQ(layer.kept(), 1u) << "5 -> 1: only point 0 is shared (older[5] was shown at 1)";
}

}  // namespace
}  // namespace haptoscope::widgets
