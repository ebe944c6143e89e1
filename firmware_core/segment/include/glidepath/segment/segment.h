// Segment: what the planner stage hands the interpolator, all axes' cubics over the same ticks.
#pragma once

#include <stdint.h>

#include "glidepath/devices/setpoint.h"
#include "glidepath/segment/axis_cubic.h"

namespace glidepath {

// One stretch of the program: `ticks` ticks on `axis_count` axes, each axis its own exact cubic.
// A plain struct: the planner fills it, the interpolator's TryPush validates it.
template <int MaxAxes = kDefaultMaxAxes>
struct Segment {
  static_assert(MaxAxes >= 1 && MaxAxes <= 32, "MaxAxes must be 1..32");
  static constexpr int kMaxAxes = MaxAxes;

  uint32_t ticks = 0;       // 1..kMaxSegmentTicks, the same for every axis
  uint8_t axis_count = 0;   // axes[0 .. axis_count) are used
  bool last = false;        // the program's final segment: the interpolator finishes after it
  uint32_t tag = 0;         // free for the planner (move index, ...); reported while it runs
  AxisCubic axes[static_cast<unsigned>(MaxAxes)];

  // True when axis_count is 1..MaxAxes, ticks is 1..kMaxSegmentTicks and every used axis runs
  // exactly `ticks` ticks.
  constexpr bool IsWellFormed() const {
    if (axis_count < 1 || axis_count > MaxAxes) return false;
    if (ticks < 1 || ticks > kMaxSegmentTicks) return false;
    for (int i = 0; i < axis_count; ++i) {
      if (axes[i].ticks() != ticks) return false;
    }
    return true;
  }

  // True when no used axis needs its velocity feed-forward saturated.
  constexpr bool FeedForwardFits() const {
    for (int i = 0; i < axis_count; ++i) {
      if (!axes[i].feed_forward_fits()) return false;
    }
    return true;
  }
};

}  // namespace glidepath
