// "bricpsf": BRICPSF for static objects with free space (METHOD.md §6, thesis §5.3, Algorithm 1).
// S_0 = top np of Batch RANSAC on PC_cum,0 (+ PC_free,0). Each later step: every s_k of S_{t-1} is
// refined by ICP of PC_cum,t onto its object at T_k, limited to the maximum pose change, and re-weighted
// with Eq 5.1 (the evolved set); S'_t = Batch RANSAC on PC_cum,t; the state keeps the best
// round(Psi np) evolved and the best np - round(Psi np) of S'_t (detail::resample: a short set's free
// slots go to the other). Evolved hypotheses keep their id and origin_step; their origin becomes
// `evolved`. Near-identical evolved hypotheses (ICP made them converge onto one pose, < 1 mm / 0.01 rad)
// keep only the oldest: §5.3.1 "tracking only one hypothesis in a region is sufficient"; the freed
// slots go to Batch RANSAC's next best (detail::drop_near_duplicates, detail::resample).

#include "core/recognition/hypothesis_state.hpp"

namespace haptoscope::recognition::detail {
namespace {

class BricpsfStatic final : public Recognizer {
 public:
  BricpsfStatic(const database::Database& db, const RecognitionParams& params, std::uint64_t seed,
                const HypothesisOps& ops)
      : db_(db), params_(params), base_(base_seed(seed, params)), ops_(ops) {}

  StepOutput step(const StepInput& input, const std::atomic<bool>* cancel) override {
    const auto t0 = Clock::now();
    StepOutput out;
    out.step = input.step;
    const bool has_input = input.contact_cloud != nullptr && !input.contact_cloud->empty();
    if (!input.valid || !has_input) {  // invalid step: the state stays (history records the step)
      record_step(state_, input.step, ids_);
      return finish_step(out, state_, t0);
    }
    const geometry::Cloud& contact = *input.contact_cloud;
    const geometry::Cloud no_free;
    const geometry::Cloud& free = input.free_cloud != nullptr ? *input.free_cloud : no_free;

    // Algorithm 1 lines 3-7: evolve S_{t-1} with ICP (limited) and Eq 5.1.
    std::vector<TrackedHypothesis> evolved = state_;
    point_steps_.update(contact.size(), input.step);
    if (!refine_icp(evolved, contact, free, db_, params_, ops_, input.step, cancel, out.times, &point_steps_))
      return cancel_step(out, state_, t0);
    for (TrackedHypothesis& h : evolved) h.hypothesis.origin = HypothesisOrigin::evolved;
    evolved = drop_near_duplicates(std::move(evolved));  // see hypothesis_state.hpp (§5.3.1)

    // Algorithm 1 line 8: S'_t = BatchRansac(PC_cum,t, PC_free,t).
    BatchRansacInput ransac_input{contact, free, input.viewpoints};
    set_tactile_inputs(ransac_input, input, params_);
    ransac_input.ops = &ops_;
    ransac_input.keep = params_.num_hypotheses;  // only the best np are used
    // A project choice (not in the thesis): at most max_fresh_per_object new hypotheses per object, so
    // that near-copies of one object's registrations do not fill the (1-Psi) np new slots.
    ransac_input.keep_per_object = params_.max_fresh_per_object;
    RansacRun run = run_ransac(ransac_input, db_, params_, ransac_seed(base_, input.step), cancel, out.times);
    if (run.stats.cancelled) return cancel_step(out, state_, t0);
    const auto np = static_cast<std::size_t>(params_.num_hypotheses);
    std::vector<TrackedHypothesis> fresh = as_tracked(std::move(run.hypotheses), input.step, np);

    // Algorithm 1 line 9: Resample(S_t, S'_t) — top Psi*np evolved + top (1-Psi)*np new. At the first
    // step with input (S_{t-1} empty) this is the top np of Batch RANSAC (the initialisation S_0).
    const Split split = psi_split(params_);
    std::vector<TrackedHypothesis> next =
        resample(std::move(evolved), split.evolved, std::move(fresh), split.fresh);
    // With sigma_eef > 0 the admitted new hypotheses are re-weighted with the step offsets too (one scale).
    if (!evaluate_fresh_corrected(next, input.step, contact, free, db_, params_, ops_, &point_steps_, cancel,
                                  out.times))
      return cancel_step(out, state_, t0);
    record_step(next, input.step, ids_);
    state_ = std::move(next);
    return finish_step(out, state_, t0);
  }

  Method method() const override { return Method::bricpsf; }

 private:
  const database::Database& db_;
  RecognitionParams params_;
  std::uint64_t base_;
  const HypothesisOps& ops_;
  IdCounter ids_;
  std::vector<TrackedHypothesis> state_;
  PointSteps point_steps_;  // the step of each PC_cum point (step_offsets.hpp)
};

}  // namespace

std::unique_ptr<Recognizer> make_bricpsf_static(const database::Database& db, const RecognitionParams& params,
                                                std::uint64_t seed, const HypothesisOps& ops) {
  return std::make_unique<BricpsfStatic>(db, params, seed, ops);
}

}  // namespace haptoscope::recognition::detail
