// Helpers for interpolator tests: resetting, random values, random segments chained to the last.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <random>

#include <gtest/gtest.h>

#include "glidepath/interpolator/interpolator.h"

namespace glidepath::testing {

template <typename Interp>
void ResetAt(Interp& interp, std::initializer_list<int64_t> raw) {
  PositionQ32_32 start[32];
  size_t n = 0;
  for (int64_t r : raw) start[n++] = PositionQ32_32::FromRaw(r);
  ASSERT_TRUE(interp.Reset(Span<const PositionQ32_32>(start, n)).ok());
}

// Uniform in [-limit, limit]; the offset is taken in unsigned arithmetic, so that a limit near
// INT64_MAX does not overflow.
inline int64_t RandomRaw(std::mt19937_64& rng, int64_t limit) {
  const uint64_t span = 2 * static_cast<uint64_t>(limit) + 1;
  return static_cast<int64_t>(rng() % span - static_cast<uint64_t>(limit));
}

// A segment of n ticks on every axis, starting where the producer's last segment ends and moving
// to a random nearby point with random end velocities; `fast` gives steps beyond the
// feed-forward format (over 32,768 counts per tick).
template <typename Interp>
typename Interp::SegmentType RandomChainedSegment(Interp& interp, std::mt19937_64& rng, uint32_t n,
                                                  bool fast) {
  typename Interp::SegmentType s;
  s.ticks = n;
  s.axis_count = static_cast<uint8_t>(interp.axis_count());
  const int64_t speed = fast ? (int64_t{50000} << 32) : (int64_t{200} << 32);  // counts per tick
  for (int a = 0; a < interp.axis_count(); ++a) {
    const PositionQ32_32 p0 = interp.producer_end(a);
    for (;;) {
      const int64_t v0 = RandomRaw(rng, speed), v1 = RandomRaw(rng, speed);
      const int64_t reach = static_cast<int64_t>(n) * (speed >> 1);
      const int64_t p1 = p0.raw() + RandomRaw(rng, reach);
      const Result<AxisCubic> c = AxisCubic::FromHermite(p0, VelocityQ32_32::FromRaw(v0),
                                                         PositionQ32_32::FromRaw(p1),
                                                         VelocityQ32_32::FromRaw(v1), n);
      if (c.ok()) {
        s.axes[a] = *c;
        break;
      }
    }
  }
  return s;
}

}  // namespace glidepath::testing
