#include "core/recognition/hypothesis_state.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include "core/common/rng.hpp"

namespace haptoscope::recognition::detail {

std::uint64_t base_seed(std::uint64_t seed, const RecognitionParams& params) {
  const std::uint64_t hash = std::stoull(params_hash(params), nullptr, 16);
  return seed ^ mix64(hash);
}

std::uint64_t ransac_seed(std::uint64_t base, int step) {
  return derive_seed(base, kRansacStepPurpose, static_cast<std::uint64_t>(step));
}

Split psi_split(const RecognitionParams& params) {
  const int np = std::max(0, params.num_hypotheses);
  const int evolved = std::clamp(static_cast<int>(std::lround(params.psi * np)), 0, np);
  return {evolved, np - evolved};
}

void sort_ranked(std::vector<TrackedHypothesis>& hyps) {
  std::sort(hyps.begin(), hyps.end(), [](const TrackedHypothesis& a, const TrackedHypothesis& b) {
    return ranks_before(a.hypothesis, b.hypothesis);
  });
}

namespace {
// Eq 5.1's clouds: PC_cum,t and, when the free space is used, PC_free,t with its grid. Neither copied nor
// moved: clouds.free_grid points at free_grid.
struct EvaluationInput {
  EvaluationClouds clouds;
  geometry::PointGrid free_grid;
  EvaluationInput(const geometry::Cloud& contact, const geometry::Cloud& free,
                  const RecognitionParams& params)
      : clouds{contact, {}, nullptr} {
    if (!params.use_free_space) return;
    clouds.free = free;
    free_grid = geometry::PointGrid(free, free_grid_cell(params.res_free));
    clouds.free_grid = &free_grid;
  }
  EvaluationInput(const EvaluationInput&) = delete;
  EvaluationInput& operator=(const EvaluationInput&) = delete;
};
bool near_identical(const Hypothesis& a, const Hypothesis& b) {
  if (a.object != b.object) return false;
  const geometry::Pose D = a.T_world_object.inverse(Eigen::Isometry) * b.T_world_object;
  return D.translation().norm() < kSameTranslation && geometry::rotation_angle(D.linear()) < kSameRotation;
}
bool older(const Hypothesis& a, const Hypothesis& b) {  // unassigned ids (< 0) are the newest
  if ((a.id < 0) != (b.id < 0)) return a.id >= 0;
  return a.id < b.id;
}
}  // namespace

std::vector<TrackedHypothesis> drop_near_duplicates(std::vector<TrackedHypothesis> sorted) {
  std::vector<TrackedHypothesis> kept;
  kept.reserve(sorted.size());
  for (TrackedHypothesis& h : sorted) {
    bool merged = false;
    for (TrackedHypothesis& k : kept)
      if (near_identical(k.hypothesis, h.hypothesis)) {
        if (older(h.hypothesis, k.hypothesis)) k = std::move(h);
        merged = true;
        break;
      }
    if (!merged) kept.push_back(std::move(h));
  }
  sort_ranked(kept);
  return kept;
}

std::vector<TrackedHypothesis> resample(std::vector<TrackedHypothesis> a, int quota_a,
                                        std::vector<TrackedHypothesis> b, int quota_b) {
  const auto na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  int take_a = std::min(quota_a, na), take_b = std::min(quota_b, nb);
  take_a = std::min(na, take_a + (quota_b - take_b));                     // free slots of b go to a ...
  take_b = std::min(nb, take_b + (quota_a + quota_b - take_a - take_b));  // ... and of a to b
  std::vector<TrackedHypothesis> out;
  out.reserve(static_cast<std::size_t>(take_a + take_b));
  std::move(a.begin(), a.begin() + take_a, std::back_inserter(out));
  std::move(b.begin(), b.begin() + take_b, std::back_inserter(out));
  sort_ranked(out);
  return out;
}

void record_step(std::vector<TrackedHypothesis>& ranked, int step, IdCounter& ids) {
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    TrackedHypothesis& h = ranked[i];
    if (h.hypothesis.id < 0) h.hypothesis.id = ids.take();
    if (h.history.empty() || h.history.back().step != step) {
      h.history.emplace_back();
      h.history.back().step = step;
    }
    HypothesisStepRecord& r = h.history.back();
    r.weight = h.hypothesis.evaluation.weight;
    r.wt_cont = h.hypothesis.evaluation.wt_cont;
    r.wt_free = h.hypothesis.evaluation.wt_free;
    r.log_weight = h.hypothesis.evaluation.log_weight;
    r.rank = static_cast<int>(i);
  }
}

void set_tactile_inputs(BatchRansacInput& ransac, const StepInput& input, const RecognitionParams& params) {
  if (input.contact_cloud == nullptr) return;
  const std::size_t n = input.contact_cloud->size();
  if (params.tactile_normals && input.normals != nullptr && input.normals->size() == n)
    ransac.normals = input.normals;
  if (params.patch_border_mask && input.boundary != nullptr && input.boundary->size() == n)
    ransac.boundary = input.boundary;
  if (params.tactile_image_features && input.features != nullptr && input.features->size() == n)
    ransac.features = input.features;  // §9.1: Eq 9.1 fused Tactile-Image FPFH instead of PC_cum's
}

RansacRun run_ransac(const BatchRansacInput& input, const database::Database& db,
                     const RecognitionParams& params, std::uint64_t seed, const std::atomic<bool>* cancel,
                     StageTimes& times) {
  RansacRun run;
  run.hypotheses = batch_ransac(input, db, params, seed, cancel, &run.stats, kThreads);
  if (input.boundary != nullptr && run.stats.triplets_sampled == 0 && !run.stats.cancelled) {
    // The patch interiors hold no triplet (the first steps of small patches): sample from every point
    // rather than not at all.
    add_ransac_times(times, run.stats);
    BatchRansacInput unmasked = input;
    unmasked.boundary = nullptr;
    run.hypotheses = batch_ransac(unmasked, db, params, seed, cancel, &run.stats, kThreads);
  }
  add_ransac_times(times, run.stats);
  return run;
}

StepCorrection step_correction(const RecognitionParams& params, const PointSteps* point_steps,
                               std::size_t contact_points) {
  StepCorrection c;
  c.params.sigma_eef = params.sigma_eef;
  c.params.max_correspondence_distance = params.icp_max_correspondence;
  c.steps = point_steps;
  c.active = c.params.sigma_eef > 0.0 && point_steps != nullptr &&
             point_steps->groups_of_points().size() == contact_points && point_steps->groups() > 1;
  return c;
}

Evaluation evaluate_corrected(const Hypothesis& h, const database::Database& db,
                              const EvaluationClouds& clouds, const EvaluationParams& eval,
                              const HypothesisOps& ops, const StepCorrection& correction) {
  if (!correction.active) return ops.evaluate(db, h.object, h.T_world_object, clouds, eval);
  const database::DatabaseObject& o = db.objects[static_cast<std::size_t>(h.object)];
  const std::vector<int>& groups = correction.steps->groups_of_points();
  const std::vector<Eigen::Vector3d> offsets =
      estimate_step_offsets(clouds.contact, groups, correction.steps->groups(), o.fine_tree,
                            o.model.fine_normals, h.T_world_object, correction.params);
  const geometry::Cloud corrected = apply_step_offsets(clouds.contact, groups, offsets);
  EvaluationClouds moved = clouds;
  moved.contact = corrected;
  return ops.evaluate(db, h.object, h.T_world_object, moved, eval);
}

bool evaluate_fresh_corrected(std::vector<TrackedHypothesis>& hyps, int step, const geometry::Cloud& contact,
                              const geometry::Cloud& free, const database::Database& db,
                              const RecognitionParams& params, const HypothesisOps& ops,
                              const PointSteps* point_steps, const std::atomic<bool>* cancel,
                              StageTimes& times) {
  const StepCorrection correction = step_correction(params, point_steps, contact.size());
  if (!correction.active) return true;
  std::vector<int> fresh;
  for (std::size_t i = 0; i < hyps.size(); ++i) {
    const Hypothesis& h = hyps[i].hypothesis;
    if (h.origin == HypothesisOrigin::ransac && h.origin_step == step) fresh.push_back(static_cast<int>(i));
  }
  if (fresh.empty()) return true;
  const EvaluationParams eval = evaluation_params(params);
  const EvaluationInput input(contact, free, params);
  const EvaluationClouds& clouds = input.clouds;
  const auto t0 = Clock::now();
  const bool done = parallel_for(static_cast<int>(fresh.size()), cancel, [&](int k) {
    Hypothesis& h = hyps[static_cast<std::size_t>(fresh[static_cast<std::size_t>(k)])].hypothesis;
    h.evaluation = evaluate_corrected(h, db, clouds, eval, ops, correction);
  });
  times.evaluation_ms += ms_since(t0);
  if (done) sort_ranked(hyps);
  return done;
}

bool refine_icp(std::vector<TrackedHypothesis>& hyps, const geometry::Cloud& contact,
                const geometry::Cloud& free, const database::Database& db, const RecognitionParams& params,
                const HypothesisOps& ops, int step, const std::atomic<bool>* cancel, StageTimes& times,
                const PointSteps* point_steps) {
  const IcpParams icp = icp_params(params);
  const StepCorrection correction = step_correction(params, point_steps, contact.size());
  const EvaluationParams eval = evaluation_params(params);
  const EvaluationInput input(contact, free, params);
  const EvaluationClouds& clouds = input.clouds;
  std::vector<double> icp_ms(hyps.size(), 0.0), eval_ms(hyps.size(), 0.0);
  const bool done = parallel_for(static_cast<int>(hyps.size()), cancel, [&](int i) {
    TrackedHypothesis& th = hyps[static_cast<std::size_t>(i)];
    Hypothesis& h = th.hypothesis;
    const auto t0 = Clock::now();
    const IcpResult r = ops.refine(db, h.object, contact, h.T_world_object, icp);  // Algorithm 1 line 4
    const auto t1 = Clock::now();
    h.T_world_object = r.T_world_object;
    h.evaluation = evaluate_corrected(h, db, clouds, eval, ops, correction);  // Algorithm 1 line 5 (Eq 5.1)
    icp_ms[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::milli>(t1 - t0).count();
    eval_ms[static_cast<std::size_t>(i)] = ms_since(t1);
    HypothesisStepRecord record;
    record.step = step;
    record.icp_correction = r.correction;
    th.history.push_back(record);
  });
  for (std::size_t i = 0; i < hyps.size(); ++i) {
    times.icp_ms += icp_ms[i];
    times.evaluation_ms += eval_ms[i];
  }
  return done;
}

std::vector<TrackedHypothesis> as_tracked(std::vector<Hypothesis> hyps, int step, std::size_t keep) {
  if (hyps.size() > keep) hyps.resize(keep);
  std::vector<TrackedHypothesis> out;
  out.reserve(hyps.size());
  for (Hypothesis& h : hyps) {
    h.id = -1;
    h.origin = HypothesisOrigin::ransac;
    h.origin_step = step;
    TrackedHypothesis t;
    t.hypothesis = std::move(h);
    out.push_back(std::move(t));
  }
  return out;
}

bool parallel_for(int n, const std::atomic<bool>* cancel, const std::function<void(int)>& job) {
  std::atomic<int> next{0};
  std::atomic<bool> cancelled{false};
  const auto worker = [&] {
    for (;;) {
      if (is_cancelled(cancel)) {
        cancelled = true;
        return;
      }
      const int i = next.fetch_add(1);
      if (i >= n) return;
      job(i);
    }
  };
  const int threads = std::min(kThreads, n);
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::jthread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  }
  return !cancelled.load();
}

void add_ransac_times(StageTimes& times, const BatchRansacStats& stats) {
  times.features_ms += 1e3 * stats.features_s;
  times.pruning_ms += 1e3 * stats.pruning_s;
  times.ransac_ms += 1e3 * stats.registration_s;
  times.evaluation_ms += 1e3 * stats.evaluation_s;
}

StepOutput& finish_step(StepOutput& out, const std::vector<TrackedHypothesis>& state, Clock::time_point t0) {
  out.ranked = state;
  out.times.total_ms = ms_since(t0);
  return out;
}

StepOutput& cancel_step(StepOutput& out, const std::vector<TrackedHypothesis>& state, Clock::time_point t0) {
  out.cancelled = true;
  return finish_step(out, state, t0);
}

}  // namespace haptoscope::recognition::detail
