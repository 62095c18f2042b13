#include "core/eval/parts_eval.hpp"

#include <algorithm>

#include "core/database/part_store.hpp"
#include "core/parts/parts_engine.hpp"
#include "core/parts/parts_run_key.hpp"
#include "core/parts/parts_step_record.hpp"

namespace haptoscope::eval {

Result<std::shared_ptr<PartsEvaluation>> PartsEvaluation::open(const std::string& db_path,
                                                               const database::Database& objects,
                                                               const parts::PartsParams& params) {
  auto part_set = parts::part_set_identity(db_path);
  if (!part_set) return part_set.error();
  auto records = database::read_parts(db_path);
  if (!records) return records.error();
  if (records->empty())
    return make_error(db_path, "",
                      "the database has no parts; build them with haptoscope db build ... --out DB --parts");
  for (const database::PartRecord& r : *records)
    if (!objects.find(r.object_name))
      return make_error(db_path, "parts",
                        "part " + r.object_name + "#" + std::to_string(r.part_index) +
                            " names an object the database does not hold");
  return std::shared_ptr<PartsEvaluation>(
      new PartsEvaluation(objects, params, std::move(*part_set), std::move(*records)));
}

PartsEvaluation::PartsEvaluation(const database::Database& objects, parts::PartsParams params,
                                 std::string part_set, std::vector<database::PartRecord> records)
    : objects_(objects),
      params_(std::move(params)),
      part_set_(std::move(part_set)),
      records_(std::move(records)) {
  trees_.reserve(records_.size());
  for (std::size_t i = 0; i < records_.size(); ++i) {
    index_[{records_[i].object_name, records_[i].part_index}] = i;
    trees_.emplace_back(records_[i].dense_points);
  }
}

std::string PartsEvaluation::params_hash() const { return parts::parts_params_hash(params_, part_set_); }
std::string PartsEvaluation::params_json() const { return parts::parts_params_json(params_); }

double PartsEvaluation::part_pose_error(const std::string& object, int part_index, const geometry::Pose& T_a,
                                        const geometry::Pose& T_b) const {
  const std::size_t i = index_.at({object, part_index});
  const database::PartRecord& r = records_[i];
  if (r.dense_points.empty()) return 0.0;
  const geometry::Pose T_ba = T_b.inverse(Eigen::Isometry) * T_a;  // part frame at T_a -> at T_b
  constexpr std::size_t kStride = 4;                               // as parts::part_pose_error
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < r.dense_points.size(); k += kStride) {
    const Eigen::Vector3d q = T_ba * r.dense_points[k];
    // Beyond the field's box distance() is a lower bound; the k-d tree is exact everywhere.
    sum += r.distance_field.contains(q) ? r.distance_field.distance(q) : trees_[i].nearest(q).distance;
    ++n;
  }
  return sum / n;
}

std::vector<TruePart> PartsEvaluation::parts_of(const std::string& object) const {
  std::vector<TruePart> out;
  for (const database::PartRecord& r : records_)
    if (r.object_name == object) out.push_back({r.part_index, r.T_object_part});
  return out;
}

Result<std::shared_ptr<const parts::PartDatabase>> PartsEvaluation::part_database() {
  std::lock_guard lock(mutex_);
  if (!loaded_ && load_error_.empty()) {
    auto made = parts::make_part_database(objects_, records_);  // copies the records
    if (made)
      loaded_ = std::make_shared<const parts::PartDatabase>(std::move(*made));
    else
      load_error_ = made.error().message;
  }
  if (!loaded_) return Error{load_error_};
  return loaded_;
}

Status PartsEvaluation::add_part_metrics(const session::Session& session, const engine::Engine& eng,
                                         RunRecord& record) const {
  const std::string& truth = session.ground_truth.object;
  const std::vector<TruePart> true_parts = parts_of(truth);
  const auto& poses = session.ground_truth.T_world_object;
  if (poses.empty()) return Error{"the session's ground truth has no object pose"};
  const PartPoseErrorFn error = [&](int part_index, const geometry::Pose& T_match,
                                    const geometry::Pose& T_true) {
    return part_pose_error(truth, part_index, T_match, T_true);
  };
  for (RunStep& s : record.steps) {
    const auto r = eng.at(s.step);
    const auto* view = r ? dynamic_cast<const parts::PartsStepView*>(r->detail.get()) : nullptr;
    if (view == nullptr) return Error{"step " + std::to_string(s.step) + " has no parts results"};
    std::vector<std::vector<PartMatchRef>> regions;
    for (const parts::RegionReport& g : view->out.regions) {
      if (g.status == parts::RegionStatus::deleted) continue;
      std::vector<PartMatchRef> matches;
      for (const parts::PartMatch& m : g.matches) {
        const auto label = view->part_labels.find(m.part);
        if (label == view->part_labels.end())
          return Error{"step " + std::to_string(s.step) + ", region " + std::to_string(g.id) +
                       ": a match names part " + std::to_string(m.part) + " without a label"};
        matches.push_back({label->second.object, label->second.part_index, m.T_world_part});
      }
      regions.push_back(std::move(matches));
    }
    const geometry::Pose& T_true = poses[std::min(static_cast<std::size_t>(s.step), poses.size() - 1)];
    s.part = part_step_metrics(regions, truth, T_true, true_parts, error);
  }
  return ok_status();
}

MethodHooks PartsEvaluation::hooks() {
  MethodHooks h;
  h.prepare = [this](const session::Session& session,
                     engine::Engine& eng) -> Result<std::shared_ptr<engine::MethodExtension>> {
    auto run = std::make_shared<parts::PartsEngineRun>(
        session, params_, part_set_, [this](const database::Database&) { return part_database(); },
        /*geometry=*/false);
    eng.set_recognizer_factory(run->factory());
    return std::shared_ptr<engine::MethodExtension>(run);
  };
  h.finish = [this](const session::Session& session, const engine::Engine& eng, RunRecord& record) {
    return add_part_metrics(session, eng, record);
  };
  return h;
}

}  // namespace haptoscope::eval
