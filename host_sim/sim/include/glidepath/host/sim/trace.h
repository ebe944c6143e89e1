// Trace: one row per simulated tick, handed to every TraceSink (CSV writer, plot, tests).
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <array>

#include "glidepath/devices/setpoint.h"
#include "glidepath/host/sim/tick_source.h"

namespace glidepath::host {

// One axis at one tick, in counts and seconds. `actual_*` is the motor at the tick's instant,
// when the setpoint arrives (for a stepper: the steps counted, and their rate).
struct TraceAxis {
  int32_t setpoint = 0;
  double feed_forward = 0.0;          // counts/tick, the setpoint's velocity feed-forward
  double actual = 0.0;
  double actual_velocity = 0.0;       // counts/s
  double actual_acceleration = 0.0;   // counts/s^2
  double following_error = 0.0;       // setpoint - actual
  bool has_load = false;              // the axis has a resonance: a load on a spring on the motor
  double load = 0.0;                  // counts, the load's position at the same instant
};

struct TraceRow {
  uint64_t tick = 0;
  SourceState state = SourceState::kRunning;
  uint32_t move = 0;     // the move (or its dwell) the tick belongs to
  bool dwell = false;
  bool trigger = false;  // the camera-trigger output
  size_t axis_count = 0;
  std::array<TraceAxis, kDefaultMaxAxes> axes{};
};

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void Row(const TraceRow& row) = 0;
};

}  // namespace glidepath::host
