#pragma once
// Parameters of fusion and free space (METHOD.md §2, §5; thesis §3.4, §3.5). Units: metres.

namespace haptoscope::mapping {

struct MappingParams {
  double voxel_leaf = 0.002;         // Eq 3.3 fusion: voxel-grid leaf of the cumulative cloud PC_cum,t (m)
  double s_objmax = 0.20;            // Eq 3.4: largest expected object size in the database (m)
  double res_free = 0.04;            // Eq 3.4: free-space cloud resolution, one point per res_free cube (m)
  double octomap_resolution = 0.01;  // OctoMap leaf size (m); 1 cm: finer than the 8 mm swept-volume
                                     // samples would leave holes, res_free is rounded to a multiple of it
  double contact_threshold = 0.1;    // sensel in contact iff e_j > contact_threshold * e_max (§1)
  double sigma_sensel = 0.0;         // Eq 3.2 resampling of z_j (m); 0: the sensor model's z*_j as is
  double prob_hit = 0.7;             // OctoMap occupancy update for a cell holding a contact point
  double prob_miss = 0.4;            // OctoMap occupancy update for a cell seen free at a step
  bool free_space_from_invalid_steps = false;  // false: an invalid step (Step::valid) changes no map
  // §9.1: FPFH per Tactile Image (its own points, the pad normal) fused into PC_cum by Eq 9.1
  // (features/tactile_feature_fusion.hpp); off: StepMaps carries no features.
  bool tactile_image_features = false;
  double feature_radius = 0.010;  // FPFH support radius of the Tactile-Image features (m)
  // 0: every sensel of an image has the pad normal (§9.1 as implemented); > 0: PCA over the image's
  // own points within this radius, oriented by the pad normal (a variant bench_feature_rank measures).
  double tactile_image_normal_radius = 0.0;
};

}  // namespace haptoscope::mapping
