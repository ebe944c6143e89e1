// RealtimeClock: absolute deadlines on CLOCK_MONOTONIC and the lateness of every wake-up.
#include "glidepath/host/fakes/realtime_clock.h"

#include <errno.h>
#include <time.h>

#include <algorithm>

#include "glidepath/base/assert.h"
#include "glidepath/host/fakes/tick_time.h"

namespace glidepath::host {

namespace {

bool MonotonicNowNs(int64_t* out) {
  timespec now{};
  if (clock_gettime(CLOCK_MONOTONIC, &now) != 0) return false;
  *out = static_cast<int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
  return true;
}

timespec ToTimespec(int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / 1000000000);
  t.tv_nsec = static_cast<long>(ns % 1000000000);
  return t;
}

// Nearest-rank percentile of sorted samples: the smallest sample with at least p of them at or below.
int64_t NearestRank(const std::vector<int64_t>& sorted, double p) {
  const double rank = p * static_cast<double>(sorted.size());
  size_t index = static_cast<size_t>(rank);
  if (static_cast<double>(index) < rank) ++index;  // ceil
  if (index == 0) index = 1;
  return sorted[std::min(index, sorted.size()) - 1];
}

}  // namespace

RealtimeClock::RealtimeClock(uint32_t tick_hz, uint64_t expected_ticks) : tick_hz_(tick_hz) {
  GLIDEPATH_ASSERT(tick_hz > 0);
  lateness_ns_.reserve(static_cast<size_t>(expected_ticks));
}

Status RealtimeClock::WaitForTick(uint64_t tick) {
  int64_t now = 0;
  if (!MonotonicNowNs(&now)) return Status::Unavailable();
  if (!started_) {
    started_ = true;
    first_tick_ = tick;
    last_tick_ = tick;
    epoch_ns_ = now;
  }
  if (tick < last_tick_) return Status::InvalidArgument();
  last_tick_ = tick;
  const int64_t deadline = epoch_ns_ + TickInstantNs(tick - first_tick_, tick_hz_);
  if (now > deadline) {
    ++overruns_;
  } else {
    const timespec until = ToTimespec(deadline);
    int rc = 0;
    while ((rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr)) == EINTR) {
    }
    if (rc != 0) return Status::Unavailable();
    if (!MonotonicNowNs(&now)) return Status::Unavailable();
  }
  lateness_ns_.push_back(now - deadline);
  return Status::Ok();
}

JitterReport RealtimeClock::Report() const { return SummarizeLateness(lateness_ns_, overruns_); }

JitterReport SummarizeLateness(std::vector<int64_t> lateness_ns, uint64_t overruns) {
  JitterReport report;
  report.ticks = lateness_ns.size();
  report.overruns = overruns;
  if (lateness_ns.empty()) return report;
  std::sort(lateness_ns.begin(), lateness_ns.end());
  report.min_ns = lateness_ns.front();
  report.max_ns = lateness_ns.back();
  report.median_ns = NearestRank(lateness_ns, 0.5);
  report.p99_ns = NearestRank(lateness_ns, 0.99);
  return report;
}

}  // namespace glidepath::host
