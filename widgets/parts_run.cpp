#include "widgets/parts_run.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "core/parts/regions.hpp"
#include "core/sensor/tactile_edges.hpp"

namespace haptoscope::widgets {

namespace {

// One parts::PartsRecognizer step per engine step, fed with the step's Tactile-Image edges.
class PartsEngineRecognizer final : public recognition::Recognizer {
 public:
  PartsEngineRecognizer(const session::Session& session, std::shared_ptr<const parts::PartDatabase> parts,
                        const parts::PartsParams& params, std::uint64_t seed, PartsRun::Publish publish)
      : session_(session),
        parts_(std::move(parts)),
        params_(params),
        recognizer_(*parts_, params_, seed),
        publish_(std::move(publish)) {
    detection_.contact_threshold = params_.filter.contact_threshold;
    model_.contact_threshold = detection_.contact_threshold;
  }

  recognition::Method method() const override { return recognition::Method::parts; }

  recognition::StepOutput step(const recognition::StepInput& input,
                               const std::atomic<bool>* cancel) override {
    recognition::StepOutput result;
    result.step = input.step;
    const auto k = static_cast<std::size_t>(input.step);
    if (k < session_.steps.size()) {
      const session::Step& step = session_.steps[k];
      mark_followed(step);
      if (step.valid) add_edges(step);
    }
    const geometry::Cloud none;
    const geometry::Cloud& cloud = input.contact_cloud != nullptr ? *input.contact_cloud : none;
    // As parts::run_parts_session: the pads' normals and the Tactile-Image features of PC_cum's points.
    const parts::PartsStepInput in{input.step,     &edges_,
                                   &cloud,         params_.filter.use_free_space ? input.free_cloud : nullptr,
                                   input.features, input.normals};
    auto view = std::make_shared<PartsStepView>();
    view->step = input.step;
    view->out = recognizer_.step(in, cancel);
    if (cancel != nullptr && cancel->load()) {
      result.cancelled = true;
      return result;
    }
    view->edges = edges_.edges();
    for (const parts::RegionReport& r : view->out.regions) {
      if (r.status == parts::RegionStatus::deleted) continue;
      const mapping::CumulativeEdge* e = edges_.find(r.id);
      if (e == nullptr) continue;
      view->regions.push_back(
          {r.id, parts::segment_region(e->points, cloud, params_.regions.region_distance)});
    }
    for (std::size_t i = 0; i < view->out.objects.size(); ++i) {
      const parts::ObjectHypothesis& h = view->out.objects[i];
      recognition::TrackedHypothesis t;
      t.hypothesis.id = static_cast<std::int64_t>(i);  // part-fitting hypotheses are per step (rank)
      t.hypothesis.object = h.object;
      t.hypothesis.T_world_object = h.T_world_object;
      t.hypothesis.evaluation.weight = h.weight;
      t.hypothesis.evaluation.wt_cont = h.weight;
      t.hypothesis.evaluation.wt_free = 1.0;
      t.hypothesis.evaluation.log_weight =
          h.weight > 0.0 ? std::log(h.weight) : -std::numeric_limits<double>::max();
      t.hypothesis.origin = recognition::HypothesisOrigin::part_fitting;
      t.hypothesis.origin_step = input.step;
      recognition::HypothesisStepRecord record;
      record.step = input.step;
      record.weight = h.weight;
      record.wt_cont = h.weight;
      record.wt_free = 1.0;
      record.log_weight = t.hypothesis.evaluation.log_weight;
      record.rank = static_cast<int>(i);
      t.history.push_back(record);
      result.ranked.push_back(std::move(t));
    }
    result.times.total_ms = view->out.times.total_ms;
    if (publish_) publish_(std::move(view));
    return result;
  }

 private:
  void add_edges(const session::Step& step) {
    for (const sensor::TactileImage& image : step.images) {
      const session::SensorLayout* layout = nullptr;
      for (const auto& l : session_.sensors)
        if (l.id == image.sensor_id) layout = &l;
      if (layout == nullptr || !layout->used_for_contact) continue;
      edges_.add(
          sensor::edges_to_world(sensor::detect_edges(image, *layout, detection_), image, *layout, model_),
          step.index);
      last_sensor_ = image.T_world_sensor.translation();
    }
  }

  // The follower flagged the end point it followed before it moved (edge_following.cpp).
  void mark_followed(const session::Step& step) {
    const int followed = followed_edge_of(step.action);
    if (followed < 0 || !last_sensor_) return;
    const mapping::CumulativeEdge* e = edges_.find(edges_.resolve(followed));
    if (e == nullptr) return;
    const int end = followed_end_point(*e, *last_sensor_);
    if (end >= 0) edges_.mark_explored(e->id, static_cast<std::size_t>(end));
  }

  const session::Session& session_;
  std::shared_ptr<const parts::PartDatabase> parts_;
  parts::PartsParams params_;
  parts::PartsRecognizer recognizer_;
  PartsRun::Publish publish_;
  mapping::CumulativeEdges edges_;
  sensor::EdgeDetectionParams detection_;
  sensor::SensorModelParams model_;
  std::optional<Eigen::Vector3d> last_sensor_;  // the last touching step's sensor position
};

}  // namespace

const parts::RegionReport* PartsStepView::report(int region_id) const {
  for (const auto& r : out.regions)
    if (r.id == region_id && r.status != parts::RegionStatus::deleted) return &r;
  return nullptr;
}

const PartsRegionView* PartsStepView::region(int region_id) const {
  for (const auto& r : regions)
    if (r.id == region_id) return &r;
  return nullptr;
}

int followed_end_point(const mapping::CumulativeEdge& edge, const Eigen::Vector3d& sensor_position) {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < edge.end_points.size(); ++k) {
    if (edge.end_points[k].explored) continue;
    const double d = (edge.end_points[k].position - sensor_position).norm();
    if (d < best_distance) {
      best_distance = d;
      best = static_cast<int>(k);
    }
  }
  return best;
}

int followed_edge_of(const std::string& action) {
  if (action.rfind("follow-edge", 0) != 0) return -1;
  const std::size_t at = action.find(";edge=");
  if (at == std::string::npos) return -1;
  int id = -1;
  try {
    id = std::stoi(action.substr(at + 6));
  } catch (...) {
    return -1;
  }
  return id >= 0 ? id : -1;
}

std::unique_ptr<recognition::Recognizer> PartsRun::make_recognizer(
    const session::Session& session, std::shared_ptr<const parts::PartDatabase> parts,
    const recognition::RecognitionParams& filter, std::uint64_t seed, Publish publish) {
  if (!parts) return nullptr;
  parts::PartsParams params;
  params.filter = filter;
  return std::make_unique<PartsEngineRecognizer>(session, std::move(parts), params, seed, std::move(publish));
}

engine::Engine::RecognizerFactory PartsRun::factory() {
  return [this](recognition::Method method, const database::Database& db,
                const recognition::RecognitionParams& params,
                std::uint64_t seed) -> std::unique_ptr<recognition::Recognizer> {
    if (method != recognition::Method::parts) return recognition::make_recognizer(method, db, params, seed);
    std::string path;
    const session::Session* session = nullptr;
    std::shared_ptr<const parts::PartDatabase> loaded;
    {
      std::lock_guard lock(mutex_);
      path = database_path_;
      session = session_;
      if (loaded_path_ == path && loaded_hash_ == db.info.content_hash) loaded = parts_;
    }
    if (session == nullptr) return nullptr;
    if (!loaded) {  // on the worker: loading builds every part's distance field
      auto part_db = parts::load_part_database(db, path);
      std::lock_guard lock(mutex_);
      if (!part_db) {
        error_ = part_db.error().message;
        return nullptr;
      }
      parts_ = std::make_shared<const parts::PartDatabase>(std::move(*part_db));
      loaded_path_ = path;
      loaded_hash_ = db.info.content_hash;
      loaded = parts_;
    }
    return make_recognizer(*session, loaded, params, seed, [this](std::shared_ptr<const PartsStepView> v) {
      std::lock_guard lock(mutex_);
      const auto k = static_cast<std::size_t>(v->step);
      if (views_.size() <= k) views_.resize(k + 1);
      views_[k] = std::move(v);
    });
  };
}

void PartsRun::prepare(const session::Session* session, const std::string& database_path) {
  std::lock_guard lock(mutex_);
  session_ = session;
  if (database_path != database_path_) {
    parts_.reset();
    loaded_path_.clear();
  }
  database_path_ = database_path;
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
