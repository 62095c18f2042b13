#pragma once
// Batch RANSAC triplet registration, the candidate side (METHOD.md §4 step 3): the pruned candidate
// sets of a triplet's three features in per-object buckets, and the draw of one candidate per set such
// that all three belong to the same object and their pairwise distances match the input triplet's
// within triplet_dist_tol. The buckets make the second and third draws look only at the first
// candidate's object, so no draw is spent on a combination of different objects.

#include <array>
#include <optional>
#include <vector>

#include "core/common/rng.hpp"
#include "core/database/database.hpp"
#include "core/features/feature_index.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::recognition {

// The W nearest database features of each triplet feature (pruning, §4 step 2), by object.
struct PrunedCandidates {
  // points[k][object]: coarse point indices of set k's candidates of that object, in set order.
  std::array<std::vector<std::vector<int>>, 3> points;
  // Set 0's candidates whose object also occurs in sets 1 and 2 (the only first candidates that can
  // start a same-object triple), in set order.
  std::vector<features::FeatureRef> firsts;
};
[[nodiscard]] PrunedCandidates bucket_candidates(
    const std::array<std::vector<features::FeatureMatch>, 3>& pruned, int num_objects);

// One candidate per set, all of `object`: coarse point indices of sets 0, 1, 2.
struct CandidateTriple {
  int object = -1;
  std::array<int, 3> points{};
};

// Whether |q_a - q_b| matches the input distance d within tol (the exact test the sampler applies).
[[nodiscard]] inline bool distance_matches(const geometry::Vec3& qa, const geometry::Vec3& qb, double d,
                                           double tol) {
  return std::abs((qa - qb).norm() - d) <= tol;
}

// Draws same-object, distance-consistent candidate triples for one input triplet p_in (world).
// One draw: a first candidate uniformly among `firsts`, a second uniformly among its object's set-1
// candidates at distance |p0 - p1| (+- tol) from it, a third uniformly among its object's set-2
// candidates at |p0 - p2| from the first and |p1 - p2| from the second; a draw whose second or third
// set is empty starts again. Each draw costs one of `attempts_left`; nullopt when none is left (or
// there is no first candidate). The caller may spend the rest on further draws (a degenerate fit).
class TripleSampler {
 public:
  TripleSampler(const PrunedCandidates& candidates, const database::Database& db,
                const std::array<geometry::Vec3, 3>& p_in, double tol);
  [[nodiscard]] std::optional<CandidateTriple> sample(Rng& rng, int& attempts_left);

 private:
  const PrunedCandidates& c_;
  const database::Database& db_;
  double d01_, d02_, d12_, tol_;
  double lo01_, hi01_, lo02_, hi02_, lo12_, hi12_;  // squared-distance bands (a cheap necessary test)
  std::vector<int> second_, third_;
};

}  // namespace haptoscope::recognition
