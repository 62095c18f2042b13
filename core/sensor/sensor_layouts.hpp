#pragma once
// Pad presets (METHOD.md §1): standard 12x6 at 5 mm pitch, hi-res 27x12 (~2.2 x 2.5 mm), foam 4 mm.

#include <string>

#include "core/sensor/sensor_types.hpp"

namespace haptoscope::sensor {

enum class PadKind { standard, hi_res };

// Parses "standard" | "hi-res"; false on anything else.
[[nodiscard]] bool parse_pad_kind(const std::string& text, PadKind& out);
[[nodiscard]] const char* to_string(PadKind kind);

// The non-monotonic compression -> signal curve of Fig. 3.4 (peak at 80 % compression, e_max = 1).
[[nodiscard]] SignalCurve default_signal_curve();

// Signal for a compression in [0, 1] by piecewise-linear interpolation of the curve.
[[nodiscard]] double signal_at(const SignalCurve& curve, double compression);

// A pad layout with unit gains, centred sensel grid (pad frame origin at the pad centre).
[[nodiscard]] SensorLayout make_pad_layout(PadKind kind, int id, const std::string& name);

}  // namespace haptoscope::sensor
