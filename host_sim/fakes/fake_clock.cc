// FakeClock: virtual time advanced by the loop's requests.
#include "glidepath/host/fakes/fake_clock.h"

#include "glidepath/base/assert.h"
#include "glidepath/host/fakes/tick_time.h"

namespace glidepath::host {

FakeClock::FakeClock(uint32_t tick_hz) : tick_hz_(tick_hz) { GLIDEPATH_ASSERT(tick_hz > 0); }

Status FakeClock::WaitForTick(uint64_t tick) {
  if (tick >= fail_from_) return Status::Unavailable();
  if (tick < current_tick_) return Status::InvalidArgument();
  current_tick_ = tick;
  now_ns_ = TickInstantNs(tick, tick_hz_);
  return Status::Ok();
}

}  // namespace glidepath::host
