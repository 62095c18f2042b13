#pragma once
// Helpers shared by the four recognition methods (recognizer.hpp): seeds, stable ids, the Psi split
// of the state, ranking with per-step history, the deterministic 2-thread loop over hypotheses and
// the step's stage timings. Internal to core/recognition.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/icp.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/recognition/step_offsets.hpp"

namespace haptoscope::recognition::detail {

// Random-stream purposes of the methods (derive_seed(base, purpose, step)).
inline constexpr std::uint64_t kRansacStepPurpose = 0x7273746570ull;  // "rstep": Batch RANSAC per step

// Worker threads over hypotheses (ICP) and over triplets (Batch RANSAC); results do not depend on it.
inline constexpr int kThreads = 2;

// The base seed of a run: seed ^ a value derived from params_hash(params) (method-independent, so
// batch-ransac and batch-ransac-icp draw the same Batch RANSAC hypotheses for the same seed).
[[nodiscard]] std::uint64_t base_seed(std::uint64_t seed, const RecognitionParams& params);
// The Batch RANSAC seed of one step.
[[nodiscard]] std::uint64_t ransac_seed(std::uint64_t base, int step);

// Stable ids: a counter per recogniser, handed out in rank order of the hypotheses that enter a state.
class IdCounter {
 public:
  std::int64_t take() { return next_++; }

 private:
  std::int64_t next_ = 0;
};

// Line 9 of Algorithm 1 with np and Psi: evolved = round-half-up(Psi * np) (std::lround), fresh =
// np - evolved, so the state holds np whenever there are enough candidates.
struct Split {
  int evolved = 0, fresh = 0;
};
[[nodiscard]] Split psi_split(const RecognitionParams& params);

// Sorts by ranks_before (best first).
void sort_ranked(std::vector<TrackedHypothesis>& hyps);
// Near-identical hypotheses (same object, pose change T_a^-1 T_b below kSameTranslation and
// kSameRotation) keep only the oldest (lowest id; unassigned ids count as newest). Justification
// (thesis §5.3.1): after ICP several hypotheses of one region converge onto the same pose and "tracking
// only one hypothesis in a region is sufficient"; the copies would waste state slots and make the
// top-1's id flicker between copies whose weights differ only by rounding. Input sorted best first;
// output sorted best first.
inline constexpr double kSameTranslation = 0.001;  // m
inline constexpr double kSameRotation = 0.01;      // rad
[[nodiscard]] std::vector<TrackedHypothesis> drop_near_duplicates(std::vector<TrackedHypothesis> sorted);

// Keeps the best `quota_a` of `a` and the best `quota_b` of `b` (both sorted best first); a set with
// fewer candidates than its quota leaves its free slots to the other set's next best (the state stays
// at quota_a + quota_b whenever the two sets together have that many). Result sorted best first.
[[nodiscard]] std::vector<TrackedHypothesis> resample(std::vector<TrackedHypothesis> a, int quota_a,
                                                      std::vector<TrackedHypothesis> b, int quota_b);
// Gives fresh ids (counter order = rank order) to the hypotheses whose id is < 0, then completes this
// step's history entry of every hypothesis (appended unless refine_icp() already opened it with the
// ICP correction): its weights and its rank (index in `ranked`, which must be sorted).
void record_step(std::vector<TrackedHypothesis>& ranked, int step, IdCounter& ids);

// One Batch RANSAC run of a step on kThreads threads; adds its stages to `times`.
struct RansacRun {
  std::vector<Hypothesis> hypotheses;  // best first
  BatchRansacStats stats;
};
// The step's per-point normals (params.tactile_normals), patch-border mask (params.patch_border_mask)
// and Tactile-Image features (params.tactile_image_features) into `ransac`, where the step input has
// them for every contact point.
void set_tactile_inputs(BatchRansacInput& ransac, const StepInput& input, const RecognitionParams& params);

// Batch RANSAC; with a boundary mask that leaves no triplet, once more without the mask.
[[nodiscard]] RansacRun run_ransac(const BatchRansacInput& input, const database::Database& db,
                                   const RecognitionParams& params, std::uint64_t seed,
                                   const std::atomic<bool>* cancel, StageTimes& times);

// Lines 4-5 of Algorithm 1 (and §6.1.4): every hypothesis' pose refined by ICP of `contact` onto its
// object (limited to the maximum pose change of `icp`), then re-evaluated (Eq 5.1; free space when
// params.use_free_space), both through `ops`. Opens each hypothesis' history entry of `step` with the
// ICP correction. Returns false when cancelled (the hypotheses are then partly refined: discard them).
[[nodiscard]] bool refine_icp(std::vector<TrackedHypothesis>& hyps, const geometry::Cloud& contact,
                              const geometry::Cloud& free, const database::Database& db,
                              const RecognitionParams& params, const HypothesisOps& ops, int step,
                              const std::atomic<bool>* cancel, StageTimes& times,
                              const PointSteps* point_steps = nullptr);

// The static methods' step-offset correction (step_offsets.hpp; a project choice, not in the thesis):
// active when params.sigma_eef > 0 and `point_steps` gives one step per contact point and more than one
// step. Then a hypothesis is evaluated (Eq 5.1) on PC_cum with each step's points moved by that step's MAP
// offset at the hypothesis (estimate_step_offsets: the EEF error of METHOD.md §10 the hypothesis implies),
// the free-space points as they are; inactive: Eq 5.1 on PC_cum.
struct StepCorrection {
  StepOffsetParams params;
  const PointSteps* steps = nullptr;
  bool active = false;
};
[[nodiscard]] StepCorrection step_correction(const RecognitionParams& params, const PointSteps* point_steps,
                                             std::size_t contact_points);
[[nodiscard]] Evaluation evaluate_corrected(const Hypothesis& h, const database::Database& db,
                                            const EvaluationClouds& clouds, const EvaluationParams& eval,
                                            const HypothesisOps& ops, const StepCorrection& correction);
// With the correction active: re-evaluates the hypotheses Batch RANSAC proposed at `step` (origin ransac,
// origin_step == step) with it, so that they rank against the corrected evolved ones on one scale, and
// sorts `hyps` again. Inactive: nothing. Returns false when cancelled.
[[nodiscard]] bool evaluate_fresh_corrected(std::vector<TrackedHypothesis>& hyps, int step,
                                            const geometry::Cloud& contact, const geometry::Cloud& free,
                                            const database::Database& db, const RecognitionParams& params,
                                            const HypothesisOps& ops, const PointSteps* point_steps,
                                            const std::atomic<bool>* cancel, StageTimes& times);

// Batch RANSAC hypotheses (best first, at most `keep`) as new tracked hypotheses of step `step`
// (origin ransac, id -1 until record_step).
[[nodiscard]] std::vector<TrackedHypothesis> as_tracked(std::vector<Hypothesis> hyps, int step,
                                                        std::size_t keep);

// Calls job(i) for i in [0, n) on kThreads threads (each index written only by its own job, so the
// result does not depend on the schedule). `cancel` is checked before each index; returns false when
// cancelled (some jobs did not run).
bool parallel_for(int n, const std::atomic<bool>* cancel, const std::function<void(int)>& job);

[[nodiscard]] inline bool is_cancelled(const std::atomic<bool>* cancel) {
  return cancel != nullptr && cancel->load(std::memory_order_relaxed);
}

using Clock = std::chrono::steady_clock;
[[nodiscard]] inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
// The end of every method's step: the output ranks `state` (the state the step leaves) and records
// the step's total time.
StepOutput& finish_step(StepOutput& out, const std::vector<TrackedHypothesis>& state, Clock::time_point t0);
// A cancelled step keeps the previous state: `state` is the one before the step.
StepOutput& cancel_step(StepOutput& out, const std::vector<TrackedHypothesis>& state, Clock::time_point t0);

// Adds Batch RANSAC's stages (features wall, pruning / registration / evaluation CPU over threads).
void add_ransac_times(StageTimes& times, const BatchRansacStats& stats);

// The methods (batch_ransac_methods.cpp, bricpsf_static.cpp, bricpsf_movable.cpp).
[[nodiscard]] std::unique_ptr<Recognizer> make_batch_ransac(const database::Database& db,
                                                            const RecognitionParams& params,
                                                            std::uint64_t seed, bool with_icp,
                                                            const HypothesisOps& ops);
[[nodiscard]] std::unique_ptr<Recognizer> make_bricpsf_static(const database::Database& db,
                                                              const RecognitionParams& params,
                                                              std::uint64_t seed, const HypothesisOps& ops);
[[nodiscard]] std::unique_ptr<Recognizer> make_bricpsf_movable(const database::Database& db,
                                                               const RecognitionParams& params,
                                                               std::uint64_t seed, const HypothesisOps& ops);

}  // namespace haptoscope::recognition::detail
