#include "core/parts/parts_session.hpp"

#include <chrono>

#include "core/engine/engine.hpp"
#include "core/engine/session_params.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/parts/recording_params.hpp"
#include "core/sensor/edge_periphery.hpp"
#include "core/sensor/tactile_edges.hpp"

namespace haptoscope::parts {

Status run_parts_session(const session::Session& session, const PartDatabase& parts, const PartsParams& given,
                         std::uint64_t seed, const std::function<void(const PartsSessionStep&)>& on_step,
                         const std::atomic<bool>* cancel) {
  bool any_contact_sensor = false;
  for (const auto& s : session.sensors) any_contact_sensor = any_contact_sensor || s.used_for_contact;
  if (!any_contact_sensor) return make_error("session", "sensors", "no sensor is used for contact");
  PartsParams params = with_recording_params(given, session.metadata);  // the recorder's edges
  // The filter runs with the engine's effective parameters (session-dependent defaults resolved,
  // engine/session_params.hpp): its random streams derive from their hash, so this run equals the
  // engine's (`run --method parts`, PartsEngineRun) step for step.
  params.filter = engine::effective_params(params.filter, recognition::Method::parts, session.metadata);
  const recognition::RecognitionParams& rp = params.filter;
  // Mapped as the engine maps a session for the whole-object methods.
  mapping::SessionMapper mapper(session.sensors, engine::mapping_params_for(rp));
  mapping::CumulativeEdges edges;
  sensor::EdgeDetectionParams detection;
  detection.contact_threshold = rp.contact_threshold;
  sensor::SensorModelParams model;
  model.contact_threshold = detection.contact_threshold;
  PartsRecognizer recognizer(parts, params, seed);
  for (const session::Step& step : session.steps) {
    if (cancel != nullptr && cancel->load()) break;
    const auto t0 = std::chrono::steady_clock::now();
    const mapping::StepMaps maps = mapper.add(step);
    if (step.valid)
      for (const sensor::TactileImage& image : step.images) {
        const session::SensorLayout* layout = nullptr;
        for (const auto& l : session.sensors)
          if (l.id == image.sensor_id) layout = &l;
        if (layout == nullptr || !layout->used_for_contact) continue;
        edges.add(sensor::edges_to_world(sensor::detect_edges_without_peripheries(
                                             image, *layout, detection, params.regions.edge_max_rise),
                                         image, *layout, model),
                  step.index);
      }
    PartsSessionStep out;
    out.step = step.index;
    out.valid = step.valid;
    out.contact_points = maps.cumulative_cloud.size();
    out.free_points = maps.free_space_cloud.size();
    out.edges = edges.edges().size();
    out.mapping_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const PartsStepInput in{step.index,
                            &edges,
                            &maps.cumulative_cloud,
                            rp.use_free_space ? &maps.free_space_cloud : nullptr,
                            &maps.cumulative_features,
                            &maps.cumulative_normals};
    out.out = recognizer.step(in, cancel);
    if (on_step) on_step(out);
  }
  return ok_status();
}

}  // namespace haptoscope::parts
