#include "core/parts/parts_engine.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "core/parts/parts_run_key.hpp"
#include "core/parts/recording_params.hpp"
#include "core/parts/regions.hpp"
#include "core/sensor/edge_periphery.hpp"

namespace haptoscope::parts {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The names `out` refers to (objects of the object database, parts of the part database).
void label(PartsStepView& view, const database::Database& db, const PartDatabase& parts) {
  for (const ObjectHypothesis& h : view.out.objects)
    view.object_names.push_back(db.objects[static_cast<std::size_t>(h.object)].info.name);
  for (const RegionReport& r : view.out.regions)
    for (const PartMatch& m : r.matches) {
      if (view.part_labels.contains(m.part)) continue;
      const PartInfo& info = parts.info[static_cast<std::size_t>(m.part)];
      view.part_labels[m.part] = {info.name, db.objects[static_cast<std::size_t>(info.object)].info.name,
                                  info.part_index};
    }
}

// One PartsRecognizer step per engine step, fed with the step's Tactile-Image edges.
class PartsEngineRecognizer final : public recognition::Recognizer {
 public:
  PartsEngineRecognizer(PartsEngineRun& run, const session::Session& session, const database::Database& db,
                        std::shared_ptr<const PartDatabase> parts, const PartsParams& params,
                        std::uint64_t seed, bool geometry)
      : run_(run),
        db_(db),
        parts_(std::move(parts)),
        params_(params),
        recognizer_(*parts_, params_, seed),
        replay_(session, params.filter.contact_threshold, params.regions.edge_max_rise),
        geometry_(geometry) {}

  recognition::Method method() const override { return recognition::Method::parts; }

  recognition::StepOutput step(const recognition::StepInput& input,
                               const std::atomic<bool>* cancel) override {
    recognition::StepOutput result;
    result.step = input.step;
    auto view = std::make_shared<PartsStepView>();
    view->step = input.step;
    view->edges_ms = replay_.advance(input.step);
    const geometry::Cloud none;
    const geometry::Cloud& cloud = input.contact_cloud != nullptr ? *input.contact_cloud : none;
    // As parts::run_parts_session: the pads' normals and the Tactile-Image features of PC_cum's points.
    const PartsStepInput in{input.step,     &replay_.edges(),
                            &cloud,         params_.filter.use_free_space ? input.free_cloud : nullptr,
                            input.features, input.normals};
    view->out = recognizer_.step(in, cancel);
    if (cancel != nullptr && cancel->load()) {
      result.cancelled = true;
      return result;
    }
    label(*view, db_, *parts_);
    if (geometry_) {
      view->edges = replay_.edges().edges();
      view->regions = region_views(view->out, replay_.edges(), cloud, params_.regions);
      view->has_geometry = true;
    }
    for (std::size_t i = 0; i < view->out.objects.size(); ++i) {
      const ObjectHypothesis& h = view->out.objects[i];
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
    result.times.total_ms = view->edges_ms + view->out.times.total_ms;
    run_.computed(std::move(view));
    return result;
  }

 private:
  PartsEngineRun& run_;
  const database::Database& db_;
  std::shared_ptr<const PartDatabase> parts_;
  PartsParams params_;
  PartsRecognizer recognizer_;
  SessionEdgeReplay replay_;
  bool geometry_;
};

}  // namespace

SessionEdgeReplay::SessionEdgeReplay(const session::Session& session, double contact_threshold,
                                     double max_rise)
    : session_(session), max_rise_(max_rise) {
  detection_.contact_threshold = contact_threshold;
  model_.contact_threshold = contact_threshold;
}

double SessionEdgeReplay::advance(int step) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto k = static_cast<std::size_t>(step);
  if (step < 0 || k >= session_.steps.size()) return 0.0;
  const session::Step& s = session_.steps[k];
  mark_followed(s);
  if (s.valid)
    for (const sensor::TactileImage& image : s.images) {
      const session::SensorLayout* layout = nullptr;
      for (const auto& l : session_.sensors)
        if (l.id == image.sensor_id) layout = &l;
      if (layout == nullptr || !layout->used_for_contact) continue;
      edges_.add(sensor::edges_to_world(
                     sensor::detect_edges_without_peripheries(image, *layout, detection_, max_rise_), image,
                     *layout, model_),
                 s.index);
      last_sensor_ = image.T_world_sensor.translation();
    }
  return ms_since(t0);
}

// The follower flagged the end point it followed before it moved (edge_following.cpp).
void SessionEdgeReplay::mark_followed(const session::Step& step) {
  const int followed = followed_edge_of(step.action);
  if (followed < 0 || !last_sensor_) return;
  const mapping::CumulativeEdge* e = edges_.find(edges_.resolve(followed));
  if (e == nullptr) return;
  const int end = followed_end_point(*e, *last_sensor_);
  if (end >= 0) edges_.mark_explored(e->id, static_cast<std::size_t>(end));
}

PartsEngineRun::PartsEngineRun(const session::Session& session, const PartsParams& params,
                               std::string part_set, Loader loader, bool geometry, Publish publish)
    : session_(session),
      params_(with_recording_params(params, session.metadata)),  // the recorder's edge settings
      part_set_(std::move(part_set)),
      loader_(std::move(loader)),
      geometry_(geometry),
      publish_(std::move(publish)) {}

engine::Engine::RecognizerFactory PartsEngineRun::factory() {
  return [this](recognition::Method method, const database::Database& db,
                const recognition::RecognitionParams& p,
                std::uint64_t seed) -> std::unique_ptr<recognition::Recognizer> {
    if (method != recognition::Method::parts) return recognition::make_recognizer(method, db, p, seed);
    auto loaded =
        loader_ ? loader_(db) : Result<std::shared_ptr<const PartDatabase>>(Error{"no part database"});
    std::lock_guard lock(mutex_);
    if (!loaded || !*loaded) {
      error_ = loaded ? std::string("no part database") : loaded.error().message;
      return nullptr;
    }
    parts_ = *loaded;
    PartsParams params = params_;
    params.filter = p;  // what the engine validated and runs
    return std::make_unique<PartsEngineRecognizer>(*this, session_, db, parts_, params, seed, geometry_);
  };
}

std::string PartsEngineRun::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

std::shared_ptr<const PartDatabase> PartsEngineRun::part_database() const {
  std::lock_guard lock(mutex_);
  return parts_;
}

std::string PartsEngineRun::params_json() const { return parts_params_json(params_); }
std::string PartsEngineRun::params_hash() const { return parts_params_hash(params_, part_set_); }
std::string PartsEngineRun::revision() const { return kPartsResultsRevision; }

void PartsEngineRun::computed(std::shared_ptr<const PartsStepView> view) {
  if (publish_) publish_(view);
  pending_ = std::move(view);
}

std::shared_ptr<const engine::StepDetail> PartsEngineRun::take_detail(int step) {
  if (!pending_ || pending_->step != step) return nullptr;
  return std::move(pending_);
}

std::string PartsEngineRun::encode(const engine::StepDetail& detail) const {
  const auto* view = dynamic_cast<const PartsStepView*>(&detail);
  return view != nullptr ? parts_step_json(*view) : std::string();
}

Result<std::shared_ptr<const engine::StepDetail>> PartsEngineRun::decode(int step, const std::string& json,
                                                                         const database::Database& db) const {
  objects_ = &db;
  auto view = parse_parts_step(json, db);
  if (!view) return view.error();
  if (view->step != step)
    return Error{"detail.step: " + std::to_string(view->step) + " in the row of step " +
                 std::to_string(step)};
  return std::shared_ptr<const engine::StepDetail>(std::make_shared<const PartsStepView>(std::move(*view)));
}

std::shared_ptr<const engine::StepDetail> PartsEngineRun::restore(
    const engine::StepResult& result, std::shared_ptr<const engine::StepDetail> decoded) {
  auto stored = std::dynamic_pointer_cast<const PartsStepView>(decoded);
  if (!stored) return decoded;
  std::shared_ptr<const PartsStepView> view = stored;
  if (geometry_ && !restore_loaded_ && loader_ && objects_ != nullptr) {  // the panels draw the parts
    restore_loaded_ = true;
    auto loaded = loader_(*objects_);
    std::lock_guard lock(mutex_);
    if (loaded && *loaded)
      parts_ = *loaded;
    else
      error_ = loaded ? std::string("no part database") : loaded.error().message;
  }
  if (geometry_ && result.has_maps) {
    if (!replay_)
      replay_ = std::make_unique<SessionEdgeReplay>(session_, params_.filter.contact_threshold,
                                                    params_.regions.edge_max_rise);
    (void)replay_->advance(result.step);
    auto full = std::make_shared<PartsStepView>(*stored);
    full->edges = replay_->edges().edges();
    full->regions = region_views(full->out, replay_->edges(), result.cumulative_cloud, params_.regions);
    full->has_geometry = true;
    view = std::move(full);
  }
  if (publish_) publish_(view);
  return view;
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

std::vector<PartsRegionView> region_views(const PartsStepOutput& out, const mapping::CumulativeEdges& edges,
                                          const geometry::Cloud& cloud, const RegionParams& params) {
  std::vector<PartsRegionView> views;
  for (const RegionReport& r : out.regions) {
    if (r.status == RegionStatus::deleted) continue;
    const mapping::CumulativeEdge* e = edges.find(r.id);
    if (e == nullptr) continue;
    views.push_back({r.id, segment_region(e->points, cloud, params.region_distance)});
  }
  return views;
}

}  // namespace haptoscope::parts
