// The 3-D Scene's contact layer updated in place (widgets/contact_layer.hpp, issue 5 §6): stepping
// through a run appends only the previous step's points, and what the layer's VTK data holds equals a
// build from scratch (points, colours, vertex cells) for every step, forwards, backwards and when a
// voxel's centroid moves; the colours are the brute-force viridis of the step or the height. No GL
// context is needed: the layers fill VTK arrays, nothing is rendered.

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "widgets/colormap.hpp"
#include "widgets/contact_layer.hpp"
#include "widgets/vtk_view.hpp"

namespace haptoscope::widgets {
namespace {

constexpr int kSteps = 6;

// Snapshots of a run: step s appends 3 + s points (acquired at s); PC_cum keeps earlier points at
// their indices (mapping/contact_map.hpp). `moved`: at step 4, point 2's centroid moves (a later raw
// point fell into its voxel).
std::vector<std::shared_ptr<engine::StepResult>> run(bool moved) {
  std::vector<std::shared_ptr<engine::StepResult>> out;
  geometry::Cloud cloud;
  std::vector<int> acquired;
  for (int s = 0; s < kSteps; ++s) {
    for (int k = 0; k < 3 + s; ++k) {
      cloud.emplace_back(0.01 * s, 0.002 * k, 0.003 * (s * s - 2 * k));
      acquired.push_back(s);
    }
    if (moved && s == 4) cloud[2].x() += 0.0005;
    auto r = std::make_shared<engine::StepResult>();
    r->step = s;
    r->steps = kSteps;
    r->cumulative_cloud = cloud;
    r->acquired_step = acquired;
    r->has_maps = true;
    out.push_back(r);
  }
  return out;
}

// The layer's VTK content equals what a new layer built from scratch for the snapshot holds.
void expect_same_as_scratch(VtkView& view, const ContactLayer& layer, const engine::StepResult& snap,
                            bool by_height) {
  ContactLayer scratch(view.renderer());
  (void)scratch.update(snap, by_height);
  const PointLayer &a = layer.layer(), &b = scratch.layer();
  ASSERT_EQ(a.size(), b.size()) << "step " << snap.step;
  EXPECT_EQ(a.vertex_cells(), b.vertex_cells());
  EXPECT_EQ(a.vertex_cells(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.point(i), b.point(i)) << "step " << snap.step << " point " << i;
    EXPECT_EQ(a.colour(i), b.colour(i)) << "step " << snap.step << " point " << i;
  }
}

TEST(ContactLayer, SteppingForwardAppendsThePreviousStepAndEqualsAScratchBuild) {
  VtkView view;
  ContactLayer layer(view.renderer());
  const auto snaps = run(false);
  std::size_t shown = 0;
  for (const auto& snap : snaps) {
    const ContactSplit split = layer.update(*snap, false);
    EXPECT_EQ(layer.kept(), shown) << "step " << snap->step << ": the points shown before are kept";
    ASSERT_EQ(split.current.size(), static_cast<std::size_t>(3 + snap->step));
    for (const std::size_t i : split.current) EXPECT_EQ(snap->acquired_step[i], snap->step);
    expect_same_as_scratch(view, layer, *snap, false);
    // Brute force: every point not acquired at this step, in cloud order, coloured by its step.
    std::size_t j = 0;
    for (std::size_t i = 0; i < snap->cumulative_cloud.size(); ++i) {
      if (snap->acquired_step[i] == snap->step) continue;
      ASSERT_LT(j, layer.layer().size());
      EXPECT_EQ(layer.layer().point(j), snap->cumulative_cloud[i]);
      EXPECT_EQ(layer.layer().colour(j), viridis(snap->acquired_step[i] / double(kSteps - 1)));
      ++j;
    }
    EXPECT_EQ(j, layer.layer().size());
    shown = layer.layer().size();
  }
  EXPECT_GT(shown, 0u);
}

TEST(ContactLayer, SteppingBackwardsAndJumpingEqualAScratchBuild) {
  VtkView view;
  ContactLayer layer(view.renderer());
  const auto snaps = run(false);
  for (int s = kSteps - 1; s >= 0; --s) {
    (void)layer.update(*snaps[static_cast<std::size_t>(s)], false);
    expect_same_as_scratch(view, layer, *snaps[static_cast<std::size_t>(s)], false);
  }
  for (const int s : {5, 1, 3, 0, 4}) {
    (void)layer.update(*snaps[static_cast<std::size_t>(s)], false);
    expect_same_as_scratch(view, layer, *snaps[static_cast<std::size_t>(s)], false);
  }
  layer.clear();
  EXPECT_EQ(layer.layer().size(), 0u);
  EXPECT_EQ(layer.layer().vertex_cells(), 0u);
  (void)layer.update(*snaps[3], false);
  expect_same_as_scratch(view, layer, *snaps[3], false);
}

TEST(ContactLayer, AMovedCentroidIsRewrittenFromItsIndexOn) {
  VtkView view;
  ContactLayer layer(view.renderer());
  const auto snaps = run(true);
  for (int s = 0; s <= 3; ++s) (void)layer.update(*snaps[static_cast<std::size_t>(s)], false);
  (void)layer.update(*snaps[4], false);
  EXPECT_EQ(layer.kept(), 2u) << "point 2 moved: kept up to it";
  expect_same_as_scratch(view, layer, *snaps[4], false);
  EXPECT_EQ(layer.layer().point(2), snaps[4]->cumulative_cloud[2]);
}

TEST(ContactLayer, ColourByHeightFollowsTheWholeCloudsRangeAndSwitchesBack) {
  VtkView view;
  ContactLayer layer(view.renderer());
  const auto snaps = run(false);
  for (const auto& snap : snaps) {
    (void)layer.update(*snap, true);
    expect_same_as_scratch(view, layer, *snap, true);
    double lo = snap->cumulative_cloud[0].z(), hi = lo;  // the range includes this step's points
    for (const auto& p : snap->cumulative_cloud) {
      lo = std::min(lo, p.z());
      hi = std::max(hi, p.z());
    }
    std::size_t j = 0;
    for (std::size_t i = 0; i < snap->cumulative_cloud.size(); ++i) {
      if (snap->acquired_step[i] == snap->step) continue;
      const double z = snap->cumulative_cloud[i].z();
      EXPECT_EQ(layer.layer().colour(j++), viridis(hi > lo ? (z - lo) / (hi - lo) : 0.0));
    }
  }
  (void)layer.update(*snaps[kSteps - 1], false);  // back to colour by step
  expect_same_as_scratch(view, layer, *snaps[kSteps - 1], false);
  EXPECT_EQ(layer.layer().colour(0), viridis(0.0));
}

}  // namespace
}  // namespace haptoscope::widgets
