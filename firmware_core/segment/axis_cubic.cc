// AxisCubic builders: exact integer differences from end conditions, and the proven overflow bound.
#include "glidepath/segment/axis_cubic.h"

#include <stddef.h>

#include "glidepath/base/wide.h"

namespace glidepath {
namespace {

Int128 Abs(Int128 v) { return v.is_negative() ? Negate(v) : v; }

// C(n,2) and C(n,3) for n <= kMaxSegmentTicks (at most 2^31 and 2^47).
int64_t Choose2(uint32_t n) { return static_cast<int64_t>(uint64_t{n} * (n - 1u) / 2u); }
int64_t Choose3(uint32_t n) {
  if (n < 3) return 0;
  return static_cast<int64_t>(uint64_t{n} * (n - 1u) / 2u * (n - 2u) / 3u);
}

// The sum of row[i] * x[i] over i < count, exact: each caller keeps the true sum below 2^127
// (its bound is there). One loop and the one out-of-line 128-bit product for the whole file,
// whatever the row (an int64 attempt with checked products first took 0.3 KB more flash).
Int128 Dot(const int64_t* row, const int64_t* x, int count) {
  Int128 sum;
  for (int i = 0; i < count; ++i) {
    if (row[i] != 0) sum = Add(sum, MulS64(row[i], x[i]));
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
  // P(N) fits int64 when the 64-bit bounds admit the segment, so the wrapping 64-bit sum is
  // exact then: the low word of the 128-bit one.
  if (SurelyFitsAndFeedsForward(p0.raw(), d1, d2, d3, ticks)) {
    const uint64_t n = ticks;
    const uint64_t end = static_cast<uint64_t>(p0.raw()) + n * static_cast<uint64_t>(d1) +
                         static_cast<uint64_t>(Choose2(ticks)) * static_cast<uint64_t>(d2) +
                         static_cast<uint64_t>(Choose3(ticks)) * static_cast<uint64_t>(d3);
    return Admitted(p0.raw(), d1, d2, d3, ticks, static_cast<int64_t>(end), true);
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
    const Int128 value = Dot(rows[i], x, 4);
    if (i == 0) end = value;
    const Int128 magnitude = Abs(value);
    const Bound& bound = kBounds[kRowBounds[i]];
    if (magnitude > bound.refused) return Status::Overflow();
    if (magnitude > bound.feed_forward) feed_forward_fits = false;
  }
  const int64_t d2_end[4] = {0, 0, 1, n};
  if (!Dot(d2_end, x, 4).FitsInt64()) return Status::Overflow();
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
// As sums over x = (the caller's four inputs, d3, d2), each quotient of one exact Dot:
//   d3 = round(6 c3 / N^3);
//   2 N^3 (d2* + e3 (1 - N/2)) = 2 (2 c2 N + 6 c3) + (d3 N^3 - 6 c3)(2 - N)
//     = N (4 c2 + 6 c3 + (2 - N) N^2 d3), so d2 = round((4 c2 + 6 c3 + (2 - N) N^2 d3) / (2 N^2))
//     (the same rational, so the same rounding);
//   d1 = round((c1 + c2 + c3 - C(N,3) d3 - C(N,2) d2) / N).
// `rows` gives 6 c3, 4 c2 + 6 c3 and c1 + c2 + c3 over the inputs, each with a sum of coefficient
// magnitudes at most 12 N + 24 < 2^20; with |x| <= 2^63, (N - 2) N^2 < 2^48 and C(N,3) + C(N,2)
// < 2^48, every sum is below 2^20 2^63 + 2^48 2^63 < 2^112: Dot is exact.
Result<AxisCubic> AxisCubic::FromNormalized(int64_t c0, const int64_t (&inputs)[4],
                                            const int64_t (&rows)[3][4], uint32_t ticks) {
  if (!ValidTicks(ticks)) return Status::InvalidArgument();
  const int64_t n = static_cast<int64_t>(ticks), n2 = n * n;
  const int64_t extra[3][2] = {{0, 0}, {(2 - n) * n2, 0}, {-Choose3(ticks), -Choose2(ticks)}};
  const uint64_t den[3] = {static_cast<uint64_t>(n2 * n), static_cast<uint64_t>(2 * n2),
                           static_cast<uint64_t>(n)};
  int64_t x[7] = {inputs[0], inputs[1], inputs[2], inputs[3]};  // then d3, d2, d1
  for (int i = 0; i < 3; ++i) {
    const int64_t row[6] = {rows[i][0], rows[i][1],  rows[i][2],
                            rows[i][3], extra[i][0], extra[i][1]};
    if (!RoundedQuotient(Dot(row, x, 6), den[i], &x[4 + i])) return Status::Overflow();
  }
  return FromDifferences(PositionQ32_32::FromRaw(c0), x[6], x[5], x[4], ticks);
}

// Over (p1, p0, v0, v1), with c1 = v0 N, c2 = 3 (p1 - p0) - (2 v0 + v1) N and
// c3 = -2 (p1 - p0) + (v0 + v1) N: 6 c3, 4 c2 + 6 c3 = 2 N (v1 - v0), c1 + c2 + c3 = p1 - p0.
Result<AxisCubic> AxisCubic::FromHermite(PositionQ32_32 p0, VelocityQ32_32 v0, PositionQ32_32 p1,
                                         VelocityQ32_32 v1, uint32_t ticks) {
  const int64_t n = static_cast<int64_t>(ticks);  // n <= 2^32: 6 n fits (FromNormalized checks it)
  return FromNormalized(p0.raw(), {p1.raw(), p0.raw(), v0.raw(), v1.raw()},
                        {{-12, 12, 6 * n, 6 * n}, {0, 0, -2 * n, 2 * n}, {1, -1, 0, 0}}, ticks);
}

// Over (c1, c2, c3, 0).
Result<AxisCubic> AxisCubic::FromPowerBasis(PositionQ32_32 c0, PositionQ32_32 c1,
                                            PositionQ32_32 c2, PositionQ32_32 c3, uint32_t ticks) {
  return FromNormalized(c0.raw(), {c1.raw(), c2.raw(), c3.raw(), 0},
                        {{0, 0, 6, 0}, {0, 4, 6, 0}, {1, 1, 1, 0}}, ticks);
}

Result<PositionQ32_32> AxisCubic::PositionAt(uint32_t k) const {
  if (k > ticks_) return Status::OutOfRange();
  const int64_t row[4] = {1, k, Choose2(k), Choose3(k)};
  const int64_t x[4] = {p0_, d1_, d2_, d3_};
  const Int128 p = Dot(row, x, 4);
  GLIDEPATH_ASSERT(p.FitsInt64());  // guaranteed by the bound checked at construction
  return PositionQ32_32::FromRaw(p.ToInt64Unchecked());
}

Result<int32_t> AxisCubic::SetpointAt(uint32_t k) const {
  const Result<PositionQ32_32> p = PositionAt(k);
  if (!p.ok()) return p.status();
  return static_cast<int32_t>(p->RoundToInteger());
}

}  // namespace glidepath
