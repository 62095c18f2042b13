#pragma once
// The two per-hypothesis operations of the recognition methods, behind one seam, so that the same
// algorithm can run on other components: bench/recognition_step.cpp runs the methods on the stock
// PCL parts the thesis used (pcl::KdTreeFLANN for the evaluation, pcl::IterativeClosestPoint for the
// refinement) for an honest in-run speed ratio.
//  - evaluate: Eq 5.1 (Eq 4.1, 4.2, 5.2-5.4) of the step's contact and free-space points against an
//    object of the database at a pose;
//  - refine: ICP of a cloud onto an object from a pose, limited to the maximum pose change (icp.hpp).
// One virtual call per hypothesis, never per point. Implementations must be thread-safe (const) and
// deterministic: the methods call them from kThreads worker threads.

#include <optional>
#include <span>

#include "core/database/database.hpp"
#include "core/geometry/point_grid.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/icp.hpp"

namespace haptoscope::recognition {

// What a hypothesis is evaluated against (world frame).
struct EvaluationClouds {
  std::span<const geometry::Vec3> contact;  // PC_cum,t (or a movable hypothesis' map)
  std::span<const geometry::Vec3> free;     // PC_free,t; empty when free space is off
  const geometry::PointGrid* free_grid =
      nullptr;  // over `free` when not null (lets evaluation skip far points)
};

class HypothesisOps {
 public:
  virtual ~HypothesisOps() = default;
  [[nodiscard]] virtual Evaluation evaluate(const database::Database& db, int object,
                                            const geometry::Pose& T_world_object,
                                            const EvaluationClouds& clouds,
                                            const EvaluationParams& params) const = 0;
  // evaluate() when its log_weight is >= bound, else nullopt (possibly found after part of the
  // points: evaluate_above() in evaluation.hpp). The default evaluates in full and compares.
  [[nodiscard]] virtual std::optional<Evaluation> evaluate_above(const database::Database& db, int object,
                                                                 const geometry::Pose& T_world_object,
                                                                 const EvaluationClouds& clouds,
                                                                 const EvaluationParams& params,
                                                                 double bound) const {
    Evaluation ev = evaluate(db, object, T_world_object, clouds, params);
    if (ev.log_weight < bound) return std::nullopt;
    return ev;
  }
  [[nodiscard]] virtual IcpResult refine(const database::Database& db, int object,
                                         std::span<const geometry::Vec3> source_world,
                                         const geometry::Pose& T_world_object_initial,
                                         const IcpParams& params) const = 0;
};

// Production: evaluation from the object's DistanceField (free-space points culled with the grid,
// bit-identical to visiting them all), refinement by the lean ICP (align_icp) on its fine KdTree.
[[nodiscard]] const HypothesisOps& field_ops();

// Cell side of the free-space grid the methods build per step (m): the free-space resolution.
[[nodiscard]] inline double free_grid_cell(double res_free) { return res_free > 0.0 ? res_free : 0.04; }

}  // namespace haptoscope::recognition
