// RunState: what the interpolator is doing, reported by every Tick(), apart from any error.
#pragma once

#include <stdint.h>

namespace glidepath {

enum class RunState : uint8_t {
  kIdle,      // no segment run yet since Reset(): holding the start position, zero velocity
  kMoving,    // running queued segments
  kUnderrun,  // the queue ran dry before the program's last segment: holding, zero velocity
  kFinished,  // the last segment has ended (this tick or before): holding its end
  kStopping,  // a controlled stop is bringing the axes to rest
  kStopped,   // at rest after a stop or a hold; runs again once the producer acknowledges
};

constexpr const char* RunStateName(RunState state) {
  switch (state) {
    case RunState::kIdle: return "idle";
    case RunState::kMoving: return "moving";
    case RunState::kUnderrun: return "underrun";
    case RunState::kFinished: return "finished";
    case RunState::kStopping: return "stopping";
    case RunState::kStopped: return "stopped";
  }
  return "unknown";
}

}  // namespace glidepath
