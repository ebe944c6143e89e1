// Scripted setpoint streams for driver tests: any stream, and a smooth multi-axis move.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "glidepath/base/status.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/devices/setpoint_sink.h"

namespace glidepath::drivers::testing {

// One entry per tick, one AxisSetpoint per axis. The tests take any such stream: a scripted one
// now, the interpolator's once the plan stage is there.
using SetpointStream = std::vector<std::vector<AxisSetpoint>>;

// Every axis moves from start[i] to target[i] in `move_ticks` ticks (a cosine blend, so speed
// rises and falls smoothly), then holds for `hold_ticks`.
SetpointStream SmoothMove(const std::vector<int32_t>& start, const std::vector<int32_t>& target,
                          uint64_t move_ticks, uint64_t hold_ticks);

struct StreamOutcome {
  Status status;
  uint64_t ticks_accepted = 0;  // ticks whose Write returned kOk
};

// Writes tick after tick until the stream ends or a Write fails.
StreamOutcome Play(SetpointSink& sink, const SetpointStream& stream);

// What a drive that gets every Nth tick receives: the positions of the ticks t % n == 0 among
// the first `ticks`, then the last of them if it was held back (Finish sends it).
std::vector<int32_t> Decimated(const SetpointStream& stream, size_t axis, uint32_t n, uint64_t ticks,
                               bool finished);

}  // namespace glidepath::drivers::testing
