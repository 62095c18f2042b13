#pragma once
// Every recognition threshold of METHOD.md §1-§7 in one plain struct, named as in METHOD.md, with the
// thesis default, its unit and a one-line doc. A descriptor table (recognition_params.cpp) drives JSON
// load/save, `--set name=value`, validation (message names the parameter and its valid range) and a
// stable hash that identifies a parameter set (results cache key, DESIGN.md).

#include <cstdint>
#include <span>
#include <string>
#include <variant>

#include "core/common/result.hpp"

namespace haptoscope::recognition {

struct RecognitionParams {
  // §1 Sensors
  double contact_threshold = 0.1;  // fraction of e_max: sensel j is in contact iff e_j > this * e_max
  double sigma_sensel = 0.0008;    // m: Eq 3.2 std dev of z_j (the 20 % presets' z component, 0.8 mm)
  // §2 Fusion and free space
  double voxel_leaf = 0.005;  // m: voxel grid leaf of PC_cum (the 5 mm pad pitch, the DB coarse leaf)
  double s_objmax = 0.20;     // m: Eq 3.4 maximum object length; box B grows by 2 s_objmax
  double res_free = 0.04;     // m: Eq 3.4 free-space cloud resolution (one point per cube)
  // §3 Features
  double normal_radius = 0.007;         // m: normal estimation radius (§6.1.3, 12x6 sensors)
  double feature_radius = 0.010;        // m: FPFH radius (§6.1.3, 12x6 sensors)
  bool tactile_image_features = false;  // §9.1: input FPFH per Tactile Image fused by Eq 9.1, not PC_cum's
  bool tactile_normals = true;     // §3: query normals = the normals of the pads that touched each point
                                   // (false: PCA on PC_cum at normal_radius, flipped away from its centroid)
  bool patch_border_mask = false;  // §4.3: points on contact patch borders are not triplet members (off:
                                   // lowered the ground rate, docs/accuracy.md)
  // §4 Batch RANSAC
  double triplet_min_dist = 0.02;       // m: triplet points pairwise farther than this (not in the thesis)
  double triplet_dist_tol = 0.005;      // m: candidate pairwise distances match the input's within this
  int num_triplets = 15;                // N: triplets per Batch RANSAC run
  int registrations_per_triplet = 200;  // R: registrations per triplet (N*R hypotheses)
  int pruning_neighbours = 3000;        // W: nearest database features kept per triplet feature
  double d_outlier = 0.20;              // m: Eq 4.1 outlier distance (§6.1.3 prints 20 cm)
  int registration_candidates = 0;      // M: candidate registrations drawn per triplet, the R best on a
                                        // prescreen subsample are kept (<= R: R draws, the thesis; not in it)
  int prescreen_points = 32;            // contact points of that prescreen subsample (not in the thesis)
  int geometric_registrations = 25;  // of the R registrations per triplet, this many from candidates chosen
                                     // by geometry, every coarse point a first candidate (the rest FPFH-
                                     // pruned; 0: the thesis; not in it; geometric_triples.hpp)
  double pair_normal_tolerance = 0.35;  // rad: the geometric candidates' normal point-pair angles must match
                                        // the input's within this (20 deg, as the parts' search; not in it)
  // §5 Evaluation with free space
  double d_thresh = 0.02;      // m: Eq 5.3 free-space distance threshold (= res_free / 2)
  double lambda = 0.02;        // 1: Eq 5.4 weight of the free-space error
  bool use_free_space = true;  // multiply wt_free into Eq 5.1 (off: wt = wt_cont, `--no-free-space`)
  // §6 BRICPSF
  int num_hypotheses = 100;      // np: hypotheses in the state
  double psi = 0.8;              // Psi: share of the state kept from evolved hypotheses (rest from RANSAC)
  int max_fresh_per_object = 0;  // at most this many of the (1-Psi) np new hypotheses per object (0: no
                                 // limit, the thesis; not in it)
  int icp_max_iterations = 8;    // ICP iterations per hypothesis and step (not in the thesis; was 20)
  double icp_max_correspondence = 0.03;  // m: ICP pairs farther than this are rejected
  double icp_max_translation = 0.02;     // m: max total ICP change of the object origin per step
  double icp_max_rotation = 0.2;         // rad: max total ICP change of orientation per step
  double icp_convergence = 1e-4;         // m: ICP stops when an iteration moves no contact point farther
                                         // against the object (0.1 mm; not in the thesis; icp.hpp)
  double sigma_eef = -1.0;  // m: per-step EEF position error (std dev per axis, METHOD.md §10) that BRICPSF
                            // (static) corrects each hypothesis' contact points for per step before Eq 5.1
                            // (0: no correction, the thesis; < 0: from the session, the engine's
                            // effective_params: its preset's EEF error, underwater 0.01, ground 0; not in
                            // the thesis; step_offsets.hpp). The recognisers treat < 0 as 0.
  // §7 Movable objects
  int num_triplets_movable = 50;        // N for movable sessions
  double max_motion = 0.03;             // m: maximum allowed object translation per step (3 sigma_t, 1 cm)
  double max_motion_rotation = 0.26;    // rad: maximum allowed object rotation per step (3 x 5 deg)
  double penalty_icp = 0.9;             // Eq 5.5 factor when the motion exceeds 2 x the maximum motion
  double penalty_pts_min = 0.8;         // Eq 5.6 penalty_pts at the fewest map points of the state
  double penalty_pts_max = 1.0;         // Eq 5.6 penalty_pts at the most map points of the state
  int min_valid_points = 40;            // a movable step is valid only with more contact points than this
  int icp_max_iterations_movable = 20;  // ICP iterations of the movable motion estimate (not in the
                                        // thesis: each step estimates a new motion of up to 3 sigma_t, so
                                        // it cannot carry convergence over steps as the static filter does)
  double d_outlier_movable = 0.01;      // m: Eq 4.1 d_outlier of the movable method's wt_cont (Eq 5.5;
                                    // not in the thesis: at 0.20 m wt_cont ~ 0.999 and Eq 5.6 ranks alone)
  double sigma_point_movable = 0.003;    // m: the motion estimate's point-to-plane residual std dev against
                                         // its N(max_motion / 3) motion prior (0: the thesis's point-to-
                                         // point ICP; not in the thesis; motion_icp.hpp)
  int max_fresh_per_object_movable = 3;  // at most this many of the movable method's Batch RANSAC
                                         // hypotheses per object and step (the first step's np included;
                                         // 0: no limit, the thesis; not in it; bricpsf_movable.cpp)
  int geometric_registrations_movable = 25;  // geometric_registrations of the movable method's Batch
                                             // RANSAC (0: all FPFH-pruned, the thesis; not in it;
                                             // bricpsf_movable.cpp)
};

// One row of the descriptor table.
struct ParamDescriptor {
  using Member =
      std::variant<double RecognitionParams::*, int RecognitionParams::*, bool RecognitionParams::*>;
  const char* name;  // METHOD.md name (JSON key, `--set` name)
  Member member;
  const char* unit;  // "m", "rad", "1" (dimensionless), "count", "bool"
  double min;        // valid range (ignored for bool)
  double max;
  bool min_exclusive;    // true: value must be > min
  const char* equation;  // "Eq 5.4", "§4.3", ...
  const char* doc;       // one line
};

// The table, in struct order; names are unique.
[[nodiscard]] std::span<const ParamDescriptor> param_descriptors();
[[nodiscard]] const ParamDescriptor* find_param(const std::string& name);  // nullptr if unknown

// Each value inside its range and the cross-checks (penalty_pts_min <= penalty_pts_max); the error
// names the first offending parameter and the valid range.
[[nodiscard]] Status validate(const RecognitionParams& params);

// `--set name=value`: unknown name, unparsable value (wrong type) or out-of-range → error naming the
// parameter (and the valid range). `params` is unchanged on error.
[[nodiscard]] Status set_param(RecognitionParams& params, const std::string& name, const std::string& value);
// "name=value" as typed on the command line.
[[nodiscard]] Status set_param(RecognitionParams& params, const std::string& assignment);

// JSON object {name: value}; keys not present keep their defaults. Unknown key, wrong JSON type or
// out-of-range value → error naming the source, the key and the valid range; then validate().
[[nodiscard]] Result<RecognitionParams> params_from_json(const std::string& text,
                                                         const std::string& source = "parameters");
[[nodiscard]] Result<RecognitionParams> load_params(const std::string& path);
// Every parameter, in table order, pretty-printed (indent 2). Doubles round-trip exactly.
[[nodiscard]] std::string params_to_json(const RecognitionParams& params);
[[nodiscard]] Status save_params(const RecognitionParams& params, const std::string& path);

// Canonical serialisation: "haptoscope.recognition.params.v1\n" then "name=value\n" per parameter with
// names sorted, doubles as the 16-hex-digit IEEE-754 bit pattern (-0 as +0), ints in decimal, bools 0/1.
[[nodiscard]] std::string canonical_params(const RecognitionParams& params);
// FNV-1a 64 of canonical_params(), 16 lower-case hex digits. Independent of JSON key order/format.
[[nodiscard]] std::string params_hash(const RecognitionParams& params);

}  // namespace haptoscope::recognition
