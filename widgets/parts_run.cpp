#include "widgets/parts_run.hpp"

#include "core/parts/parts_run_key.hpp"

namespace haptoscope::widgets {

Result<std::shared_ptr<const parts::PartDatabase>> PartsRun::load(const database::Database& db) {
  std::string path;
  {
    std::lock_guard lock(mutex_);
    path = database_path_;
    if (parts_ && loaded_path_ == path && loaded_hash_ == db.info.content_hash) return parts_;
  }
  auto part_db = parts::load_part_database(db, path);  // on the worker: seconds for many parts
  std::lock_guard lock(mutex_);
  if (!part_db) {
    error_ = part_db.error().message;
    return part_db.error();
  }
  parts_ = std::make_shared<const parts::PartDatabase>(std::move(*part_db));
  loaded_path_ = path;
  loaded_hash_ = db.info.content_hash;
  return parts_;
}

engine::Engine::RecognizerFactory PartsRun::factory() {
  return [this](recognition::Method method, const database::Database& db,
                const recognition::RecognitionParams& params,
                std::uint64_t seed) -> std::unique_ptr<recognition::Recognizer> {
    if (method != recognition::Method::parts) return recognition::make_recognizer(method, db, params, seed);
    std::shared_ptr<parts::PartsEngineRun> run;
    {
      std::lock_guard lock(mutex_);
      run = run_;
    }
    if (!run) return nullptr;
    auto recognizer = run->factory()(method, db, params, seed);
    if (!recognizer) {
      std::lock_guard lock(mutex_);
      if (error_.empty()) error_ = run->error();
    }
    return recognizer;
  };
}

std::shared_ptr<engine::MethodExtension> PartsRun::prepare(const session::Session* session,
                                                           const std::string& database_path,
                                                           const recognition::RecognitionParams& filter) {
  clear();
  auto part_set = parts::part_set_identity(database_path);
  std::lock_guard lock(mutex_);
  if (database_path != database_path_) {
    parts_.reset();
    loaded_path_.clear();
  }
  database_path_ = database_path;
  if (session == nullptr || !part_set) {
    error_ = part_set ? std::string("no session") : part_set.error().message;
    return nullptr;
  }
  parts::PartsParams params;
  params.filter = filter;
  run_ = std::make_shared<parts::PartsEngineRun>(
      *session, params, *part_set, [this](const database::Database& db) { return load(db); },
      /*geometry=*/true,
      [this](std::shared_ptr<const PartsStepView> v) {
        std::lock_guard publish_lock(mutex_);
        const auto k = static_cast<std::size_t>(v->step);
        if (views_.size() <= k) views_.resize(k + 1);
        views_[k] = std::move(v);
      });
  return run_;
}

void PartsRun::clear() {
  std::lock_guard lock(mutex_);
  run_.reset();
  views_.clear();
  error_.clear();
}

std::shared_ptr<const PartsStepView> PartsRun::at(int step) const {
  std::lock_guard lock(mutex_);
  if (step < 0 || static_cast<std::size_t>(step) >= views_.size()) return nullptr;
  return views_[static_cast<std::size_t>(step)];
}

std::shared_ptr<const parts::PartDatabase> PartsRun::part_database() const {
  std::lock_guard lock(mutex_);
  return parts_;
}

std::string PartsRun::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace haptoscope::widgets
