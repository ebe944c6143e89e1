// AxisCubic builders: exact integer differences from end conditions, and the proven overflow bound.
#include "glidepath/segment/axis_cubic.h"

#include "glidepath/base/wide.h"

namespace glidepath {
namespace {

Int128 Wide(int64_t v) { return Int128::FromInt64(v); }

Int128 Abs(Int128 v) { return v.is_negative() ? Negate(v) : v; }

Int128 Max(Int128 a, Int128 b) { return a < b ? b : a; }

// C(n,2) and C(n,3) for n <= kMaxSegmentTicks (at most 2^31 and 2^47).
int64_t Choose2(uint32_t n) { return static_cast<int64_t>(uint64_t{n} * (n - 1u) / 2u); }
int64_t Choose3(uint32_t n) {
  if (n < 3) return 0;
  return static_cast<int64_t>(uint64_t{n} * (n - 1u) / 2u * (n - 2u) / 3u);
}

// P0 + k*d1 + C(k,2)*d2 + C(k,3)*d3 in 128 bits (no term can overflow for k <= 2^16).
Int128 Evaluate(int64_t p0, int64_t d1, int64_t d2, int64_t d3, uint32_t k) {
  Int128 sum = Wide(p0);
  sum = Add(sum, MulS64(static_cast<int64_t>(k), d1));
  sum = Add(sum, MulS64(Choose2(k), d2));
  return Add(sum, MulS64(Choose3(k), d3));
}

// Largest magnitude of a real cubic over k in [0, N], bounded by its Bezier control points (the
// curve lies in their convex hull), times 18 to keep them integer. With t = k/N the polynomial
// is P0 + b1 t + b2 t^2 + b3 t^3, b1 = N(d1 - d2/2 + d3/3), b2 = N^2 (d2 - d3)/2, b3 = N^3 d3/6,
// and the control points are P0, P0 + b1/3, P0 + (2 b1 + b2)/3, P(N).
Int128 PositionBound18(int64_t p0, int64_t d1, int64_t d2, int64_t d3, uint32_t n) {
  const int64_t wide_n = static_cast<int64_t>(n);
  const Int128 p0_18 = MulS64(p0, 18);
  // 6 b1 = N (6 d1 - 3 d2 + 2 d3); 6 b2 = 3 N^2 (d2 - d3).
  const Int128 six_b1 =
      MulS128S64(Add(Add(MulS64(d1, 6), MulS64(d2, -3)), MulS64(d3, 2)), wide_n);
  const Int128 six_b2 = MulS128S64(Sub(Wide(d2), Wide(d3)), 3 * wide_n * wide_n);
  const Int128 c1 = Add(p0_18, six_b1);
  const Int128 c2 = Add(Add(p0_18, MulS128S64(six_b1, 2)), six_b2);
  const Int128 c3 = MulS128S64(Evaluate(p0, d1, d2, d3, n), 18);
  return Max(Max(Abs(p0_18), Abs(c1)), Max(Abs(c2), Abs(c3)));
}

// Largest magnitude of the step D1(j) = d1 + j d2 + C(j,2) d3 over j in [0, N], from its quadratic
// Bezier control points, times 4: 4 d1, 4 d1 + N (2 d2 - d3), 4 D1(N).
Int128 StepBound4(int64_t d1, int64_t d2, int64_t d3, uint32_t n) {
  const int64_t wide_n = static_cast<int64_t>(n);
  const Int128 c0 = MulS64(d1, 4);
  const Int128 c1 = Add(c0, MulS128S64(Sub(MulS64(d2, 2), Wide(d3)), wide_n));
  const Int128 end = Add(Add(Wide(d1), MulS64(wide_n, d2)), MulS64(Choose2(n), d3));
  const Int128 c2 = MulS128S64(end, 4);
  return Max(Abs(c0), Max(Abs(c1), Abs(c2)));
}

bool ValidTicks(uint32_t ticks) { return ticks >= 1 && ticks <= kMaxSegmentTicks; }

// Upper bounds in 64 bits for the common case, so that the exact 128-bit bounds above (some 2 000
// instructions per axis on a Cortex-M4) run only near the limits. Every value is below 2^63;
// kSaturated stands for "2^63 or more", and a product saturates whenever its factors' bit
// lengths reach 64 (x < 2^bits(x)), which is conservative but never wrong.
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
// from bounds on the exact ones with a = |d1|, b = |d2|, c = |d3|, P = |p0|:
//   StepBound4 <= 4a + 4Nb + (4 C(N,2) + N) c (each control point's terms, by magnitude),
//     and at most 4 kMaxFeedForwardStepRaw (< 4 kMaxStepRaw) here;
//   PositionBound18 <= 18P + 30Na + (6N + 3N^2 + 18 C(N,2)) b + (4N + 3N^2 + 18 C(N,3)) c (the
//     sum of the bounds on c1, c2 and 18 |P(N)|), below 2^63 here, and 18 kMaxPositionRaw > 2^67;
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

Result<AxisCubic> AxisCubic::FromDifferences(PositionQ32_32 p0, int64_t d1, int64_t d2, int64_t d3,
                                             uint32_t ticks) {
  if (!ValidTicks(ticks)) return Status::InvalidArgument();
  const int64_t p = p0.raw();
  bool feed_forward_fits = true;
  if (!SurelyFitsAndFeedsForward(p, d1, d2, d3, ticks)) {
    if (PositionBound18(p, d1, d2, d3, ticks) > MulS64(kMaxPositionRaw, 18)) {
      return Status::Overflow();
    }
    const Int128 step_bound4 = StepBound4(d1, d2, d3, ticks);
    if (step_bound4 >= MulS64(kMaxStepRaw, 4)) return Status::Overflow();
    // D2 is linear in k: its extremes are its ends, D2(0) = d2 and D2(N) = d2 + N d3.
    if (!Add(Wide(d2), MulS64(static_cast<int64_t>(ticks), d3)).FitsInt64()) {
      return Status::Overflow();
    }
    feed_forward_fits = !(step_bound4 > MulS64(kMaxFeedForwardStepRaw, 4));
  }
  AxisCubic cubic;
  cubic.p0_ = p;
  cubic.d1_ = d1;
  cubic.d2_ = d2;
  cubic.d3_ = d3;
  cubic.ticks_ = ticks;
  // P(N) fits int64 (the position bound), so the wrapping 64-bit sum is exact: it is the low
  // word of Evaluate's 128-bit one.
  const uint64_t n = ticks;
  cubic.end_ =
      static_cast<int64_t>(static_cast<uint64_t>(p) + n * static_cast<uint64_t>(d1) +
                           static_cast<uint64_t>(Choose2(ticks)) * static_cast<uint64_t>(d2) +
                           static_cast<uint64_t>(Choose3(ticks)) * static_cast<uint64_t>(d3));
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

  const Int128 six_c3 = MulS128S64(c3, 6);
  const Int128 d3 = DivRound(six_c3, n3);
  if (!d3.FitsInt64()) return Status::Overflow();

  // 2 N^3 (d2* + e3 (1 - N/2)) = 2 (2 c2 N + 6 c3) + (d3 N^3 - 6 c3)(2 - N).
  const Int128 ideal_d2_n3 = Add(MulS128S64(c2, 2 * n), six_c3);
  const Int128 e3_n3 = Sub(MulS64(d3.ToInt64Unchecked(), static_cast<int64_t>(n3)), six_c3);
  const Int128 d2_2n3 = Add(MulS128S64(ideal_d2_n3, 2), MulS128S64(e3_n3, 2 - n));
  const Int128 d2 = DivRound(d2_2n3, 2 * n3);
  if (!d2.FitsInt64()) return Status::Overflow();

  const Int128 displacement = Add(Add(c1, c2), c3);
  const Int128 rest = Sub(Sub(displacement, MulS64(d2.ToInt64Unchecked(), Choose2(ticks))),
                          MulS64(d3.ToInt64Unchecked(), Choose3(ticks)));
  const Int128 d1 = DivRound(rest, static_cast<uint64_t>(n));
  if (!d1.FitsInt64()) return Status::Overflow();

  return FromDifferences(PositionQ32_32::FromRaw(c0), d1.ToInt64Unchecked(), d2.ToInt64Unchecked(),
                         d3.ToInt64Unchecked(), ticks);
}

Result<AxisCubic> AxisCubic::FromHermite(PositionQ32_32 p0, VelocityQ32_32 v0, PositionQ32_32 p1,
                                         VelocityQ32_32 v1, uint32_t ticks) {
  if (!ValidTicks(ticks)) return Status::InvalidArgument();
  int64_t d[3];
  if (HermiteIn64Bits(p0.raw(), v0.raw(), p1.raw(), v1.raw(), ticks, d)) {
    return FromDifferences(p0, d[0], d[1], d[2], ticks);
  }
  // In t = k/N: c1 = v0 N, c2 = 3 (p1 - p0) - (2 v0 + v1) N, c3 = -2 (p1 - p0) + (v0 + v1) N.
  const int64_t n = static_cast<int64_t>(ticks);
  const Int128 delta = Sub(Wide(p1.raw()), Wide(p0.raw()));
  const Int128 v0_n = MulS64(v0.raw(), n);
  const Int128 v1_n = MulS64(v1.raw(), n);
  const Int128 c1 = v0_n;
  const Int128 c2 = Sub(MulS128S64(delta, 3), Add(MulS128S64(v0_n, 2), v1_n));
  const Int128 c3 = Add(MulS128S64(delta, -2), Add(v0_n, v1_n));
  return FromNormalized(p0.raw(), c1, c2, c3, ticks);
}

Result<AxisCubic> AxisCubic::FromPowerBasis(PositionQ32_32 c0, PositionQ32_32 c1,
                                            PositionQ32_32 c2, PositionQ32_32 c3, uint32_t ticks) {
  return FromNormalized(c0.raw(), Wide(c1.raw()), Wide(c2.raw()), Wide(c3.raw()), ticks);
}

Result<PositionQ32_32> AxisCubic::PositionAt(uint32_t k) const {
  if (k > ticks_) return Status::OutOfRange();
  const Int128 p = Evaluate(p0_, d1_, d2_, d3_, k);
  GLIDEPATH_ASSERT(p.FitsInt64());  // guaranteed by the bound checked at construction
  return PositionQ32_32::FromRaw(p.ToInt64Unchecked());
}

Result<int32_t> AxisCubic::SetpointAt(uint32_t k) const {
  const Result<PositionQ32_32> p = PositionAt(k);
  if (!p.ok()) return p.status();
  return static_cast<int32_t>(p->RoundToInteger());
}

}  // namespace glidepath
