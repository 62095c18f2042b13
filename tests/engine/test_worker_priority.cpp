// The engine worker runs below the GUI thread (worker_priority.hpp, issue 5 §6): its nice value, and
// that of the threads it starts, is RunOptions::worker_nice; the caller's thread keeps its own.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/engine/engine.hpp"
#include "core/engine/worker_priority.hpp"
#include "tests/engine/recorded_box_fixture.hpp"

namespace haptoscope::engine {
namespace {

using WorkerPriorityTest = test::RecordedBoxTest<4, 7>;

// Records the nice value of the thread that steps it, and of a thread that thread starts (as the
// recognition's parallel loops do).
class NiceProbe : public recognition::Recognizer {
 public:
  NiceProbe(std::atomic<int>* stepping, std::atomic<int>* started) : stepping_(stepping), started_(started) {}
  recognition::StepOutput step(const recognition::StepInput& input, const std::atomic<bool>*) override {
    stepping_->store(current_thread_nice());
    std::thread([this] { started_->store(current_thread_nice()); }).join();
    recognition::StepOutput out;
    out.step = input.step;
    return out;
  }
  recognition::Method method() const override { return recognition::Method::bricpsf; }

 private:
  std::atomic<int>* stepping_;
  std::atomic<int>* started_;
};

int run_with_nice(const session::Session& session, const database::Database& db, int nice, int* started) {
  std::atomic<int> stepping{-100}, child{-100};
  Engine engine;
  engine.set_recognizer_factory(
      [&](recognition::Method, const database::Database&, const recognition::RecognitionParams&,
          std::uint64_t) { return std::make_unique<NiceProbe>(&stepping, &child); });
  RunOptions options;
  options.use_cache = false;
  options.store = false;
  options.worker_nice = nice;
  EXPECT_TRUE(engine.start(session, db, recognition::Method::bricpsf, {}, std::nullopt, options).ok());
  const RunSummary s = engine.wait();
  EXPECT_EQ(s.state, RunState::finished);
  EXPECT_TRUE(s.priority_error.empty()) << s.priority_error;
  *started = child.load();
  return stepping.load();
}

TEST_F(WorkerPriorityTest, WorkerAndItsThreadsRunAtTheRequestedNiceTheCallerKeepsItsOwn) {
  const int caller = current_thread_nice();
  ASSERT_LT(caller, 19) << "the test process already runs at the lowest priority";
  int started = 0;
  EXPECT_EQ(run_with_nice(session_, *db_, 19, &started), 19);
  EXPECT_EQ(started, 19);
  EXPECT_EQ(current_thread_nice(), caller);
  // The default (-1) leaves the worker at the caller's value.
  std::atomic<int> stepping{-100}, child{-100};
  {
    Engine engine;
    engine.set_recognizer_factory(
        [&](recognition::Method, const database::Database&, const recognition::RecognitionParams&,
            std::uint64_t) { return std::make_unique<NiceProbe>(&stepping, &child); });
    RunOptions options;
    options.use_cache = false;
    options.store = false;
    ASSERT_TRUE(engine.start(session_, *db_, recognition::Method::bricpsf, {}, std::nullopt, options).ok());
    (void)engine.wait();
  }
  EXPECT_EQ(stepping.load(), caller);
  EXPECT_EQ(child.load(), caller);
  // The viewer's value.
  if (caller <= kWorkerNice) {
    EXPECT_EQ(run_with_nice(session_, *db_, kWorkerNice, &started), kWorkerNice);
  }
}

TEST_F(WorkerPriorityTest, NiceOutsideTheRangeIsRefusedBeforeStarting) {
  Engine engine;
  RunOptions options;
  options.worker_nice = 20;
  const Status s = engine.start(session_, *db_, recognition::Method::bricpsf, {}, std::nullopt, options);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("worker_nice"), std::string::npos) << s.error().message;
  EXPECT_FALSE(engine.running());
  EXPECT_FALSE(set_current_thread_nice(-3).ok());
}

}  // namespace
}  // namespace haptoscope::engine
