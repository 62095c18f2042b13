#pragma once
// `haptoscope eval --method parts` (issue 6 "Experiments"): the runner hooks (eval_runner.hpp) that
// run each session's recognition by parts through the engine as `haptoscope run --method parts`
// does (parts::PartsEngineRun: stored in the session under the parts params hash, a stored run is
// served without loading the part database or running a filter), and the part metrics of every step
// from the stored or computed part matches (part_rate.hpp: a correct part in some region's top 5 =
// a part of the true object within 1 cm ADD-S of its true pose).
//
// One PartsEvaluation serves all sessions and workers: the part records are read once (their
// geometry gives the parts' ADD-S), the part database for computing is built once, on the first
// session that is not served from its results cache, and shared read-only.

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "core/eval/eval_runner.hpp"
#include "core/eval/part_rate.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/parts/part_database.hpp"
#include "core/parts/part_params.hpp"

namespace haptoscope::eval {

class PartsEvaluation {
 public:
  // Reads the parts of `db_path` (which `objects` was loaded from); errors: no parts (build them with
  // `db build --parts`), unreadable or damaged parts.
  [[nodiscard]] static Result<std::shared_ptr<PartsEvaluation>> open(const std::string& db_path,
                                                                     const database::Database& objects,
                                                                     const parts::PartsParams& params);

  [[nodiscard]] MethodHooks hooks();
  [[nodiscard]] const parts::PartsParams& params() const { return params_; }
  [[nodiscard]] std::string params_hash() const;  // the storage key (parts::parts_params_hash)
  [[nodiscard]] std::string params_json() const;  // parts::parts_params_json
  [[nodiscard]] std::size_t part_count() const { return records_.size(); }

  // ADD-S (m, unbounded) of part (object, part_index) between two world poses (dense points every
  // 4th; distance field inside its box, the k-d tree outside). The part must exist.
  [[nodiscard]] double part_pose_error(const std::string& object, int part_index, const geometry::Pose& T_a,
                                       const geometry::Pose& T_b) const;
  // The true object's parts (index, T_object_part).
  [[nodiscard]] std::vector<TruePart> parts_of(const std::string& object) const;

 private:
  PartsEvaluation(const database::Database& objects, parts::PartsParams params, std::string part_set,
                  std::vector<database::PartRecord> records);
  Result<std::shared_ptr<const parts::PartDatabase>> part_database();
  Status add_part_metrics(const session::Session& session, const engine::Engine& eng,
                          RunRecord& record) const;

  const database::Database& objects_;
  parts::PartsParams params_;
  std::string part_set_;
  std::vector<database::PartRecord> records_;
  std::map<std::pair<std::string, int>, std::size_t> index_;  // (object, part index) -> records_
  std::vector<geometry::KdTree> trees_;                       // over each record's dense points
  std::mutex mutex_;                                          // guards the two below
  std::shared_ptr<const parts::PartDatabase> loaded_;
  std::string load_error_;
};

}  // namespace haptoscope::eval
