#pragma once
// Sensel measurement noise of a scenario preset (METHOD.md §10).

namespace haptoscope::sim {

// Position noise Q = diag(sigma_x, sigma_y, sigma_z) of a sensel measurement: x/y shift where the
// sensel samples the surface (in the pad plane), z perturbs the measured contact height (and so the
// compression). "20 %" in METHOD.md §10 is Q = diag(1, 1, 0.8) mm (0.8 mm = 20 % of the 4 mm foam).
struct SenselNoise {
  double sigma_x = 0.0, sigma_y = 0.0, sigma_z = 0.0;  // m
  double gain_spread = 0.0;   // relative std-dev of per-sensel calibration gains (drawn once per session)
  double signal_sigma = 0.0;  // additive signal noise floor, as a fraction of e_max (before the gain)
};

}  // namespace haptoscope::sim
