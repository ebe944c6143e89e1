// AxisCubic: one axis's cubic over integer tick index, held as exact int64 forward differences.
#pragma once

#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/base/result.h"

namespace glidepath {

// The longest segment, in ticks. It keeps C(N,3) * d3 and the overflow bounds inside 128 bits.
inline constexpr uint32_t kMaxSegmentTicks = 65536;

// Positions stay within +-(2^31 - 1) counts (raw Q32.32), so that the rounded setpoint always fits
// an int32 and rounding never overflows.
inline constexpr int64_t kMaxPositionRaw = int64_t{INT32_MAX} << 32;

// Steps (first differences) stay strictly below 2^62 raw in magnitude, so the sum of two steps
// (the interpolator's central velocity) fits int64. That is 2^30 counts per tick: no real axis
// comes near it.
inline constexpr int64_t kMaxStepRaw = int64_t{1} << 62;

// The largest step whose velocity feed-forward fits VelocityQ16_16 without saturating.
inline constexpr int64_t kMaxFeedForwardStepRaw = int64_t{INT32_MAX} << 16;

// The running state of forward differencing, all raw Q32.32 counts: position P(k), step
// D1 = P(k+1) - P(k), D2 = D1(k+1) - D1(k), and the constant D3.
struct ForwardDifferenceState {
  int64_t position = 0;
  int64_t d1 = 0;
  int64_t d2 = 0;
  int64_t d3 = 0;

  // Advances k by one: three additions, exact (no rounding, no overflow) over a validated segment.
  constexpr void Step() {
    position += d1;
    d1 += d2;
    d2 += d3;
  }
};

// The polynomial P(k) = P0 + k*d1 + C(k,2)*d2 + C(k,3)*d3 for k = 0..N, with P0 and the integer
// differences d1, d2, d3 in raw Q32.32 counts. Forward differencing and PositionAt() evaluate the
// same integer polynomial, so they agree bit for bit at every tick.
//
// Reachable ends: P(N) - P0 = N*d1 + C(N,2)*d2 + C(N,3)*d3 is a multiple of
// g = gcd(N, C(N,2), C(N,3)) (g = N for odd N prime to 6, 2^15 for N = 2^16), so an arbitrary
// Q32.32 end cannot always be hit. The builders land within N/2 raw units (at most 2^15 ulps,
// 7.6e-6 counts) of the requested end and report the exact end in end_position(); chain segments
// by starting each at the previous end_position() and the error never accumulates.
//
// Deviation from the ideal cubic (FromHermite, FromPowerBasis): d3 is quantized to one raw unit,
// and d2 is chosen to spread that error symmetrically (an error k(k-N)(k-N/2)*e3/6, |e3| <= 1/2),
// so for every k in [0, N]:
//   |P(k) - ideal(k)| <= N^3/249 + N^2/16 + N/2 raw units (2^-32 counts).
// N = 64: 3.1e-7 counts; 256: 1.7e-5; 1024: 1.0e-3; 4096: 0.065; 65536: 263 counts. The velocity
// error at either end is at most N^2/12 raw units per tick. Keep planner segments to a few
// hundred ticks; the long end of the range is exact as a polynomial, just far from the ideal.
class AxisCubic {
 public:
  // An empty cubic (ticks() == 0): not a valid segment axis.
  constexpr AxisCubic() = default;

  // The cubic Hermite (PVT) segment: position p0 and velocity v0 at k = 0, p1 and v1 at k = ticks.
  // Velocities are counts per tick.
  // Returns:
  //   kInvalidArgument: ticks is 0 or above kMaxSegmentTicks.
  //   kOverflow: a difference, a step of kMaxStepRaw or more, or a position beyond kMaxPositionRaw
  //     could occur somewhere in k = 0..ticks (a proven bound, slightly conservative).
  static Result<AxisCubic> FromHermite(PositionQ32_32 p0, VelocityQ32_32 v0, PositionQ32_32 p1,
                                       VelocityQ32_32 v1, uint32_t ticks);

  // The cubic c0 + c1*t + c2*t^2 + c3*t^3 in normalized time t = k / ticks, every coefficient a
  // displacement in counts. The end requested is c0 + c1 + c2 + c3.
  // Returns: as FromHermite.
  static Result<AxisCubic> FromPowerBasis(PositionQ32_32 c0, PositionQ32_32 c1, PositionQ32_32 c2,
                                          PositionQ32_32 c3, uint32_t ticks);

  // The integer polynomial itself: start p0 and forward differences d1, d2, d3 (raw Q32.32 counts
  // per tick, per tick^2, per tick^3). Exact; the builders above end here. Needs no division, so
  // it is cheap enough for an interrupt handler.
  // Returns: as FromHermite.
  static Result<AxisCubic> FromDifferences(PositionQ32_32 p0, int64_t d1, int64_t d2, int64_t d3,
                                           uint32_t ticks);

  constexpr uint32_t ticks() const { return ticks_; }
  constexpr PositionQ32_32 start_position() const { return PositionQ32_32::FromRaw(p0_); }
  // The exact position at k = ticks(), where forward differencing ends.
  constexpr PositionQ32_32 end_position() const { return PositionQ32_32::FromRaw(end_); }
  constexpr int64_t d1() const { return d1_; }
  constexpr int64_t d2() const { return d2_; }
  constexpr int64_t d3() const { return d3_; }
  // True when every step in the segment gives a velocity feed-forward that fits VelocityQ16_16,
  // so the interpolator may skip saturation.
  constexpr bool feed_forward_fits() const { return feed_forward_fits_; }

  // The state at k = 0, ready for ForwardDifferenceState::Step().
  constexpr ForwardDifferenceState StartState() const {
    return ForwardDifferenceState{p0_, d1_, d2_, d3_};
  }

  // Direct evaluation of the same polynomial at tick k, in 128-bit arithmetic.
  // Returns: kOutOfRange when k > ticks().
  Result<PositionQ32_32> PositionAt(uint32_t k) const;

  // PositionAt(k) rounded to whole counts (to nearest, ties away from zero).
  // Returns: kOutOfRange when k > ticks().
  Result<int32_t> SetpointAt(uint32_t k) const;

 private:
  // The cubic in normalized time from its start c0 and `rows`: 6 c3, 4 c2 + 6 c3 and
  // c1 + c2 + c3 as sums of coefficients times the four `inputs` (see the .cc).
  // Returns: as FromHermite.
  static Result<AxisCubic> FromNormalized(int64_t c0, const int64_t (&inputs)[4],
                                          const int64_t (&rows)[3][4], uint32_t ticks);
  // The cubic FromDifferences admitted, with its exact end and feed-forward flag.
  static AxisCubic Admitted(int64_t p0, int64_t d1, int64_t d2, int64_t d3, uint32_t ticks,
                            int64_t end, bool feed_forward_fits);

  int64_t p0_ = 0;
  int64_t d1_ = 0;
  int64_t d2_ = 0;
  int64_t d3_ = 0;
  int64_t end_ = 0;
  uint32_t ticks_ = 0;
  bool feed_forward_fits_ = true;
};

}  // namespace glidepath
