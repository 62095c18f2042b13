#pragma once
// Batch RANSAC (METHOD.md §4, thesis §4.3): N triplets of input points, each pruned to the W nearest
// database features per point, R same-object registrations per triplet by Arun's SVD, every one
// evaluated with evaluate() (Eq 4.1/4.2, with free space Eq 5.1-5.4). Returns the N*R (or fewer)
// hypotheses best first. With geometric_registrations G > 0 (a project choice), the last min(G, R) of
// a triplet's R registrations take their candidates by geometry instead (geometric_triples.hpp: every
// coarse point a first candidate, distances and the normals' point-pair angles), drawn from
// derive_seed(seed, kGeometricPurpose, i); with G >= R no feature is computed or pruned.
//
// Determinism: triplet i draws from derive_seed(seed, kTripletPurpose, i) and its registrations from
// derive_seed(seed, kRegistrationPurpose, i); triplets run on worker threads but are merged in triplet
// order, so the result depends only on (input, database, params, seed), not on the thread count. The
// caller derives `seed` from (session seed, step, parameter hash) (DESIGN.md).
// Cancellation: `cancel` is checked before each triplet; a cancelled run returns what was finished.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/database/database.hpp"
#include "core/features/fpfh.hpp"
#include "core/geometry/pose.hpp"
#include "core/recognition/hypothesis.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::recognition {

class HypothesisOps;  // hypothesis_ops.hpp

inline constexpr std::uint64_t kTripletPurpose = 0x7472697070ull;       // "tripp"
inline constexpr std::uint64_t kRegistrationPurpose = 0x7265676973ull;  // "regis"
inline constexpr std::uint64_t kGeometricPurpose = 0x67656f6d65ull;     // "geome": geometric registrations

// Normals and FPFH of the input cloud (METHOD.md §3) at params.normal_radius / feature_radius.
struct InputFeatures {
  std::vector<Eigen::Vector3d> normals;  // one per point; zero where a point has < 3 neighbours
  std::vector<features::Fpfh> features;  // one per point (all points) or empty
};

// Normals flipped towards `viewpoints` (one per point, e.g. the sensor position that touched it, or a
// single one for all) or, with none, away from the cloud's centroid (features::estimate_normals).
[[nodiscard]] std::vector<Eigen::Vector3d> input_normals(const geometry::Cloud& cloud,
                                                         const RecognitionParams& params,
                                                         const geometry::Cloud& viewpoints = {});
// Normals and the FPFH of every point.
[[nodiscard]] InputFeatures input_features(const geometry::Cloud& cloud, const RecognitionParams& params,
                                           const geometry::Cloud& viewpoints = {});

struct BatchRansacInput {
  const geometry::Cloud& contact_cloud;  // PC_cum,t (world)
  const geometry::Cloud& free_cloud;     // PC_free,t (world), may be empty; used when params.use_free_space
  // Normal orientation when normals are computed here: see input_normals(). nullptr: away from centroid.
  const geometry::Cloud* viewpoints = nullptr;
  // Precomputed normals (one per contact point); nullptr: computed here.
  const std::vector<Eigen::Vector3d>* normals = nullptr;
  // Precomputed FPFH (one per contact point); nullptr: computed here for the triplet points only.
  const std::vector<features::Fpfh>* features = nullptr;
  // Patch-boundary mask (one per contact point; non-zero: on a patch boundary, never a triplet member,
  // §4.3). nullptr: no mask. Points with a zero normal are never triplet members either.
  const std::vector<std::uint8_t>* boundary = nullptr;
  // The evaluation of every registration (hypothesis_ops.hpp); nullptr: field_ops().
  const HypothesisOps* ops = nullptr;
  // > 0: return only the best `keep` hypotheses (the methods keep at most np); an evaluation that
  // certainly ranks below the `keep` best of its worker thread so far is stopped early
  // (HypothesisOps::evaluate_above). The result is the first `keep` of the full result, whatever
  // the thread count and schedule. 0: every hypothesis.
  int keep = 0;
  // > 0: at most this many hypotheses per object, the best of each (then at most `keep` in all); an
  // evaluation that certainly ranks below this many of its object is stopped early. The result is
  // the full result filtered so, whatever the thread count. 0: no limit per object.
  int keep_per_object = 0;
};

// What happened, for reports, the engine's per-stage timings and the bench.
struct BatchRansacStats {
  int eligible_points = 0;       // input points allowed as triplet members
  int triplets_sampled = 0;      // triplets found (<= N)
  int triplets_processed = 0;    // triplets pruned and registered (< triplets_sampled when cancelled)
  int registrations = 0;         // successful registrations = hypotheses returned
  int failed_registrations = 0;  // samples that found no same-object, distance-consistent candidates
  int evaluations_stopped = 0;   // registrations whose evaluation stopped early (keep > 0)
  bool cancelled = false;
  std::string message;  // why nothing (or less) was sampled: "fewer than 3 eligible points", ...
  // Seconds. features: normals + FPFH (wall); the others: summed over worker threads (CPU seconds).
  double features_s = 0.0, pruning_s = 0.0, registration_s = 0.0, evaluation_s = 0.0;
  double total_s = 0.0;  // wall
};

// `threads`: worker threads over triplets (0 = hardware concurrency); the result does not depend on it.
[[nodiscard]] std::vector<Hypothesis> batch_ransac(const BatchRansacInput& input,
                                                   const database::Database& db,
                                                   const RecognitionParams& params, std::uint64_t seed,
                                                   const std::atomic<bool>* cancel = nullptr,
                                                   BatchRansacStats* stats = nullptr, int threads = 0);

}  // namespace haptoscope::recognition
