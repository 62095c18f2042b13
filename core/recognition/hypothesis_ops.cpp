#include "core/recognition/hypothesis_ops.hpp"

namespace haptoscope::recognition {
namespace {

class FieldOps final : public HypothesisOps {
 public:
  Evaluation evaluate(const database::Database& db, int object, const geometry::Pose& T_world_object,
                      const EvaluationClouds& clouds, const EvaluationParams& params) const override {
    const geometry::DistanceField& field = db.objects[static_cast<std::size_t>(object)].model.distance_field;
    if (clouds.free_grid != nullptr)
      return recognition::evaluate(T_world_object, clouds.contact, clouds.free, *clouds.free_grid, field,
                                   params);
    return recognition::evaluate(T_world_object, clouds.contact, clouds.free, field, params);
  }
  std::optional<Evaluation> evaluate_above(const database::Database& db, int object,
                                           const geometry::Pose& T_world_object,
                                           const EvaluationClouds& clouds, const EvaluationParams& params,
                                           double bound) const override {
    const geometry::DistanceField& field = db.objects[static_cast<std::size_t>(object)].model.distance_field;
    return recognition::evaluate_above(T_world_object, clouds.contact, clouds.free, clouds.free_grid, field,
                                       params, bound);
  }
  IcpResult refine(const database::Database& db, int object, std::span<const geometry::Vec3> source_world,
                   const geometry::Pose& T_world_object_initial, const IcpParams& params) const override {
    return align_icp(source_world, db.objects[static_cast<std::size_t>(object)].fine_tree,
                     T_world_object_initial, params);
  }
};

}  // namespace

const HypothesisOps& field_ops() {
  static const FieldOps ops;
  return ops;
}

}  // namespace haptoscope::recognition
