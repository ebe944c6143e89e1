// AxisCubic builders: exact integer differences from end conditions, and the proven overflow bound.
#include "glidepath/segment/axis_cubic.h"

#include <stddef.h>

#include "glidepath/base/wide.h"

namespace glidepath {
namespace {

Int128 Wide(int64_t v) { return Int128::FromInt64(v); }

Int128 Abs(Int128 v) { return v.is_negative() ? Negate(v) : v; }

// C(n,2) and C(n,3) for n <= kMaxSegmentTicks (at most 2^31 and 2^47).
int64_t Choose2(uint32_t n) { return static_cast<int64_t>(uint64_t{n} * (n - 1u) / 2u); }
int64_t Choose3(uint32_t n) {
  if (n < 3) return 0;
  return static_cast<int64_t>(uint64_t{n} * (n - 1u) / 2u * (n - 2u) / 3u);
}

// *sum += a * k, exact: every product and sum of this file fits 128 bits.
void MulAdd(Int128* sum, const Int128& a, int64_t k) {
  *sum = Add(*sum, k == 1 ? a : MulS128S64(a, k));
}

// The sum of coeff[i] * x[i], exact. Every quantity below is such a sum over x = (P0, d1, d2, d3)
// with coefficients of at most 18 C(N,3) < 2^52 for N <= kMaxSegmentTicks, so each product is
// below 2^115 and the sum of four fits 128 bits. One loop over rows of coefficients for every
// bound keeps FromDifferences small: it was each formula written out in 128-bit steps, 1.7 KB on
// the Cortex-M4.
// Through MulAdd, this file's one 128-bit product (MulS64 inlined into this loop was 0.2 KB more).
Int128 Dot(const int64_t (&coeff)[4], const int64_t (&x)[4]) {
  Int128 sum;
  for (int i = 0; i < 4; ++i) {
    if (coeff[i] != 0) MulAdd(&sum, Wide(x[i]), coeff[i]);
  }
  return sum;
}

// The limits of FromDifferences' rows, for |Dot(row, x)|: a value above `refused` makes the cubic
// overflow; one above `feed_forward` (a step's) makes its feed-forward saturate.
struct Bound {
  Int128 refused;
  Int128 feed_forward;
};
enum BoundKind { kPosition, kPosition18, kStep, kStep4 };
constexpr Int128 kUnbounded{INT64_MAX, UINT64_MAX};
constexpr Bound kBounds[] = {
    {Int128::FromInt64(kMaxPositionRaw), kUnbounded},
    {MulS64(kMaxPositionRaw, 18), kUnbounded},
    {Int128::FromInt64(kMaxStepRaw - 1), Int128::FromInt64(kMaxFeedForwardStepRaw)},
    {Sub(MulS64(kMaxStepRaw, 4), Int128::FromInt64(1)), MulS64(kMaxFeedForwardStepRaw, 4)}};
// The bound of each of FromDifferences' rows.
constexpr BoundKind kRowBounds[] = {kPosition, kPosition18, kPosition18, kStep, kStep4};

// *quotient = num / den rounded by the project's rule; false when that leaves int64.
bool RoundedQuotient(Int128 num, uint64_t den, int64_t* quotient) {
  const Int128 q = DivRound(num, den);
  *quotient = q.ToInt64Unchecked();
  return q.FitsInt64();
}

bool ValidTicks(uint32_t ticks) { return ticks >= 1 && ticks <= kMaxSegmentTicks; }

}  // namespace

// The bounds, exact in 128 bits over x = (P0, d1, d2, d3):
//   position: the largest magnitude of the real cubic over k in [0, N] is at most that of its
//     Bezier control points (the curve lies in their convex hull). With t = k/N the polynomial is
//     P0 + b1 t + b2 t^2 + b3 t^3, b1 = N(d1 - d2/2 + d3/3), b2 = N^2 (d2 - d3)/2, b3 = N^3 d3/6,
//     and the control points are P0, P0 + b1/3, P0 + (2 b1 + b2)/3 and P(N) (the middle two
//     times 18 to keep them integer);
//   step: D1(j) = d1 + j d2 + C(j,2) d3 over j in [0, N], from its quadratic Bezier control
//     points d1, d1 + N (2 d2 - d3)/4 (times 4) and D1(N);
//   D2 is linear in k: its extremes are its ends, D2(0) = d2 and D2(N) = d2 + N d3.
Result<AxisCubic> AxisCubic::FromDifferences(PositionQ32_32 p0, int64_t d1, int64_t d2, int64_t d3,
                                             uint32_t ticks) {
  if (!ValidTicks(ticks)) return Status::InvalidArgument();
  const int64_t x[4] = {p0.raw(), d1, d2, d3};
  const int64_t n = static_cast<int64_t>(ticks);
  const int64_t n2 = n * n;
  const int64_t choose2 = Choose2(ticks);
  // P0 and d1, the first control points of the position and of the step, are int64 already:
  // compared as such, they need no 128-bit row.
  const int64_t p = x[0];
  if (p > kMaxPositionRaw || p < -kMaxPositionRaw || d1 >= kMaxStepRaw || d1 <= -kMaxStepRaw) {
    return Status::Overflow();
  }
  bool feed_forward_fits = d1 <= kMaxFeedForwardStepRaw && d1 >= -kMaxFeedForwardStepRaw;
  const int64_t rows[][4] = {{1, n, choose2, Choose3(ticks)},  // P(N) first: the end, kept
                             {18, 6 * n, -3 * n, 2 * n},
                             {18, 12 * n, 3 * n2 - 6 * n, 4 * n - 3 * n2},
                             {0, 1, n, choose2},
                             {0, 4, 2 * n, -n}};
  static_assert(sizeof(rows) / sizeof(rows[0]) == sizeof(kRowBounds) / sizeof(kRowBounds[0]),
                "a bound for every row");
  Int128 end;
  for (size_t i = 0; i < sizeof(kRowBounds) / sizeof(kRowBounds[0]); ++i) {
    const Int128 value = Dot(rows[i], x);
    if (i == 0) end = value;
    const Int128 magnitude = Abs(value);
    const Bound& bound = kBounds[kRowBounds[i]];
    if (magnitude > bound.refused) return Status::Overflow();
    if (magnitude > bound.feed_forward) feed_forward_fits = false;
  }
  if (!Dot({0, 0, 1, n}, x).FitsInt64()) return Status::Overflow();
  AxisCubic cubic;
  cubic.p0_ = x[0];
  cubic.d1_ = d1;
  cubic.d2_ = d2;
  cubic.d3_ = d3;
  cubic.ticks_ = ticks;
  cubic.end_ = end.ToInt64Unchecked();
  cubic.feed_forward_fits_ = feed_forward_fits;
  return cubic;
}

// The shared builder. The ideal cubic c0 + c1 t + c2 t^2 + c3 t^3 (t = k/N) has the real forward
// differences d3* = 6 c3/N^3, d2* = (2 c2 N + 6 c3)/N^3, d1* = (c1 N^2 + c2 N + c3)/N^3. We pick
// integers in turn:
//   d3 = round(d3*), with error e3 = d3 - d3*;
//   d2 = round(d2* + e3 (1 - N/2)): the d3 error then shows as k(k-N)(k-N/2) e3/6, the error
//        polynomial with roots at both ends and the smallest peak;
//   d1 = round((end - C(N,2) d2 - C(N,3) d3) / N): lands within N/2 of the requested end.
Result<AxisCubic> AxisCubic::FromNormalized(int64_t c0, Int128 c1, Int128 c2, Int128 c3,
                                            uint32_t ticks) {
  if (!ValidTicks(ticks)) return Status::InvalidArgument();
  const int64_t n = static_cast<int64_t>(ticks);
  const uint64_t n3 = uint64_t{ticks} * ticks * ticks;

  Int128 six_c3;
  MulAdd(&six_c3, c3, 6);
  int64_t d3 = 0;
  if (!RoundedQuotient(six_c3, n3, &d3)) return Status::Overflow();

  // 2 N^3 (d2* + e3 (1 - N/2)) = 2 (2 c2 N + 6 c3) + (d3 N^3 - 6 c3)(2 - N).
  Int128 ideal_d2_n3 = six_c3;
  MulAdd(&ideal_d2_n3, c2, 2 * n);
  Int128 e3_n3 = Negate(six_c3);
  MulAdd(&e3_n3, Wide(d3), static_cast<int64_t>(n3));
  Int128 d2_2n3;
  MulAdd(&d2_2n3, ideal_d2_n3, 2);
  MulAdd(&d2_2n3, e3_n3, 2 - n);
  int64_t d2 = 0;
  if (!RoundedQuotient(d2_2n3, 2 * n3, &d2)) return Status::Overflow();

  // The displacement c1 + c2 + c3 less what d2 and d3 cover.
  Int128 rest = c1;
  MulAdd(&rest, c2, 1);
  MulAdd(&rest, c3, 1);
  MulAdd(&rest, Wide(d2), -Choose2(ticks));
  MulAdd(&rest, Wide(d3), -Choose3(ticks));
  int64_t d1 = 0;
  if (!RoundedQuotient(rest, static_cast<uint64_t>(n), &d1)) return Status::Overflow();

  return FromDifferences(PositionQ32_32::FromRaw(c0), d1, d2, d3, ticks);
}

Result<AxisCubic> AxisCubic::FromHermite(PositionQ32_32 p0, VelocityQ32_32 v0, PositionQ32_32 p1,
                                         VelocityQ32_32 v1, uint32_t ticks) {
  if (!ValidTicks(ticks)) return Status::InvalidArgument();
  const int64_t n = static_cast<int64_t>(ticks);
  // In t = k/N: c1 = v0 N, c2 = 3 (p1 - p0) - (2 v0 + v1) N, c3 = -2 (p1 - p0) + (v0 + v1) N.
  const int64_t ends[4] = {p1.raw(), p0.raw(), v0.raw(), v1.raw()};
  const Int128 c1 = Dot({0, 0, n, 0}, ends);
  const Int128 c2 = Dot({3, -3, -2 * n, -n}, ends);
  const Int128 c3 = Dot({-2, 2, n, n}, ends);
  return FromNormalized(p0.raw(), c1, c2, c3, ticks);
}

Result<AxisCubic> AxisCubic::FromPowerBasis(PositionQ32_32 c0, PositionQ32_32 c1,
                                            PositionQ32_32 c2, PositionQ32_32 c3, uint32_t ticks) {
  return FromNormalized(c0.raw(), Wide(c1.raw()), Wide(c2.raw()), Wide(c3.raw()), ticks);
}

Result<PositionQ32_32> AxisCubic::PositionAt(uint32_t k) const {
  if (k > ticks_) return Status::OutOfRange();
  const Int128 p = Dot({1, k, Choose2(k), Choose3(k)}, {p0_, d1_, d2_, d3_});
  GLIDEPATH_ASSERT(p.FitsInt64());  // guaranteed by the bound checked at construction
  return PositionQ32_32::FromRaw(p.ToInt64Unchecked());
}

Result<int32_t> AxisCubic::SetpointAt(uint32_t k) const {
  const Result<PositionQ32_32> p = PositionAt(k);
  if (!p.ok()) return p.status();
  return static_cast<int32_t>(p->RoundToInteger());
}

}  // namespace glidepath
