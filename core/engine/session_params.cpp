#include "core/engine/session_params.hpp"

#include <string_view>

#include "core/recognition/step_offsets.hpp"

namespace haptoscope::engine {

double recorded_eef_sigma(const session::SessionMetadata& metadata) {
  // METHOD.md §10 / core/sim/scenario_presets.cpp (the recorder's table; the engine does not link the
  // simulator): tests/engine/test_session_params.cpp checks every preset against it.
  struct PresetEef {
    std::string_view preset;
    double eef_sigma;
  };
  static constexpr PresetEef kPresets[] = {
      {"ground", 0.002}, {"underwater", 0.010}, {"deep-sea", 0.010}, {"movable", 0.002}, {"corroded", 0.010},
  };
  for (const PresetEef& p : kPresets)
    if (p.preset == metadata.preset) return p.eef_sigma;
  return 0.0;
}

double min_recorded_eef_sigma() { return recognition::StepOffsetParams{}.sigma_point; }

recognition::RecognitionParams effective_params(const recognition::RecognitionParams& requested,
                                                recognition::Method method,
                                                const session::SessionMetadata& metadata) {
  recognition::RecognitionParams p = requested;
  if (p.sigma_eef < 0.0) {
    const double recorded = recorded_eef_sigma(metadata);
    p.sigma_eef =
        method == recognition::Method::bricpsf && recorded > min_recorded_eef_sigma() ? recorded : 0.0;
  }
  return p;
}

}  // namespace haptoscope::engine
