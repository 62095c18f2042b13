#pragma once
// The per-step recognition methods of METHOD.md §4-§7 behind one interface, so that the engine, the
// CLI and the viewer drive them alike: Batch RANSAC alone, Batch RANSAC + ICP, BRICPSF (static, with
// free space) and BRICPSF for movable objects.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/features/fpfh.hpp"
#include "core/geometry/pose.hpp"
#include "core/recognition/hypothesis.hpp"
#include "core/recognition/recognition_params.hpp"

namespace haptoscope::database {
struct Database;
}

namespace haptoscope::recognition {

class HypothesisOps;  // hypothesis_ops.hpp

// parts: recognition by parts (core/parts, thesis §9.3); make_recognizer has no recogniser for it (it needs
// the part database): the viewer gives the engine one through Engine::set_recognizer_factory.
enum class Method { batch_ransac, batch_ransac_icp, bricpsf, bricpsf_movable, parts };
[[nodiscard]] bool parse_method(const std::string& text, Method& out);  // "batch-ransac", ...
[[nodiscard]] const char* to_string(Method method);

// One step's history entry of a hypothesis (DESIGN.md: lineage in the viewer).
struct HypothesisStepRecord {
  int step = 0;
  double weight = 0.0, wt_cont = 0.0, wt_free = 0.0, log_weight = 0.0;
  int rank = -1;                                               // 0 = top-1 at this step
  geometry::Pose icp_correction = geometry::Pose::Identity();  // world frame: T_after = correction * T_before
};

struct TrackedHypothesis {
  Hypothesis hypothesis;  // current pose and evaluation; id stable over steps
  std::vector<HypothesisStepRecord> history;
  geometry::Cloud map;  // movable method: the hypothesis's own object map PC^k_cum,t (world); else empty
};

// What a method receives per exploration step (plain values from core/mapping).
struct StepInput {
  int step = 0;
  bool valid = true;                               // invalid steps keep the state (movable: object not moved)
  const geometry::Cloud* contact_cloud = nullptr;  // PC_cum,t (static methods)
  const geometry::Cloud* free_cloud = nullptr;     // PC_free,t (may be empty; ignored when movable)
  const geometry::Cloud* new_points = nullptr;     // PC_new,t: this step's contact points (movable)
  const geometry::Cloud* viewpoints = nullptr;     // sensor positions for normal orientation (optional)
  // Per point of contact_cloud (optional, from mapping::SessionMapper): unit outward normals from the
  // pads that touched it (used when params.tactile_normals) and the patch-border mask (1 = border; used when
  // params.patch_border_mask). nullptr or a size other than contact_cloud's: not used.
  const std::vector<Eigen::Vector3d>* normals = nullptr;
  const std::vector<std::uint8_t>* boundary = nullptr;
  // Tactile-Image features (§9.1, used when params.tactile_image_features; mapping::StepMaps): per point
  // of contact_cloud the Eq 9.1 running mean, per point of new_points its image's FPFH (all-zero:
  // seen only by border sensels, never a triplet member). nullptr or another size: not used.
  const std::vector<features::Fpfh>* features = nullptr;
  const std::vector<features::Fpfh>* new_point_features = nullptr;
};

struct StageTimes {
  double features_ms = 0.0, pruning_ms = 0.0, ransac_ms = 0.0, icp_ms = 0.0, evaluation_ms = 0.0,
         free_space_ms = 0.0, total_ms = 0.0;
};

struct StepOutput {
  int step = 0;
  std::vector<TrackedHypothesis> ranked;  // the state after this step, best first (at most np)
  StageTimes times;
  bool cancelled = false;
};

class Recognizer {
 public:
  virtual ~Recognizer() = default;
  // Steps must come in order 0, 1, 2, ...; `cancel` is checked per hypothesis / per RANSAC batch.
  [[nodiscard]] virtual StepOutput step(const StepInput& input, const std::atomic<bool>* cancel) = 0;
  [[nodiscard]] virtual Method method() const = 0;
};

// A recogniser of the given method over a loaded database. Every random draw derives from
// (seed, step, params_hash(params)), so a run is deterministic. The database must outlive it.
[[nodiscard]] std::unique_ptr<Recognizer> make_recognizer(Method method, const database::Database& db,
                                                          const RecognitionParams& params,
                                                          std::uint64_t seed);
// The same method with its per-hypothesis evaluation and ICP done by `ops` (hypothesis_ops.hpp; the
// overload above uses field_ops()). `ops` must outlive the recogniser.
[[nodiscard]] std::unique_ptr<Recognizer> make_recognizer(Method method, const database::Database& db,
                                                          const RecognitionParams& params, std::uint64_t seed,
                                                          const HypothesisOps& ops);

}  // namespace haptoscope::recognition
