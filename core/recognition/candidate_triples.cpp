#include "core/recognition/candidate_triples.hpp"

#include <algorithm>
#include <cmath>

namespace haptoscope::recognition {
namespace {

// [(d - tol)^2, (d + tol)^2] widened by a relative 1e-9, far beyond the rounding of either side, so
// every candidate the exact test accepts passes it (the exact test still decides).
void band(double d, double tol, double& lo_sq, double& hi_sq) {
  const double lo = std::max(0.0, d - tol), hi = d + tol;
  lo_sq = lo * lo * (1.0 - 1e-9);
  hi_sq = hi * hi * (1.0 + 1e-9);
}

}  // namespace

PrunedCandidates bucket_candidates(const std::array<std::vector<features::FeatureMatch>, 3>& pruned,
                                   int num_objects) {
  PrunedCandidates c;
  for (int k = 0; k < 3; ++k) {
    c.points[k].assign(static_cast<std::size_t>(num_objects), {});
    for (const features::FeatureMatch& m : pruned[k])
      c.points[k][static_cast<std::size_t>(m.ref.object)].push_back(m.ref.point);
  }
  c.firsts.reserve(pruned[0].size());
  for (const features::FeatureMatch& m : pruned[0]) {
    const auto obj = static_cast<std::size_t>(m.ref.object);
    if (!c.points[1][obj].empty() && !c.points[2][obj].empty()) c.firsts.push_back(m.ref);
  }
  return c;
}

TripleSampler::TripleSampler(const PrunedCandidates& candidates, const database::Database& db,
                             const std::array<geometry::Vec3, 3>& p_in, double tol)
    : c_(candidates),
      db_(db),
      d01_((p_in[0] - p_in[1]).norm()),
      d02_((p_in[0] - p_in[2]).norm()),
      d12_((p_in[1] - p_in[2]).norm()),
      tol_(tol) {
  band(d01_, tol_, lo01_, hi01_);
  band(d02_, tol_, lo02_, hi02_);
  band(d12_, tol_, lo12_, hi12_);
}

std::optional<CandidateTriple> TripleSampler::sample(Rng& rng, int& attempts_left) {
  const auto in = [](double sq, double lo, double hi) { return sq >= lo && sq <= hi; };
  while (attempts_left > 0 && !c_.firsts.empty()) {
    --attempts_left;
    const features::FeatureRef& r1 =
        c_.firsts[std::uniform_int_distribution<std::size_t>(0, c_.firsts.size() - 1)(rng)];
    const auto obj = static_cast<std::size_t>(r1.object);
    const geometry::Cloud& coarse = db_.objects[obj].model.coarse_points;
    const geometry::Vec3& q1 = coarse[static_cast<std::size_t>(r1.point)];
    second_.clear();
    for (const int j : c_.points[1][obj])
      if (in((coarse[j] - q1).squaredNorm(), lo01_, hi01_) && distance_matches(coarse[j], q1, d01_, tol_))
        second_.push_back(j);
    if (second_.empty()) continue;
    const int j2 = second_[std::uniform_int_distribution<std::size_t>(0, second_.size() - 1)(rng)];
    const geometry::Vec3& q2 = coarse[static_cast<std::size_t>(j2)];
    third_.clear();
    for (const int j : c_.points[2][obj])
      if (in((coarse[j] - q1).squaredNorm(), lo02_, hi02_) &&
          in((coarse[j] - q2).squaredNorm(), lo12_, hi12_) && distance_matches(coarse[j], q1, d02_, tol_) &&
          distance_matches(coarse[j], q2, d12_, tol_))
        third_.push_back(j);
    if (third_.empty()) continue;
    const int j3 = third_[std::uniform_int_distribution<std::size_t>(0, third_.size() - 1)(rng)];
    return CandidateTriple{r1.object, {r1.point, j2, j3}};
  }
  return std::nullopt;
}

}  // namespace haptoscope::recognition
