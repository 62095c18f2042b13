#pragma once
// Helpers for tests that build FPFH descriptors by hand.

#include "core/features/fpfh.hpp"

namespace haptoscope::features::testing {

// A descriptor with every bin set to `v`.
inline Fpfh constant_fpfh(float v) {
  Fpfh f;
  f.fill(v);
  return f;
}

}  // namespace haptoscope::features::testing
