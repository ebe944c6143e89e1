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

// Upper bounds in 64 bits for the common case, so that the exact 128-bit bounds (FromDifferences'
// rows, below) run only near the limits. Every value is below 2^63; kSaturated stands for "2^63
// or more", and a product saturates whenever its factors' bit lengths reach 64 (x < 2^bits(x)),
// which is conservative but never wrong.
constexpr uint64_t kSaturated = uint64_t{1} << 63;
constexpr uint64_t kFeedForwardStepBound4 = static_cast<uint64_t>(kMaxFeedForwardStepRaw) * 4u;

int BitLength(uint64_t v) { return v == 0 ? 0 : 64 - __builtin_clzll(v); }

uint64_t BoundMul(uint64_t a, uint64_t b) {
  return BitLength(a) + BitLength(b) <= 63 ? a * b : kSaturated;
}

uint64_t BoundAdd(uint64_t a, uint64_t b) {
  if (a >= kSaturated || b >= kSaturated) return kSaturated;
  const uint64_t sum = a + b;  // both below 2^63: no wrap
  return sum < kSaturated ? sum : kSaturated;
}

uint64_t Magnitude(int64_t v) {
  return v < 0 ? ~static_cast<uint64_t>(v) + 1u : static_cast<uint64_t>(v);
}

// True when the segment surely passes every check of FromDifferences and its feed-forward fits,
// from bounds on its rows with a = |d1|, b = |d2|, c = |d3|, P = |p0| (the rows' coefficients by
// magnitude, summed):
//   the step rows: 4a + 4Nb + (4 C(N,2) + N) c bounds 4 |D1(N)| and |4 d1 + N (2 d2 - d3)|, and
//     is at most 4 kMaxFeedForwardStepRaw (< 4 kMaxStepRaw) here; a <= that / 4, and |D1(N)| too;
//   the position rows: 18P + 30Na + (6N + 3N^2 + 18 C(N,2)) b + (4N + 3N^2 + 18 C(N,3)) c bounds
//     18 |P(N)| and both middle control points, below 2^63 here, and 18 kMaxPositionRaw > 2^67
//     (so P and |P(N)| are below kMaxPositionRaw too);
//   |d2 + N d3| <= b + Nc < 2^63.
// Otherwise (or when a bound saturates) the exact check decides, so the outcome is the same.
[[gnu::noinline]] bool SurelyFitsAndFeedsForward(int64_t p0, int64_t d1, int64_t d2, int64_t d3,
                                                 uint32_t n) {
  const uint64_t a = Magnitude(d1), b = Magnitude(d2), c = Magnitude(d3), p = Magnitude(p0);
  const uint64_t n64 = n, nn = n64 * n64;  // n <= 2^16: every coefficient below fits 64 bits
  const uint64_t choose2 = static_cast<uint64_t>(Choose2(n));
  const uint64_t choose3 = static_cast<uint64_t>(Choose3(n));
  const uint64_t step4 =
      BoundAdd(BoundAdd(BoundMul(4, a), BoundMul(4 * n64, b)), BoundMul(4 * choose2 + n64, c));
  if (step4 > kFeedForwardStepBound4) return false;
  const uint64_t position18 = BoundAdd(BoundAdd(BoundMul(18, p), BoundMul(30 * n64, a)),
                                       BoundAdd(BoundMul(6 * n64 + 3 * nn + 18 * choose2, b),
                                                BoundMul(4 * n64 + 3 * nn + 18 * choose3, c)));
  return position18 < kSaturated && BoundAdd(b, BoundMul(n64, c)) < kSaturated;
}

// num / den rounded as DivRound does (to nearest, ties away from zero), in 64 bits; den > 0.
[[gnu::noinline]] int64_t DivRound64(int64_t num, uint64_t den) {
  const uint64_t m = Magnitude(num);
  uint64_t q = m / den;
  const uint64_t r = m % den;
  if (r >= den - r) ++q;
  return num < 0 ? static_cast<int64_t>(~q + 1u) : static_cast<int64_t>(q);
}

// FromNormalized's d1, d2, d3 in 64 bits, when each value a division needs provably fits int64
// (then those values are the 128-bit path's, and so are the quotients). Sums and products wrap
// mod 2^64, which is exact for every value whose true magnitude is below 2^63. The bounds, with
// |e3 N^3| = |d3 N^3 - 6 c3| <= N^3 / 2 and |2 - N| <= N:
//   |6 c3| <= 12 |c3|;  |d2 * 2N^3| <= 4N |c2| + 12 |c3| + N^4;
//   |rest| <= |c1| + |c2| + |c3| + C(N,2) |d2| + C(N,3) |d3|.
// Returns false, writing nothing, when a bound reaches 2^63: the 128-bit path decides then.
bool NormalizedIn64Bits(int64_t a1, int64_t a2, int64_t a3, uint32_t ticks, int64_t d[3]) {
  const uint64_t n = ticks, n3 = n * n * n;  // n <= 2^16: n^3 <= 2^48
  const uint64_t m1 = Magnitude(a1), m2 = Magnitude(a2), m3 = Magnitude(a3);
  const uint64_t twelve_c3 = BoundMul(12, m3);
  if (BoundAdd(BoundAdd(BoundMul(4 * n, m2), twelve_c3), BoundMul(n3, n)) >= kSaturated)
    return false;
  const uint64_t six_c3 = 6u * static_cast<uint64_t>(a3);
  const int64_t d3 = DivRound64(static_cast<int64_t>(six_c3), n3);
  const uint64_t e3_n3 = static_cast<uint64_t>(d3) * n3 - six_c3;
  const uint64_t d2_2n3 = 2u * (2u * n * static_cast<uint64_t>(a2) + six_c3) + e3_n3 * (2u - n);
  const int64_t d2 = DivRound64(static_cast<int64_t>(d2_2n3), 2u * n3);
  const uint64_t choose2 = static_cast<uint64_t>(Choose2(ticks));
  const uint64_t choose3 = static_cast<uint64_t>(Choose3(ticks));
  const uint64_t rest_bound =
      BoundAdd(BoundAdd(BoundAdd(m1, m2), m3),
               BoundAdd(BoundMul(choose2, Magnitude(d2)), BoundMul(choose3, Magnitude(d3))));
  if (rest_bound >= kSaturated) return false;
  const uint64_t rest = static_cast<uint64_t>(a1) + static_cast<uint64_t>(a2) +
                        static_cast<uint64_t>(a3) - static_cast<uint64_t>(d2) * choose2 -
                        static_cast<uint64_t>(d3) * choose3;
  d[0] = DivRound64(static_cast<int64_t>(rest), n);
  d[1] = d2;
  d[2] = d3;
  return true;
}

// FromHermite's coefficients (there) in 64 bits, when the bound 3 (|p0| + |p1|) +
// (2 |v0| + |v1|) N on |c2|, which bounds |c1| and |c3| too, stays below 2^63; then
// NormalizedIn64Bits.
// Returns false, writing nothing, otherwise (the 128-bit path decides).
bool HermiteIn64Bits(int64_t p0, int64_t v0, int64_t p1, int64_t v1, uint32_t ticks, int64_t d[3]) {
  const uint64_t bound =
      BoundAdd(BoundMul(3, BoundAdd(Magnitude(p0), Magnitude(p1))),
               BoundMul(BoundAdd(BoundMul(2, Magnitude(v0)), Magnitude(v1)), ticks));
  if (bound >= kSaturated) return false;
  const uint64_t n = ticks, u0 = static_cast<uint64_t>(v0), u1 = static_cast<uint64_t>(v1);
  const uint64_t delta = static_cast<uint64_t>(p1) - static_cast<uint64_t>(p0);
  const uint64_t c1 = u0 * n, c2 = 3u * delta - (2u * u0 + u1) * n, c3 = (u0 + u1) * n - 2u * delta;
  return NormalizedIn64Bits(static_cast<int64_t>(c1), static_cast<int64_t>(c2),
                            static_cast<int64_t>(c3), ticks, d);
}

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
  if (SurelyFitsAndFeedsForward(p0.raw(), d1, d2, d3, ticks)) {
    // P(N) fits int64, so the wrapping 64-bit sum is exact: the low word of the 128-bit one.
    const uint64_t n = ticks;
    return Admitted(
        p0.raw(), d1, d2, d3, ticks,
        static_cast<int64_t>(static_cast<uint64_t>(p0.raw()) + n * static_cast<uint64_t>(d1) +
                             static_cast<uint64_t>(Choose2(ticks)) * static_cast<uint64_t>(d2) +
                             static_cast<uint64_t>(Choose3(ticks)) * static_cast<uint64_t>(d3)),
        true);
  }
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
  return Admitted(x[0], d1, d2, d3, ticks, end.ToInt64Unchecked(), feed_forward_fits);
}

AxisCubic AxisCubic::Admitted(int64_t p0, int64_t d1, int64_t d2, int64_t d3, uint32_t ticks,
                              int64_t end, bool feed_forward_fits) {
  AxisCubic cubic;
  cubic.p0_ = p0;
  cubic.d1_ = d1;
  cubic.d2_ = d2;
  cubic.d3_ = d3;
  cubic.ticks_ = ticks;
  cubic.end_ = end;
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
  int64_t d[3];
  if (HermiteIn64Bits(p0.raw(), v0.raw(), p1.raw(), v1.raw(), ticks, d)) {
    return FromDifferences(p0, d[0], d[1], d[2], ticks);
  }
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
