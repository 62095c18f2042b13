#pragma once
// The registration search of the region filters (thesis §9.3.2 with Batch RANSAC, METHOD.md §4), with
// candidates chosen by geometry instead of FPFH pruning. Project choice (docs/parts.md "Diagnosis"):
// on the edge-following sessions the true correspondence of a region point ranks ~12,000th of the
// 28,636 part features (chance: 14,300), so the W nearest features (§4 step 2) are no better than a
// random draw, and a larger W registered the true part near its true pose more often (W = 1000: 12 %
// of the regions at step 8, W = all: 26 %). Here every sparse point of every part is a first
// candidate (W = all, no feature index), and the second and third candidates must match the input
// triplet's pairwise distances (§4 step 3, triplet_dist_tol) and also its normals' point-pair angles
// within normal_tolerance: angle(n_a, n_b), angle(n_a, d_ab), angle(n_b, d_ab) of every pair, with
// the input's normals the pads' normals (StepMaps::cumulative_normals) and the parts' their object's
// coarse normals (recognition::GeometricTripleSampler, core/recognition/geometric_triples.hpp). Steps 1
// (triplets), 4 (Eq 4.1 / 5.1) and 5 (N * R hypotheses, best first) are Batch RANSAC's.
//
// Determinism: triplet i draws from derive_seed(seed, kTripletPurpose, i) and its registrations from
// derive_seed(seed, kRegistrationPurpose, i); triplets run on recognition::detail::kThreads threads,
// merged in triplet order, so the result depends only on (input, parts, params, seed).

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "core/database/database.hpp"
#include "core/parts/part_params.hpp"
#include "core/recognition/geometric_triples.hpp"
#include "core/recognition/hypothesis.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::parts {

struct PartRansacInput {
  const geometry::Cloud& points;                // the region's input cloud (world)
  const std::vector<Eigen::Vector3d>& normals;  // one unit outward normal per point (zero: not a member)
  const geometry::Cloud& free_cloud;            // PC_free,t (world), used when params.use_free_space
  int keep = 0;                                 // > 0: only the best `keep` hypotheses are returned
};

struct PartRansacStats {
  int triplets = 0, registrations = 0, failed = 0;
};

// N = params.num_triplets triplets, R = params.registrations_per_triplet registrations each, every one
// evaluated with Eq 5.1 (field_ops()); best first. `parts` is PartDatabase::parts (coarse normals
// filled). Empty when there are fewer than 3 points with a normal or no triplet spans
// params.triplet_min_dist. `cancel` is checked before each triplet.
[[nodiscard]] std::vector<recognition::Hypothesis> part_ransac(
    const PartRansacInput& input, const database::Database& parts,
    const recognition::RecognitionParams& params, const PartSearchParams& search, std::uint64_t seed,
    const std::atomic<bool>* cancel = nullptr, PartRansacStats* stats = nullptr);

// The point-pair angles of the pair test (shared with Batch RANSAC's geometric registrations).
using recognition::pair_angles;

}  // namespace haptoscope::parts
