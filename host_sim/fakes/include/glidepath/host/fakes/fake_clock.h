// FakeClock: a TickClock in virtual time, so that a simulation runs as fast as the CPU allows.
#pragma once

#include <stdint.h>

#include "glidepath/devices/tick_clock.h"

namespace glidepath::host {

// WaitForTick returns at once and moves virtual time to the tick's instant. Ticks must not go
// backwards (a loop that asks for an earlier tick has a bug, and is told so by the status).
class FakeClock final : public TickClock {
 public:
  explicit FakeClock(uint32_t tick_hz);

  // Returns: kOk; kInvalidArgument when `tick` is before the current tick; kUnavailable from the
  // tick set with FailFrom on.
  Status WaitForTick(uint64_t tick) override;

  uint32_t tick_hz() const { return tick_hz_; }
  uint64_t current_tick() const { return current_tick_; }
  int64_t now_ns() const { return now_ns_; }

  // Test side: the clock breaks at `tick` (WaitForTick returns kUnavailable from then on).
  void FailFrom(uint64_t tick) { fail_from_ = tick; }

 private:
  uint32_t tick_hz_;
  uint64_t current_tick_ = 0;
  int64_t now_ns_ = 0;
  uint64_t fail_from_ = UINT64_MAX;
};

}  // namespace glidepath::host
