// RealtimeClock: a TickClock that paces ticks on the host's monotonic clock and measures jitter.
#pragma once

#include <stdint.h>

#include <vector>

#include "glidepath/devices/tick_clock.h"

namespace glidepath::host {

// How late the ticks woke up against their deadlines, in nanoseconds.
struct JitterReport {
  uint64_t ticks = 0;      // ticks waited for
  uint64_t overruns = 0;   // ticks whose deadline had already passed when the loop asked for it
  int64_t min_ns = 0;
  int64_t median_ns = 0;
  int64_t p99_ns = 0;
  int64_t max_ns = 0;
};

// Deadlines are absolute (first call's instant + the tick's exact offset, see TickInstantNs) and
// slept to with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so that lateness never adds up.
// A loop that falls behind is not made to catch up by skipping: the tick runs at once and counts
// as an overrun. Only the waiting depends on the host clock; what the loop computes does not.
class RealtimeClock final : public TickClock {
 public:
  // `expected_ticks` only reserves room for the lateness samples, so that the loop does not
  // allocate while it runs.
  RealtimeClock(uint32_t tick_hz, uint64_t expected_ticks);

  // Returns: kOk; kInvalidArgument when `tick` is before the last tick waited for; kUnavailable
  // when the host clock fails.
  Status WaitForTick(uint64_t tick) override;

  JitterReport Report() const;

  // How late the last WaitForTick returned after its deadline, in ns (0 before the first).
  int64_t last_lateness_ns() const { return lateness_ns_.empty() ? 0 : lateness_ns_.back(); }

 private:
  uint32_t tick_hz_;
  bool started_ = false;
  uint64_t first_tick_ = 0;
  uint64_t last_tick_ = 0;
  int64_t epoch_ns_ = 0;
  uint64_t overruns_ = 0;
  std::vector<int64_t> lateness_ns_;
};

// Statistics of lateness samples (exposed for tests; the median and p99 are nearest-rank).
JitterReport SummarizeLateness(std::vector<int64_t> lateness_ns, uint64_t overruns);

}  // namespace glidepath::host
