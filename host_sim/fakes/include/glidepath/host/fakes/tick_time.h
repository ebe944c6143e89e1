// Tick instants in integer nanoseconds: the one conversion from tick index to time, drift-free.
#pragma once

#include <stdint.h>

namespace glidepath::host {

// The instant of tick `tick` at `tick_hz`, in nanoseconds after tick 0, exact to the nanosecond
// (split into whole seconds and the remainder so that nothing overflows for any real run).
constexpr int64_t TickInstantNs(uint64_t tick, uint32_t tick_hz) {
  const uint64_t seconds = tick / tick_hz;
  const uint64_t rest = tick % tick_hz;
  return static_cast<int64_t>(seconds * 1000000000ull + rest * 1000000000ull / tick_hz);
}

}  // namespace glidepath::host
