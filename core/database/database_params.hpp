#pragma once
// Parameters of database generation (METHOD.md §3, thesis §4.2). Plain structs with documented
// defaults; every field that changes the stored data enters the params hash, so changing one
// rebuilds every object.

#include <cstdint>
#include <string>

#include "core/features/fpfh.hpp"
#include "core/geometry/distance_field.hpp"

namespace haptoscope::database {

// The simulated laser scanner: a range camera (pinhole, square image) aimed at the centre of the
// object's bounding sphere; it returns the first hit of each pixel ray.
struct ScanParams {
  int rays_per_side = 96;    // image of rays_per_side^2 rays (~2.6 mm apart across a 20 cm object)
  double s_objmax = 0.20;    // m (METHOD.md §3): the scanner stands at 2 s_objmax from the centre
  double fov_margin = 1.05;  // the field of view covers the bounding sphere radius times this
  bool jitter = true;        // a seeded sub-pixel offset per scan, so repeated views fill the gaps
  // Placement (§4.2): Widest Unexplored Cone around the cumulative scan cloud, a random direction
  // every random_every-th iteration (and at iteration 0) to escape local minima.
  int random_every = 2;
  // Each random escape draws this many directions and keeps the one whose scan would add the most
  // coverage (a next-best-view on the CAD model; 1 = the thesis's single random direction).
  int escape_candidates = 8;
  // Aimed candidates look at their uncovered sample with a field of view covering this radius (m);
  // 0 = aimed candidates look at the centre with the full field of view.
  double aimed_patch_radius = 0.03;
  // Half of the aimed candidates (the later ones) look at a patch of this radius instead: 4x denser
  // rays, for surface seen only through slits and gaps at grazing angles (docs/database.md).
  double aimed_fine_patch_radius = 0.01;
  // With the reachable surface known, an aimed candidate tests up to this many viewpoints for the one
  // that faces its sample most squarely (docs/database.md).
  int aim_tries = 256;
  int max_iterations = 96;  // hard stop
  int min_iterations = 8;   // never stop before this
  // Stop when the coverage gained over the last `patience` iterations is below min_gain (a share).
  int patience = 8;
  double min_gain = 0.0002;
  double wuc_leaf = 0.010;  // the WUC runs on the cumulative cloud voxel-filtered at this leaf (m)
};

struct DatabaseParams {
  ScanParams scan;
  double fine_leaf = 0.002;                      // m: fine cloud (evaluation, ICP, distance field)
  double coarse_leaf = 0.005;                    // m: coarse cloud, one FPFH per point (the 5 mm pad pitch)
  features::FeatureParams features;              // normal radius 7 mm, feature radius 10 mm (METHOD.md §3)
  geometry::DistanceFieldParams distance_field;  // 2 mm grid, 3 cm margin, clamped at 0.25 m
  double coverage_distance = 0.002;              // m: a surface sample is covered within this of a fine point
  int coverage_samples = 50000;                  // area-weighted surface samples per object
  double coverage_target = 0.98;                 // on the reachable surface; objects below get a warning
  // Reachable surface: a sample is reachable when it is directly visible from one of reach_viewpoints
  // positions on the scanner sphere (or along its normal): the line from it, beyond reach_tolerance
  // (a numerical clearance, so that its own and adjacent triangles do not block the line), to there is
  // clear. Surface hidden under other surface, however shallow (doubled walls, the inside of a closed
  // thin wall, faces between touching parts), is not reachable (docs/database.md, "Coverage").
  // Two tiers (reachability.hpp): every sample tries reach_coarse_viewpoints of them; unseen samples
  // within reach_grow_radius of a reachable one try the reach_local_viewpoints nearest to the
  // direction that sees it, then the others.
  int reach_viewpoints = 1024;
  int reach_coarse_viewpoints = 256;
  int reach_local_viewpoints = 128;
  double reach_tolerance = 0.0001;      // m (was 2 mm: that counted surface up to 2 mm under visible surface)
  double reach_grow_radius = 0.004;     // m (older files: 2 reach_tolerance)
  std::uint64_t seed = 1;               // mixed with the object's input hash for every stream
  std::size_t max_triangles = 2000000;  // meshes above are rejected for the database
};

// Canonical JSON of every field (fixed order and formatting: the params hash is over this text).
[[nodiscard]] std::string params_json(const DatabaseParams& params);
// Parses params_json output (for db info / load); false on a malformed or incomplete text.
[[nodiscard]] bool parse_params_json(const std::string& text, DatabaseParams& out);
// SHA-256 hex of params_json.
[[nodiscard]] std::string params_hash(const DatabaseParams& params);

}  // namespace haptoscope::database
