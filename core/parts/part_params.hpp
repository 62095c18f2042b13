#pragma once
// Parameters of recognition by parts (METHOD.md §3 "Part database", §9; thesis §9.2, §9.3). Plain
// structs named after the thesis, with the thesis's defaults where it gives them (Algorithms 2, 3:
// N = 100, t = 50, Q = 50, K = 100; the exit strategy's 0.3 overlap) and this project's choices
// (documented in docs/parts.md) where it does not.

#include <string>

#include "core/common/result.hpp"

#include "core/features/fpfh.hpp"
#include "core/mapping/cumulative_edges.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::parts {

// The part database (§9.2). Deviation (docs/parts.md): the edges of a database object come from the
// mesh's sharp features (dihedral angle above sharp_angle, and open boundaries), merged by the same
// cumulative-edge code (mapping::CumulativeEdges) as the Tactile-Image edges; not from a simulated
// edge-following + WUC scan (too slow for this machine's budget).
struct PartBuildParams {
  double sharp_angle = 0.70;    // rad (40 deg): a mesh edge whose faces' normals differ by more is an edge
  double edge_spacing = 0.002;  // m: samples along each sharp mesh edge
  mapping::CumulativeEdgeParams edges;  // merge_distance 4 mm, point leaf 2 mm (§8.3)
  double surface_distance = 0.015;   // m: surface points within this of an edge point join the part (§9.2)
  int min_edge_points = 5;           // cumulative edges with fewer points define no part (noise, slivers)
  int min_sparse_points = 8;         // a part needs this many sparse (featured) points
  features::FeatureParams features;  // normal 7 mm, FPFH 10 mm (METHOD.md §3), over the dense part cloud
};

// Canonical JSON of every field (stored as meta.parts_params).
[[nodiscard]] std::string part_params_json(const PartBuildParams& params);

// Region segmentation and tracking (§9.3.1, §9.3.2).
struct RegionParams {
  double region_distance =
      0.015;  // m: PC_cum points within this of a region's edge points (= surface_distance)
  double modified_share = 0.10;  // a region whose point count changed by more than this share is Modified
  int min_region_points = 12;    // fewer segmented points: not a region yet (no filter)
  int min_edge_points = 3;       // cumulative edges with fewer points are no region
  // Tactile-Image edges whose compression rises inward by more than this (mean over the edge of the
  // compression 3 sensels up its gradient minus the edge sensel's) are contact peripheries on curved
  // surfaces, not object edges, and do not join the cumulative edges the regions come from
  // (sensor/edge_periphery.hpp). Not in the thesis (project choice, docs/parts.md "Session 8"): 145 of
  // the 187 edges on the round-rim objects lie on their smooth sides; 0.05 drops 73 % of those and
  // keeps 79 % (rims) / 85 % (straight edges) of the true ones. >= 1 keeps every edge: the default,
  // because on sessions recorded without the test (the follower's default) dropping the edges
  // afterwards lowered the rates (measured: correct run-steps 126 vs 138 of 400); sessions recorded
  // with `record --edge-max-rise X` are to be run with the same X (the follower saw those edges):
  // a session that stores the recorder's value (format 3, recording_params.edge_max_rise) replaces
  // this one (parts/recording_params.hpp) unless edge_max_rise_given.
  double edge_max_rise = 1.0;
  // Set by set_parts_param("part_edge_max_rise=X") (an explicit --set): the recording's value is then
  // not used. Not part of the stored run's key (the value used is).
  bool edge_max_rise_given = false;
};

// The exit strategy (§9.3.3).
struct ExitParams {
  double overlap_min = 0.3;         // n_overlap / N must exceed this (thesis §10.2)
  double overlap_distance = 0.005;  // m: a part point is overlapped with an input point this near
  double part_quality_min = 0.5;    // Eq 5.1 weight of the top match must exceed this (not in the thesis)
};

// Part fitting (Algorithms 2 and 3, Eq 9.2, Eq 9.3).
struct FittingParams {
  int num_samples = 100;             // N: single-region hypotheses sampled (Algorithm 2 line 3)
  int matches_per_region = 50;       // t: top part matches of each region filter used
  int attempts_per_region = 50;      // Q: AddRegion attempts per region (Algorithm 2 line 11)
  int add_region_tries = 100;        // K: tries inside AddRegion (Algorithm 3 line 3)
  double thresh_translation = 0.02;  // m: CheckPartPlacement, per translational dof (part frame)
  double thresh_rotation = 0.25;     // rad: CheckPartPlacement, per rotational dof (XYZ angles)
  int max_hypotheses = 100;          // object hypotheses reported (best first, near-duplicates dropped)
  // A region's part matches (its filter's state, at most t) list the best hypothesis of each part
  // first, in weight order, then the other hypotheses in weight order (parts_recognizer.hpp). Not in
  // the thesis (docs/parts.md "Distinct parts"): the state holds the same part at several nearby poses,
  // which filled the top 5 with one part. Off by default: the list is then no longer ordered by weight
  // past the distinct block, which `run --json` readers and the stored results assume (best first).
  bool distinct_parts_first = false;
};

// How the region filters search for registrations (part_ransac.hpp; not in the thesis, docs/parts.md).
struct PartSearchParams {
  // true: Batch RANSAC as for whole objects (FPFH pruning to W = filter.pruning_neighbours);
  // false: part_ransac() below (every part point a candidate, pairs checked by distance and normals).
  bool feature_pruning = false;
  double normal_tolerance = 0.35;  // rad: point-pair angles must match the input's within this (20 deg)
};

struct PartsParams {
  RegionParams regions;
  ExitParams exit;
  FittingParams fitting;
  PartSearchParams search;
  // The per-region BRICPSF filters (§9.3.2): the recognition parameters, with a smaller state than
  // the whole-object filter (several filters per step share the 250 ms budget, docs/parts.md).
  recognition::RecognitionParams filter = [] {
    recognition::RecognitionParams p;
    p.num_triplets = 8;
    p.registrations_per_triplet = 100;
    p.num_hypotheses = 50;
    p.pruning_neighbours = 1000;  // only with search.feature_pruning
    // Project choices for parts (docs/parts.md "Accuracy"): the thesis's d_outlier 0.2 m and its
    // 4 cm free-space cubes are for whole objects; with them every part lying within a few mm of a
    // region scores the same (ln w ~ -0.0001) and no 4 cm cube near a part is wholly free. A region
    // is a few cm across: Eq 4.1 with 1 cm, free space at the OctoMap leaf (1 cm, d_thresh = res_free / 2).
    p.d_outlier = 0.01;
    p.res_free = 0.01;
    p.d_thresh = 0.005;
    return p;
  }();
};

// `--set name=value` for recognition by parts: part_feature_pruning (0/1) and part_normal_tolerance
// (rad) set `search`, part_distinct_first (0/1) `fitting`, part_edge_max_rise (compression, >= 0)
// `regions`; every other name is a region-filter parameter (recognition::set_param on
// `filter`). Errors name the parameter and what was expected; `params` is unchanged on error.
[[nodiscard]] Status set_parts_param(PartsParams& params, const std::string& assignment);

}  // namespace haptoscope::parts
