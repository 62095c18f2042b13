#include "core/parts/region_filter.hpp"

#include <algorithm>
#include <cmath>

#include "core/parts/part_ransac.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/hypothesis_state.hpp"

namespace haptoscope::parts {

namespace rd = recognition::detail;
using recognition::TrackedHypothesis;

RegionFilter::RegionFilter(const PartDatabase& parts, const recognition::RecognitionParams& params,
                           std::uint64_t seed, const PartSearchParams& search)
    : parts_(parts), params_(params), search_(search), base_(rd::base_seed(seed, params)) {}

std::vector<TrackedHypothesis> RegionFilter::ransac(const RegionInput& input, std::size_t keep,
                                                    const std::atomic<bool>* cancel) {
  const geometry::Cloud no_free;
  const geometry::Cloud& free = input.free_cloud != nullptr ? *input.free_cloud : no_free;
  if (!search_.feature_pruning) {
    // The geometric search (part_ransac.hpp): the pads' normals, or normals of the region cloud.
    const bool pads =
        params_.tactile_normals && input.normals != nullptr && input.normals->size() == input.points->size();
    const std::vector<Eigen::Vector3d> own =
        pads ? std::vector<Eigen::Vector3d>{} : recognition::input_normals(*input.points, params_);
    const auto t0 = rd::Clock::now();
    PartRansacInput pi{*input.points, pads ? *input.normals : own, free, params_.num_hypotheses};
    std::vector<recognition::Hypothesis> hyps =
        part_ransac(pi, parts_.parts, params_, search_, rd::ransac_seed(base_, input.step), cancel);
    times_.ransac_ms += rd::ms_since(t0);
    return rd::as_tracked(std::move(hyps), input.step, keep);
  }
  recognition::BatchRansacInput ri{*input.points, free};
  if (params_.tactile_image_features && input.features != nullptr &&
      input.features->size() == input.points->size())
    ri.features = input.features;  // §9.1
  if (params_.tactile_normals && input.normals != nullptr && input.normals->size() == input.points->size())
    ri.normals = input.normals;  // the pads' normals, as the whole-object methods use them
  ri.ops = &recognition::field_ops();
  ri.keep = params_.num_hypotheses;
  rd::RansacRun run =
      rd::run_ransac(ri, parts_.parts, params_, rd::ransac_seed(base_, input.step), cancel, times_);
  return rd::as_tracked(std::move(run.hypotheses), input.step, keep);
}

void RegionFilter::assign_ids_and_record(std::vector<TrackedHypothesis>& ranked, int step) {
  rd::sort_ranked(ranked);
  for (TrackedHypothesis& h : ranked)
    if (h.hypothesis.id < 0) h.hypothesis.id = next_id_++;
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    recognition::HypothesisStepRecord rec;
    rec.step = step;
    rec.weight = ranked[i].hypothesis.weight();
    rec.wt_cont = ranked[i].hypothesis.evaluation.wt_cont;
    rec.wt_free = ranked[i].hypothesis.evaluation.wt_free;
    rec.log_weight = ranked[i].hypothesis.evaluation.log_weight;
    rec.rank = static_cast<int>(i);
    if (!ranked[i].history.empty() && ranked[i].history.back().step == step) {
      rec.icp_correction = ranked[i].history.back().icp_correction;
      ranked[i].history.back() = rec;
    } else {
      ranked[i].history.push_back(rec);
    }
  }
}

void RegionFilter::start(const RegionInput& input, const std::atomic<bool>* cancel) {
  times_ = {};
  if (input.points == nullptr || input.points->empty()) return;
  state_ = ransac(input, static_cast<std::size_t>(params_.num_hypotheses), cancel);
  assign_ids_and_record(state_, input.step);
  last_points_ = static_cast<int>(input.points->size());
}

void RegionFilter::start_merged(const RegionInput& input, const std::vector<MergeSource>& sources,
                                const std::atomic<bool>* cancel) {
  times_ = {};
  if (input.points == nullptr || input.points->empty()) return;
  const rd::Split split = rd::psi_split(params_);
  std::vector<TrackedHypothesis> all = ransac(input, static_cast<std::size_t>(split.fresh), cancel);
  double total = 0.0;
  for (const MergeSource& s : sources) total += std::max(0, s.points);
  for (const MergeSource& s : sources) {
    // The sources' share of the Psi np slots in proportion to their input sizes (§9.3.2).
    const auto quota = static_cast<std::size_t>(
        total > 0.0 ? std::lround(split.evolved * std::max(0, s.points) / total) : 0);
    for (std::size_t i = 0; i < std::min(quota, s.hypotheses.size()); ++i) {
      TrackedHypothesis h = s.hypotheses[i];
      h.hypothesis.id = -1;  // a new filter: new ids
      h.hypothesis.origin = recognition::HypothesisOrigin::evolved;
      all.push_back(std::move(h));
    }
  }
  // Every hypothesis re-weighted with Eq 5.1 on the merged region's cloud.
  const geometry::Cloud no_free;
  const geometry::Cloud& free = input.free_cloud != nullptr ? *input.free_cloud : no_free;
  const recognition::EvaluationParams ep = recognition::evaluation_params(params_);
  recognition::EvaluationClouds clouds{*input.points, params_.use_free_space ? free : no_free, nullptr};
  for (TrackedHypothesis& h : all)
    h.hypothesis.evaluation = recognition::field_ops().evaluate(parts_.parts, h.hypothesis.object,
                                                                h.hypothesis.T_world_object, clouds, ep);
  rd::sort_ranked(all);
  all = rd::drop_near_duplicates(std::move(all));
  if (all.size() > static_cast<std::size_t>(params_.num_hypotheses))
    all.resize(static_cast<std::size_t>(params_.num_hypotheses));
  state_ = std::move(all);
  assign_ids_and_record(state_, input.step);
  last_points_ = static_cast<int>(input.points->size());
}

void RegionFilter::evolve(const RegionInput& input, const std::atomic<bool>* cancel) {
  times_ = {};
  if (input.points == nullptr || input.points->empty()) return;
  if (state_.empty()) {
    start(input, cancel);
    return;
  }
  const geometry::Cloud no_free;
  const geometry::Cloud& free = input.free_cloud != nullptr ? *input.free_cloud : no_free;
  std::vector<TrackedHypothesis> evolved = state_;
  if (!rd::refine_icp(evolved, *input.points, free, parts_.parts, params_, recognition::field_ops(),
                      input.step, cancel, times_))
    return;  // cancelled: keep the previous state
  for (TrackedHypothesis& h : evolved) h.hypothesis.origin = recognition::HypothesisOrigin::evolved;
  evolved = rd::drop_near_duplicates(std::move(evolved));
  const rd::Split split = rd::psi_split(params_);
  std::vector<TrackedHypothesis> fresh =
      ransac(input, static_cast<std::size_t>(params_.num_hypotheses), cancel);
  state_ = rd::resample(std::move(evolved), split.evolved, std::move(fresh), split.fresh);
  assign_ids_and_record(state_, input.step);
  last_points_ = static_cast<int>(input.points->size());
}

}  // namespace haptoscope::parts
