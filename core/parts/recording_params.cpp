#include "core/parts/recording_params.hpp"

namespace haptoscope::parts {

namespace {
constexpr const char* kEdgeMaxRise = "edge_max_rise";  // written by recording/edge_following_recorder.cpp
}

const char* to_string(EdgeMaxRiseSource source) {
  switch (source) {
    case EdgeMaxRiseSource::set:
      return "set";
    case EdgeMaxRiseSource::recording:
      return "recording";
    case EdgeMaxRiseSource::defaults:
      break;
  }
  return "default";
}

EdgeMaxRiseSource edge_max_rise_source(const PartsParams& params, const session::SessionMetadata& metadata) {
  if (params.regions.edge_max_rise_given) return EdgeMaxRiseSource::set;
  // The reader checks finiteness only; a negative threshold would drop every edge: not used.
  const std::optional<double> recorded = session::recording_param(metadata, kEdgeMaxRise);
  if (recorded && *recorded >= 0.0) return EdgeMaxRiseSource::recording;
  return EdgeMaxRiseSource::defaults;
}

PartsParams with_recording_params(PartsParams params, const session::SessionMetadata& metadata) {
  if (edge_max_rise_source(params, metadata) == EdgeMaxRiseSource::recording) {
    params.regions.edge_max_rise = *session::recording_param(metadata, kEdgeMaxRise);
  }
  return params;
}

}  // namespace haptoscope::parts
