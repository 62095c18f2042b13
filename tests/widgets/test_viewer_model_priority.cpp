// The viewer's engine worker (ViewerModel::set_worker_nice, issue 5 §6): the first step of each run,
// the one the user waits for after opening a session or changing a parameter, is computed at the
// GUI thread's priority; the worker lowers its own priority once that step is published, for every
// later step, and each new run (a parameter change) starts at the GUI's priority again. The publish
// callback (set_on_publish) runs on the worker after each published step, still at the priority that
// step was computed at, so it records it. Real engine, recogniser and session store; no GL context.

#include <gtest/gtest.h>

#include <mutex>
#include <vector>

#include "core/engine/worker_priority.hpp"
#include "tests/engine/recorded_box_fixture.hpp"
#include "widgets/viewer_model.hpp"

namespace haptoscope::widgets {
namespace {

using ViewerModelPriorityTest = test::RecordedBoxTest<4, 11>;

TEST_F(ViewerModelPriorityTest, FirstStepAtTheGuiPriorityLaterStepsAtTheWorkerNiceEveryRun) {
  const int gui = engine::current_thread_nice();
  ASSERT_LT(gui, 19) << "the test process already runs at the lowest priority";
  std::mutex mutex;
  std::vector<int> nice_per_step;  // the worker's nice at each publish, in order
  ViewerModel model;
  model.set_worker_nice(19);
  model.set_on_publish([&] {
    std::lock_guard lock(mutex);
    nice_per_step.push_back(engine::current_thread_nice());
  });
  model.configure(recognition::Method::bricpsf, small_params());
  ASSERT_TRUE(model.open_database((dir_ / "objects.hdb").string()).ok());
  ASSERT_TRUE(model.open_session(path_).ok());  // starts the engine (nothing stored yet: computed)
  model.wait_for_run();
  ASSERT_EQ(model.run_summary().state, engine::RunState::finished);
  ASSERT_FALSE(model.run_summary().from_cache);
  {
    std::lock_guard lock(mutex);
    ASSERT_EQ(nice_per_step.size(), 4u);
    EXPECT_EQ(nice_per_step[0], gui);
    for (std::size_t k = 1; k < nice_per_step.size(); ++k) EXPECT_EQ(nice_per_step[k], 19) << "step " << k;
    nice_per_step.clear();
  }
  EXPECT_EQ(engine::current_thread_nice(), gui);  // the GUI thread keeps its own

  recognition::RecognitionParams changed = small_params();  // a parameter change: a new run
  changed.num_triplets += 1;
  model.set_params(changed);
  model.wait_for_run();
  ASSERT_EQ(model.run_summary().state, engine::RunState::finished);
  std::lock_guard lock(mutex);
  ASSERT_EQ(nice_per_step.size(), 4u);
  EXPECT_EQ(nice_per_step[0], gui);
  for (std::size_t k = 1; k < nice_per_step.size(); ++k) EXPECT_EQ(nice_per_step[k], 19) << "step " << k;
}

TEST_F(ViewerModelPriorityTest, WithoutAWorkerNiceEveryStepRunsAtTheGuiPriority) {
  const int gui = engine::current_thread_nice();
  std::mutex mutex;
  std::vector<int> nice_per_step;
  ViewerModel model;  // set_worker_nice not called: -1
  model.set_on_publish([&] {
    std::lock_guard lock(mutex);
    nice_per_step.push_back(engine::current_thread_nice());
  });
  model.configure(recognition::Method::bricpsf, small_params());
  ASSERT_TRUE(model.open_database((dir_ / "objects.hdb").string()).ok());
  ASSERT_TRUE(model.open_session(path_).ok());
  model.wait_for_run();
  std::lock_guard lock(mutex);
  ASSERT_EQ(nice_per_step.size(), 4u);
  for (const int n : nice_per_step) EXPECT_EQ(n, gui);
}

}  // namespace
}  // namespace haptoscope::widgets
