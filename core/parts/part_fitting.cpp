#include "core/parts/part_fitting.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/rng.hpp"

namespace haptoscope::parts {
namespace {

constexpr std::uint64_t kFittingPurpose = 0x7061727466ull;  // "partf"
constexpr std::uint64_t kNextPurpose = 0x6e65787470ull;     // "nextp"

// W_pr of every match of a region: exp(log w - max log w) over its first t matches.
std::vector<double> relative_weights(const RegionMatches& r, int t) {
  const std::size_t n = std::min(r.matches.size(), static_cast<std::size_t>(std::max(t, 0)));
  std::vector<double> w(n, 0.0);
  if (n == 0) return w;
  double best = r.matches[0].log_weight;
  for (std::size_t i = 0; i < n; ++i) best = std::max(best, r.matches[i].log_weight);
  for (std::size_t i = 0; i < n; ++i) w[i] = std::exp(r.matches[i].log_weight - best);
  return w;
}

int sample_cdf(const std::vector<double>& w, Rng& rng) {
  double total = 0.0;
  for (double v : w) total += v;
  if (!(total > 0.0)) return -1;
  double u = std::uniform_real_distribution<double>(0.0, total)(rng);
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (u < w[i]) return static_cast<int>(i);
    u -= w[i];
  }
  return static_cast<int>(w.size()) - 1;
}

geometry::Pose object_pose_of(const PartMatch& m, const PartDatabase& parts) {
  return m.T_world_part * parts.info[static_cast<std::size_t>(m.part)].T_object_part.inverse(Eigen::Isometry);
}

bool contains_region(const ObjectHypothesis& h, int region) {
  return std::any_of(h.parts.begin(), h.parts.end(), [&](const FittedPart& p) { return p.region == region; });
}

}  // namespace

std::optional<double> placement_errors(const geometry::Pose& T_expected, const geometry::Pose& T_actual,
                                       const FittingParams& params) {
  const geometry::Pose D = T_expected.inverse(Eigen::Isometry) * T_actual;
  const Eigen::AngleAxisd aa(D.linear());
  const Eigen::Vector3d rotation = aa.axis() * aa.angle();
  double errors = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double dt = std::abs(D.translation()[k]);
    const double dr = std::abs(rotation[k]);
    if (!(dt < params.thresh_translation) || !(dr < params.thresh_rotation)) return std::nullopt;
    errors *=
        (1.0 - dt / params.thresh_translation) * (1.0 - dr / params.thresh_rotation);  // Eq 9.3 (decision)
  }
  return errors;
}

double hypothesis_weight(const ObjectHypothesis& h, const std::vector<RegionMatches>& regions) {
  int max_pts = 0;
  for (const RegionMatches& r : regions) max_pts = std::max(max_pts, r.points);
  if (max_pts <= 0) return 0.0;
  double weight = 0.0;
  for (const FittedPart& p : h.parts) {
    const RegionMatches& r = regions[static_cast<std::size_t>(p.region)];
    const double best = r.matches.front().log_weight;
    double best_lw = best;
    for (const PartMatch& m : r.matches) best_lw = std::max(best_lw, m.log_weight);
    const double W = std::exp(r.matches[static_cast<std::size_t>(p.match)].log_weight - best_lw);
    weight += W * (static_cast<double>(r.points) / max_pts) * p.errors;  // Eq 9.2
  }
  return weight;
}

std::vector<ObjectHypothesis> fit_parts(const std::vector<RegionMatches>& regions, const PartDatabase& parts,
                                        const FittingParams& params, std::uint64_t seed) {
  std::vector<int> usable;  // regions with matches
  std::vector<std::vector<double>> W(regions.size());
  for (std::size_t r = 0; r < regions.size(); ++r) {
    W[r] = relative_weights(regions[r], params.matches_per_region);
    if (!W[r].empty()) usable.push_back(static_cast<int>(r));
  }
  std::vector<ObjectHypothesis> S;  // Algorithm 2 line 2
  if (usable.empty()) return S;
  Rng rng(derive_seed(seed, kFittingPurpose, 0));
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  for (int n = 0; n < params.num_samples; ++n) {  // lines 3-9
    const int r = usable[pick(usable.size())];
    const int m = sample_cdf(W[static_cast<std::size_t>(r)], rng);
    if (m < 0) continue;
    const PartMatch& pr = regions[static_cast<std::size_t>(r)].matches[static_cast<std::size_t>(m)];
    ObjectHypothesis s;
    s.object = parts.info[static_cast<std::size_t>(pr.part)].object;
    s.T_world_object = object_pose_of(pr, parts);
    s.parts.push_back({r, m, 1.0});
    s.weight = hypothesis_weight(s, regions);
    S.push_back(std::move(s));
  }
  // Algorithm 3: AddRegion(s, R).
  const auto add_region = [&](const ObjectHypothesis& s) -> std::optional<ObjectHypothesis> {
    std::vector<int> missing;
    for (int r : usable)
      if (!contains_region(s, r)) missing.push_back(r);
    if (missing.empty()) return std::nullopt;
    for (int i = 0; i < params.add_region_tries; ++i) {
      const int r = missing[pick(missing.size())];                    // line 4
      const int m = sample_cdf(W[static_cast<std::size_t>(r)], rng);  // line 5
      if (m < 0) continue;
      const PartMatch& pr = regions[static_cast<std::size_t>(r)].matches[static_cast<std::size_t>(m)];
      const PartInfo& info = parts.info[static_cast<std::size_t>(pr.part)];
      if (info.object != s.object) continue;  // lines 6-7
      const std::optional<double> errors =    // line 8: CheckPartPlacement
          placement_errors(s.T_world_object * info.T_object_part, pr.T_world_part, params);
      if (!errors) continue;
      ObjectHypothesis next = s;  // lines 10-11
      next.parts.push_back({r, m, *errors});
      next.weight = hypothesis_weight(next, regions);
      return next;
    }
    return std::nullopt;
  };
  for (std::size_t i = 0; i < regions.size(); ++i)          // line 10
    for (int j = 0; j < params.attempts_per_region; ++j) {  // line 11
      if (S.empty()) break;
      const ObjectHypothesis& s = S[pick(S.size())];                                              // line 12
      if (std::optional<ObjectHypothesis> added = add_region(s)) S.push_back(std::move(*added));  // 13-14
    }
  std::stable_sort(S.begin(), S.end(), [](const ObjectHypothesis& a, const ObjectHypothesis& b) {
    if (a.weight != b.weight) return a.weight > b.weight;
    if (a.parts.size() != b.parts.size()) return a.parts.size() > b.parts.size();
    return a.object < b.object;
  });
  std::vector<ObjectHypothesis> kept;
  for (ObjectHypothesis& h : S) {
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const ObjectHypothesis& k) {
      if (k.object != h.object) return false;
      const geometry::Pose D = k.T_world_object.inverse(Eigen::Isometry) * h.T_world_object;
      return D.translation().norm() < 0.002 && Eigen::AngleAxisd(D.linear()).angle() < 0.02;
    });
    if (!duplicate) kept.push_back(std::move(h));
    if (static_cast<int>(kept.size()) >= params.max_hypotheses) break;
  }
  return kept;
}

std::optional<Eigen::Vector3d> next_point(const ObjectHypothesis& top,
                                          const std::vector<RegionMatches>& regions,
                                          const PartDatabase& parts, std::uint64_t seed) {
  if (top.object < 0 || static_cast<std::size_t>(top.object) >= parts.of_object.size()) return std::nullopt;
  std::vector<int> missing;
  for (int part : parts.of_object[static_cast<std::size_t>(top.object)]) {
    const bool contained = std::any_of(top.parts.begin(), top.parts.end(), [&](const FittedPart& p) {
      return regions[static_cast<std::size_t>(p.region)].matches[static_cast<std::size_t>(p.match)].part ==
             part;
    });
    if (!contained) missing.push_back(part);
  }
  if (missing.empty()) return std::nullopt;
  Rng rng(derive_seed(seed, kNextPurpose, 0));
  const int part = missing[std::uniform_int_distribution<std::size_t>(0, missing.size() - 1)(rng)];
  const geometry::Cloud& dense = parts.parts.objects[static_cast<std::size_t>(part)].model.fine_points;
  if (dense.empty()) return std::nullopt;
  const Eigen::Vector3d p = dense[std::uniform_int_distribution<std::size_t>(0, dense.size() - 1)(rng)];
  return top.T_world_object * (parts.info[static_cast<std::size_t>(part)].T_object_part * p);
}

}  // namespace haptoscope::parts
