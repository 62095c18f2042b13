#pragma once
// Object recognition by part fitting (thesis §9.3.4, Algorithms 2 and 3, Eq 9.2, Eq 9.3 as decided in
// METHOD.md §9). Input: per region its top t part matches (part, T_world_part, weight) from the
// region's BRICPSF filter. Output: object hypotheses (object, T_world_object, the part matches they
// contain, Eq 9.2 weight), best first.
//
// - A part match proposes T_world_object = T_world_part T_object_part^-1.
// - CheckPartPlacement: the match's part pose against the pose the hypothesis expects for that part,
//   D = (T_world_object T_object_part)^-1 T_world_part; the 6 dofs are D's translation (part frame)
//   and the components of D's rotation vector; each must be below its threshold.
// - Eq 9.3 (decision): Errors = prod_dof (1 - delta_dof / thresh_dof); the region that created the
//   hypothesis has Errors = 1.
// - Eq 9.2: weight = sum_r W_pr (pts_r / max_r pts_r) Errors_pr, with W_pr the match's Eq 5.1 weight
//   relative to its region's best match (exp(log w - max log w)), which the CDF sampling also uses.
// - Algorithm 2 line 13-14: an AddRegion that adds nothing returns s unchanged; that copy is not added
//   again (it would only duplicate s).

#include <cstdint>
#include <optional>
#include <vector>

#include "core/parts/part_database.hpp"
#include "core/parts/part_params.hpp"

namespace haptoscope::parts {

struct PartMatch {
  int part = -1;  // index into PartDatabase
  geometry::Pose T_world_part = geometry::Pose::Identity();
  double weight = 0.0;      // Eq 5.1
  double log_weight = 0.0;  // ln Eq 5.1 (ranks where the weight underflows)
};

struct RegionMatches {
  int region = -1;                 // region id
  int points = 0;                  // pts_r: the region's input cloud size
  std::vector<PartMatch> matches;  // best first (at most t are used)
};

struct FittedPart {
  int region = 0;       // index into the RegionMatches list
  int match = 0;        // index into that region's matches
  double errors = 1.0;  // Eq 9.3
};

struct ObjectHypothesis {
  int object = -1;  // index into the object database
  geometry::Pose T_world_object = geometry::Pose::Identity();
  std::vector<FittedPart> parts;  // at most one per region
  double weight = 0.0;            // Eq 9.2
};

// Eq 9.3 (decision) of a pose difference; nullopt when a dof is at or above its threshold
// (CheckPartPlacement fails).
[[nodiscard]] std::optional<double> placement_errors(const geometry::Pose& T_expected,
                                                     const geometry::Pose& T_actual,
                                                     const FittingParams& params);

// Eq 9.2 of `h` over `regions`.
[[nodiscard]] double hypothesis_weight(const ObjectHypothesis& h, const std::vector<RegionMatches>& regions);

// Algorithm 2 (with Algorithm 3). Deterministic in `seed`. Result best first (higher weight, then
// more parts, then lower object index), near-identical hypotheses (same object, < 2 mm, < 0.02 rad)
// kept once, at most max_hypotheses.
[[nodiscard]] std::vector<ObjectHypothesis> fit_parts(const std::vector<RegionMatches>& regions,
                                                      const PartDatabase& parts, const FittingParams& params,
                                                      std::uint64_t seed);

// The next region to explore (§9.3.4): a random dense point, in the world, of a part of the top
// hypothesis's object that the hypothesis does not contain; nullopt when it contains them all.
[[nodiscard]] std::optional<Eigen::Vector3d> next_point(const ObjectHypothesis& top,
                                                        const std::vector<RegionMatches>& regions,
                                                        const PartDatabase& parts, std::uint64_t seed);

}  // namespace haptoscope::parts
