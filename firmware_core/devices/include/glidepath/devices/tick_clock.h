// TickClock: what paces the interpolator, in virtual time (the fake) or on a real clock.
#pragma once

#include <stdint.h>

#include "glidepath/base/status.h"

namespace glidepath {

// The core never reads a clock; the loop that calls tick() waits on one of these. Setpoints do
// not depend on when the wait returns, only on the tick index.
class TickClock {
 public:
  // Blocks until tick `tick` is due (a fake returns at once, advancing virtual time).
  // Returns: kOk; kUnavailable when the clock failed.
  virtual Status WaitForTick(uint64_t tick) = 0;

 protected:
  ~TickClock() = default;
};

}  // namespace glidepath
