#include "core/parts/parts_recognizer.hpp"

#include <algorithm>
#include <chrono>

#include "core/common/rng.hpp"

namespace haptoscope::parts {
namespace {

constexpr std::uint64_t kRegionPurpose = 0x7265676e66ull;  // "regnf": one filter seed per region id
constexpr std::uint64_t kStepPurpose = 0x7073746570ull;    // "pstep": part fitting per step

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

std::vector<recognition::Hypothesis> ordered_matches(const std::vector<recognition::TrackedHypothesis>& state,
                                                     int t, bool distinct_parts_first) {
  std::vector<recognition::Hypothesis> out;
  if (t <= 0) return out;
  const auto limit = static_cast<std::size_t>(t);
  std::vector<char> taken(state.size(), 0);
  if (distinct_parts_first) {
    std::vector<int> seen;  // parts listed so far
    for (std::size_t i = 0; i < state.size() && out.size() < limit; ++i) {
      const int part = state[i].hypothesis.object;
      if (std::find(seen.begin(), seen.end(), part) != seen.end()) continue;
      seen.push_back(part);
      out.push_back(state[i].hypothesis);
      taken[i] = 1;
    }
  }
  for (std::size_t i = 0; i < state.size() && out.size() < limit; ++i)
    if (taken[i] == 0) out.push_back(state[i].hypothesis);
  return out;
}

PartsRecognizer::PartsRecognizer(const PartDatabase& parts, const PartsParams& params, std::uint64_t seed)
    : parts_(parts), params_(params), seed_(seed), tracker_(params.regions) {}

PartsStepOutput PartsRecognizer::step(const PartsStepInput& input, const std::atomic<bool>* cancel) {
  const auto t0 = Clock::now();
  PartsStepOutput out;
  out.step = input.step;
  if (input.edges == nullptr || input.cumulative_cloud == nullptr) return out;
  const geometry::Cloud no_free;
  const geometry::Cloud& free = input.free_cloud != nullptr ? *input.free_cloud : no_free;

  std::vector<Region> regions = tracker_.update(*input.edges, *input.cumulative_cloud,
                                                input.cumulative_features, input.cumulative_normals);
  out.times.regions_ms = ms_since(t0);

  // Deleted regions hand their state to the region they were merged into.
  const auto t1 = Clock::now();
  std::map<int, std::vector<MergeSource>> sources;
  for (const Region& r : regions) {
    if (r.status != RegionStatus::deleted) continue;
    auto it = filters_.find(r.id);
    if (it == filters_.end()) continue;
    if (r.merged_into >= 0) sources[r.merged_into].push_back({it->second.state(), it->second.last_points()});
    filters_.erase(it);
  }
  const int t = params_.fitting.matches_per_region;
  for (const Region& r : regions) {
    RegionReport rep;
    rep.id = r.id;
    rep.status = r.status;
    rep.points = static_cast<int>(r.points.size());
    rep.merged_from = r.merged_from;
    rep.merged_into = r.merged_into;
    if (r.status != RegionStatus::deleted) {
      const RegionInput in{input.step, &r.points, &free, &r.features, &r.normals};
      auto it = filters_.find(r.id);
      if (r.status == RegionStatus::merged || it == filters_.end()) {
        if (it != filters_.end()) filters_.erase(it);
        it = filters_
                 .emplace(r.id,
                          RegionFilter(parts_, params_.filter,
                                       derive_seed(seed_, kRegionPurpose, static_cast<std::uint64_t>(r.id)),
                                       params_.search))
                 .first;
        if (r.status == RegionStatus::merged)
          it->second.start_merged(in, sources[r.id], cancel);
        else
          it->second.start(in, cancel);
        rep.evolved = true;
      } else if (r.status == RegionStatus::modified) {
        it->second.evolve(in, cancel);
        rep.evolved = true;
      }  // Unchanged: not evolved
      for (const recognition::Hypothesis& h :
           ordered_matches(it->second.state(), t, params_.fitting.distinct_parts_first))
        rep.matches.push_back({h.object, h.T_world_object, h.weight(), h.evaluation.log_weight});
      if (!rep.matches.empty()) {
        const PartMatch& top = rep.matches.front();
        rep.exit = exit_decision(parts_.parts.objects[static_cast<std::size_t>(top.part)].model.fine_points,
                                 top.T_world_part, top.weight, r.points, params_.exit);
        out.fitting_input.push_back({r.id, rep.points, rep.matches});
      }
    }
    out.regions.push_back(std::move(rep));
  }
  out.times.filters_ms = ms_since(t1);

  const auto t2 = Clock::now();
  const std::uint64_t step_seed = derive_seed(seed_, kStepPurpose, static_cast<std::uint64_t>(input.step));
  out.objects = fit_parts(out.fitting_input, parts_, params_.fitting, step_seed);
  out.times.fitting_ms = ms_since(t2);

  // The request: the newest (then largest) unrecognised region, else the top object's missing part.
  const RegionReport* explore = nullptr;
  for (const RegionReport& r : out.regions) {
    if (r.status == RegionStatus::deleted || r.exit.recognised) continue;
    const auto key = [](const RegionReport& x) { return std::make_pair(x.evolved ? 1 : 0, x.points); };
    if (explore == nullptr || key(r) > key(*explore)) explore = &r;
  }
  if (explore != nullptr) {
    exploration::ExplorationRequest req;
    req.kind = exploration::ExplorationRequest::Kind::explore_region;
    req.region = explore->id;
    out.request = req;
  } else if (!out.objects.empty()) {
    if (auto p = next_point(out.objects.front(), out.fitting_input, parts_, step_seed)) {
      exploration::ExplorationRequest req;
      req.kind = exploration::ExplorationRequest::Kind::go_to_point;
      req.point = *p;
      out.request = req;
    }
  }
  out.times.total_ms = ms_since(t0);
  return out;
}

}  // namespace haptoscope::parts
