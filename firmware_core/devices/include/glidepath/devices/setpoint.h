// Setpoint: what the interpolator hands to a drive for one axis at one tick.
#pragma once

#include <stdint.h>

#include "glidepath/base/fixed.h"

namespace glidepath {

// The compile-time default for the most axes one interpolator drives in the same tick.
inline constexpr int kDefaultMaxAxes = 8;

struct AxisSetpoint {
  int32_t position = 0;      // counts, rounded to nearest (ties away from zero)
  VelocityQ16_16 velocity;   // feed-forward, counts per tick
};

}  // namespace glidepath
