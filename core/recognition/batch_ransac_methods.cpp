// "batch-ransac" and "batch-ransac-icp" (thesis §6.1.3, §6.1.4): memoryless per step. Each valid step
// is the top np of Batch RANSAC on PC_cum,t (+ PC_free,t when use_free_space); with ICP, each of those
// np is refined by ICP limited to the maximum pose change and re-evaluated (Eq 5.1). Nothing is carried
// between steps but the id counter: every step's hypotheses are new (origin ransac at step t).

#include "core/recognition/hypothesis_state.hpp"

namespace haptoscope::recognition::detail {
namespace {

class BatchRansacRecognizer final : public Recognizer {
 public:
  BatchRansacRecognizer(const database::Database& db, const RecognitionParams& params, std::uint64_t seed,
                        bool with_icp, const HypothesisOps& ops)
      : db_(db), params_(params), base_(base_seed(seed, params)), with_icp_(with_icp), ops_(ops) {}

  StepOutput step(const StepInput& input, const std::atomic<bool>* cancel) override {
    const auto t0 = Clock::now();
    StepOutput out;
    out.step = input.step;
    const bool has_input = input.contact_cloud != nullptr && !input.contact_cloud->empty();
    if (!input.valid || !has_input) {  // invalid step: the state stays (history records the step)
      record_step(state_, input.step, ids_);
      return finish_step(out, state_, t0);
    }
    const geometry::Cloud no_free;
    const geometry::Cloud& free = input.free_cloud != nullptr ? *input.free_cloud : no_free;
    BatchRansacInput ransac_input{*input.contact_cloud, free, input.viewpoints};
    set_tactile_inputs(ransac_input, input, params_);
    ransac_input.ops = &ops_;
    ransac_input.keep = params_.num_hypotheses;  // only the best np are used
    RansacRun run = run_ransac(ransac_input, db_, params_, ransac_seed(base_, input.step), cancel, out.times);
    if (run.stats.cancelled) return cancel_step(out, state_, t0);
    std::vector<TrackedHypothesis> next =
        as_tracked(std::move(run.hypotheses), input.step, static_cast<std::size_t>(params_.num_hypotheses));
    if (with_icp_) {  // §6.1.4: Batch RANSAC + ICP (+ free space)
      if (!refine_icp(next, *input.contact_cloud, free, db_, params_, ops_, input.step, cancel, out.times))
        return cancel_step(out, state_, t0);
      sort_ranked(next);
    }
    record_step(next, input.step, ids_);
    state_ = std::move(next);
    return finish_step(out, state_, t0);
  }

  Method method() const override { return with_icp_ ? Method::batch_ransac_icp : Method::batch_ransac; }

 private:
  const database::Database& db_;
  RecognitionParams params_;
  std::uint64_t base_;
  bool with_icp_;
  const HypothesisOps& ops_;
  IdCounter ids_;
  std::vector<TrackedHypothesis> state_;
};

}  // namespace

std::unique_ptr<Recognizer> make_batch_ransac(const database::Database& db, const RecognitionParams& params,
                                              std::uint64_t seed, bool with_icp, const HypothesisOps& ops) {
  return std::make_unique<BatchRansacRecognizer>(db, params, seed, with_icp, ops);
}

}  // namespace haptoscope::recognition::detail
