// segment/AxisCubic: bit-exact forward differencing, exact ends, the deviation bound, overflow refusal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "glidepath/segment/axis_cubic.h"
#include "glidepath/segment/segment.h"
#include "random_cubics.h"

namespace glidepath {
namespace {

using testing::Build;
using testing::HermiteInputs;
using testing::NativePositionAt;
using testing::RandomHermite;
using testing::RandomMagnitude;
using testing::RandomTicks;

__int128 Abs(__int128 v) { return v < 0 ? -v : v; }

// Runs forward differencing over the whole segment, checking every tick against direct evaluation
// of the same polynomial, and every `sample`-th tick (plus both ends) against PositionAt().
void ExpectBitExact(const AxisCubic& c, uint32_t sample, std::mt19937_64& rng) {
  ForwardDifferenceState s = c.StartState();
  const uint32_t n = c.ticks();
  const uint32_t offset = static_cast<uint32_t>(rng() % sample);
  for (uint32_t k = 0;; ++k) {
    ASSERT_EQ(static_cast<__int128>(s.position), NativePositionAt(c, k)) << "k=" << k << " n=" << n;
    if (k % sample == offset || k == 0 || k == n) {
      ASSERT_EQ(s.position, c.PositionAt(k)->raw()) << "k=" << k;
    }
    if (k == n) break;
    s.Step();
  }
  ASSERT_EQ(s.position, c.end_position().raw());
}

// 100,000 admitted segments over lengths 1..65,536: every tick of forward differencing equals
// direct evaluation bit for bit, and the last tick is end_position(), within N/2 of the request.
TEST(AxisCubic, ForwardDifferencingIsBitExactOver100kRandomSegments) {
  std::mt19937_64 rng(31001);
  int admitted = 0, refused = 0;
  uint64_t ticks_checked = 0;
  while (admitted < 100000) {
    // Most segments are planner-sized; one in a hundred is long (4,096..65,536 ticks).
    const uint32_t n = (admitted % 100 == 99) ? RandomTicks(rng, 4096, 65536) : RandomTicks(rng, 1, 4096);
    const HermiteInputs in = RandomHermite(rng, n);
    const Result<AxisCubic> c = Build(in);
    if (!c.ok()) {
      ASSERT_EQ(c.status(), Status::Overflow());
      ++refused;
      continue;
    }
    ++admitted;
    ASSERT_NO_FATAL_FAILURE(ExpectBitExact(*c, 61, rng));
    ticks_checked += n;
    const __int128 miss = static_cast<__int128>(c->end_position().raw()) - in.p1.raw();
    ASSERT_LE(Abs(miss), n / 2) << "n=" << n;
  }
  EXPECT_GT(refused, 1000);  // the generator reaches past the admitted range too
  EXPECT_GT(ticks_checked, uint64_t{40000000});
}

TEST(AxisCubic, ExtremeLengthsAreBitExact) {
  std::mt19937_64 rng(31002);
  for (uint32_t n : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 65535u, 65536u}) {
    int admitted = 0;
    while (admitted < 20) {
      const Result<AxisCubic> c = Build(RandomHermite(rng, n));
      if (!c.ok()) continue;
      ++admitted;
      ASSERT_NO_FATAL_FAILURE(ExpectBitExact(*c, 7, rng));
    }
  }
}

// The error polynomial E(k) = realized - ideal, times N^3, exactly: E = e3 C(k,3) + e2 C(k,2) + e1 k
// with e_i N^3 integers (the ideal cubic's Newton differences have denominator N^3).
__int128 MaxDeviationTimesN3(const AxisCubic& c, const HermiteInputs& in) {
  const __int128 n = in.ticks, n3 = n * n * n;
  const __int128 delta = static_cast<__int128>(in.p1.raw()) - in.p0.raw();
  const __int128 c1 = static_cast<__int128>(in.v0.raw()) * n;
  const __int128 c2 = 3 * delta - (2 * static_cast<__int128>(in.v0.raw()) + in.v1.raw()) * n;
  const __int128 c3 = -2 * delta + (static_cast<__int128>(in.v0.raw()) + in.v1.raw()) * n;
  const __int128 e3 = static_cast<__int128>(c.d3()) * n3 - 6 * c3;
  const __int128 e2 = static_cast<__int128>(c.d2()) * n3 - (2 * c2 * n + 6 * c3);
  const __int128 e1 = static_cast<__int128>(c.d1()) * n3 - (c1 * n * n + c2 * n + c3);
  __int128 worst = 0;
  for (__int128 k = 0; k <= n; ++k) {
    const __int128 e = e3 * (k * (k - 1) * (k - 2) / 6) + e2 * (k * (k - 1) / 2) + e1 * k;
    if (Abs(e) > worst) worst = Abs(e);
  }
  return worst;
}

// The documented bound: |P(k) - ideal(k)| <= N^3/249 + N^2/16 + N/2 raw units.
TEST(AxisCubic, DeviationFromIdealHermiteWithinDocumentedBound) {
  std::mt19937_64 rng(31003);
  int admitted = 0;
  double worst_ratio = 0;
  while (admitted < 3000) {
    const uint32_t n = admitted < 2950 ? RandomTicks(rng, 1, 1024) : RandomTicks(rng, 1024, 65536);
    const HermiteInputs in = RandomHermite(rng, n);
    const Result<AxisCubic> c = Build(in);
    if (!c.ok()) continue;
    ++admitted;
    const __int128 nn = n;
    // Bound times N^3, rounded up: N^6/249 + N^5/16 + N^4/2.
    const __int128 bound = (nn * nn * nn * nn * nn * nn + 248) / 249 + (nn * nn * nn * nn * nn + 15) / 16 +
                           (nn * nn * nn * nn + 1) / 2;
    const __int128 worst = MaxDeviationTimesN3(*c, in);
    ASSERT_LE(worst, bound) << "n=" << n;
    worst_ratio = std::fmax(worst_ratio, static_cast<double>(worst) / static_cast<double>(bound));
  }
  EXPECT_GT(worst_ratio, 0.3);  // the bound is not vacuous
}

TEST(AxisCubic, RepresentableMotionsAreReproducedExactly) {
  // Constant velocity: d1 = v, no higher differences, the end exact.
  const auto p0 = PositionQ32_32::FromRaw(-(int64_t{12345} << 32));
  const auto v = VelocityQ32_32::FromRaw(0x1234567);
  const auto line = AxisCubic::FromHermite(p0, v, PositionQ32_32::FromRaw(p0.raw() + 1000 * v.raw()), v, 1000);
  ASSERT_TRUE(line.ok());
  EXPECT_EQ(line->d1(), v.raw());
  EXPECT_EQ(line->d2(), 0);
  EXPECT_EQ(line->d3(), 0);
  EXPECT_EQ(line->end_position().raw(), p0.raw() + 1000 * v.raw());
  // Constant acceleration a (even) from rest: P(k) = P0 + a k^2 / 2, so d1 = a/2, d2 = a.
  const int64_t a = 0x2468;
  const uint32_t n = 777;
  const auto parabola = AxisCubic::FromHermite(p0, VelocityQ32_32::FromRaw(0),
                                               PositionQ32_32::FromRaw(p0.raw() + a * n * n / 2),
                                               VelocityQ32_32::FromRaw(a * n), n);
  ASSERT_TRUE(parabola.ok());
  EXPECT_EQ(parabola->d1(), a / 2);
  EXPECT_EQ(parabola->d2(), a);
  EXPECT_EQ(parabola->d3(), 0);
  EXPECT_EQ(parabola->end_position().raw(), p0.raw() + a * n * n / 2);
  // A one-tick segment lands anywhere exactly.
  const auto hop = AxisCubic::FromHermite(p0, v, PositionQ32_32::FromRaw(p0.raw() + 7), v, 1);
  ASSERT_TRUE(hop.ok());
  EXPECT_EQ(hop->end_position().raw(), p0.raw() + 7);
}

TEST(AxisCubic, PowerBasisMatchesHermite) {
  std::mt19937_64 rng(31004);
  int compared = 0;
  while (compared < 2000) {
    const uint32_t n = RandomTicks(rng, 1, 4096);
    const HermiteInputs in = RandomHermite(rng, n);
    const __int128 delta = static_cast<__int128>(in.p1.raw()) - in.p0.raw();
    const __int128 c1 = static_cast<__int128>(in.v0.raw()) * n;
    const __int128 c2 = 3 * delta - (2 * static_cast<__int128>(in.v0.raw()) + in.v1.raw()) * n;
    const __int128 c3 = -2 * delta + (static_cast<__int128>(in.v0.raw()) + in.v1.raw()) * n;
    auto fits = [](__int128 x) { return x >= INT64_MIN && x <= INT64_MAX; };
    if (!fits(c1) || !fits(c2) || !fits(c3)) continue;
    const Result<AxisCubic> h = Build(in);
    const Result<AxisCubic> p = AxisCubic::FromPowerBasis(
        in.p0, PositionQ32_32::FromRaw(static_cast<int64_t>(c1)),
        PositionQ32_32::FromRaw(static_cast<int64_t>(c2)), PositionQ32_32::FromRaw(static_cast<int64_t>(c3)), n);
    ASSERT_EQ(h.ok(), p.ok());
    if (!h.ok()) continue;
    ++compared;
    ASSERT_EQ(h->d1(), p->d1());
    ASSERT_EQ(h->d2(), p->d2());
    ASSERT_EQ(h->d3(), p->d3());
    ASSERT_EQ(h->end_position(), p->end_position());
  }
}

TEST(AxisCubic, RefusesBadLengths) {
  const auto zero = PositionQ32_32::FromRaw(0);
  const auto still = VelocityQ32_32::FromRaw(0);
  EXPECT_EQ(AxisCubic::FromHermite(zero, still, zero, still, 0).status(), Status::InvalidArgument());
  EXPECT_EQ(AxisCubic::FromHermite(zero, still, zero, still, kMaxSegmentTicks + 1).status(),
            Status::InvalidArgument());
  EXPECT_TRUE(AxisCubic::FromHermite(zero, still, zero, still, kMaxSegmentTicks).ok());
  EXPECT_EQ(AxisCubic::FromDifferences(zero, 0, 0, 0, 0).status(), Status::InvalidArgument());
  EXPECT_EQ(AxisCubic::FromPowerBasis(zero, zero, zero, zero, 70000).status(), Status::InvalidArgument());
  EXPECT_EQ(AxisCubic().ticks(), 0u);
}

TEST(AxisCubic, RefusesWhatCouldOverflow) {
  const auto still = VelocityQ32_32::FromRaw(0);
  const auto top = PositionQ32_32::FromRaw(kMaxPositionRaw);
  // Resting exactly at the edge of the range is fine; one raw unit beyond is not.
  EXPECT_TRUE(AxisCubic::FromHermite(top, still, top, still, 1000).ok());
  const auto beyond = PositionQ32_32::FromRaw(kMaxPositionRaw + 1);
  EXPECT_EQ(AxisCubic::FromHermite(beyond, still, beyond, still, 10).status(), Status::Overflow());
  EXPECT_EQ(AxisCubic::FromHermite(PositionQ32_32::FromRaw(INT64_MIN), still, top, still, 10).status(),
            Status::Overflow());
  // Near the edge, overshooting outward is refused, swinging inward is admitted.
  const auto near_top = PositionQ32_32::FromRaw(kMaxPositionRaw - (int64_t{1000} << 32));
  const auto fast = VelocityQ32_32::FromRaw(int64_t{100} << 32);
  EXPECT_EQ(AxisCubic::FromHermite(near_top, fast, near_top, VelocityQ32_32::FromRaw(-fast.raw()), 100).status(),
            Status::Overflow());
  EXPECT_TRUE(AxisCubic::FromHermite(near_top, VelocityQ32_32::FromRaw(-fast.raw()), near_top, fast, 100).ok());
  // Velocities whose differences cannot fit int64 at all.
  EXPECT_EQ(AxisCubic::FromHermite(PositionQ32_32::FromRaw(0), VelocityQ32_32::FromRaw(INT64_MAX),
                                   PositionQ32_32::FromRaw(0), VelocityQ32_32::FromRaw(INT64_MIN), 1)
                .status(),
            Status::Overflow());
  // Steps above kMaxStepRaw, and a second difference that leaves int64 by the segment's end.
  const auto low = PositionQ32_32::FromRaw(-kMaxStepRaw);
  EXPECT_TRUE(AxisCubic::FromDifferences(low, kMaxStepRaw - 1, 0, 0, 1).ok());
  EXPECT_EQ(AxisCubic::FromDifferences(low, kMaxStepRaw, 0, 0, 1).status(), Status::Overflow());
  const auto origin = PositionQ32_32::FromRaw(0);
  EXPECT_TRUE(AxisCubic::FromDifferences(origin, 0, kMaxStepRaw - 1, kMaxStepRaw, 1).ok());
  EXPECT_EQ(AxisCubic::FromDifferences(origin, 0, kMaxStepRaw - 1, kMaxStepRaw + 1, 1).status(),
            Status::Overflow());
}

// The bound is conservative but not wasteful: every refused segment whose differences fit int64
// really comes within a factor of 8 of a limit somewhere along the ideal curve.
TEST(AxisCubic, RefusalsAreNearARealLimit) {
  std::mt19937_64 rng(31005);
  int refused = 0;
  while (refused < 2000) {
    const uint32_t n = RandomTicks(rng, 1, 512);
    const HermiteInputs in = RandomHermite(rng, n);
    if (Build(in).ok()) continue;
    ++refused;
    const long double p0 = in.p0.raw(), p1 = in.p1.raw(), v0 = in.v0.raw(), v1 = in.v1.raw();
    long double worst_position = 0, worst_step = 0, previous = p0;
    for (uint32_t k = 0; k <= n + 1; ++k) {
      const long double t = static_cast<long double>(k) / n;
      const long double h00 = 2 * t * t * t - 3 * t * t + 1, h10 = t * t * t - 2 * t * t + t;
      const long double h01 = -2 * t * t * t + 3 * t * t, h11 = t * t * t - t * t;
      const long double p = h00 * p0 + h10 * n * v0 + h01 * p1 + h11 * n * v1;
      if (k <= n) worst_position = std::fmax(worst_position, std::fabs(p));
      if (k > 0) worst_step = std::fmax(worst_step, std::fabs(p - previous));
      previous = p;
    }
    const bool near = worst_position * 8 >= kMaxPositionRaw || worst_step * 8 >= kMaxStepRaw;
    ASSERT_TRUE(near) << "n=" << n << " position " << static_cast<double>(worst_position)
                      << " step " << static_cast<double>(worst_step);
  }
}

// The documented construction and its exact checks, in native 128-bit arithmetic: the reference
// for AxisCubic's 64-bit fast paths, which must give the same integers, flag and status.
struct ReferenceCubic {
  Status status = Status::Ok();
  int64_t d1 = 0, d2 = 0, d3 = 0, end = 0;
  bool feed_forward_fits = true;
};

__int128 RoundDiv(__int128 num, __int128 den) {
  const __int128 m = Abs(num);
  __int128 q = m / den;
  if (2 * (m % den) >= den) ++q;
  return num < 0 ? -q : q;
}

bool Fits64(__int128 v) { return v >= INT64_MIN && v <= INT64_MAX; }

ReferenceCubic ReferenceDifferences(int64_t p0, int64_t d1, int64_t d2, int64_t d3,
                                    uint32_t ticks) {
  const __int128 n = ticks, c2n = n * (n - 1) / 2, c3n = n * (n - 1) * (n - 2) / 6;
  const __int128 end = p0 + n * d1 + c2n * d2 + c3n * d3;
  const __int128 six_b1 = n * (6 * static_cast<__int128>(d1) - 3 * static_cast<__int128>(d2) +
                               2 * static_cast<__int128>(d3));
  const __int128 six_b2 = 3 * n * n * (static_cast<__int128>(d2) - d3);
  const __int128 p18 = 18 * static_cast<__int128>(p0);
  const __int128 position18 =
      std::max({Abs(p18), Abs(p18 + six_b1), Abs(p18 + 2 * six_b1 + six_b2), Abs(18 * end)});
  const __int128 step_end = d1 + n * d2 + c2n * d3;
  const __int128 step4 =
      std::max({Abs(4 * static_cast<__int128>(d1)),
                Abs(4 * static_cast<__int128>(d1) + n * (2 * static_cast<__int128>(d2) - d3)),
                Abs(4 * step_end)});
  ReferenceCubic out;
  if (position18 > 18 * static_cast<__int128>(kMaxPositionRaw) ||
      step4 >= 4 * static_cast<__int128>(kMaxStepRaw) || !Fits64(d2 + n * d3)) {
    out.status = Status::Overflow();
    return out;
  }
  out.d1 = d1, out.d2 = d2, out.d3 = d3, out.end = static_cast<int64_t>(end);
  out.feed_forward_fits = step4 <= 4 * static_cast<__int128>(kMaxFeedForwardStepRaw);
  return out;
}

// The documented construction from the normalized coefficients, as written (2 N^3 d2 and all).
ReferenceCubic ReferenceNormalized(int64_t c0, __int128 c1, __int128 c2, __int128 c3,
                                   uint32_t ticks) {
  const __int128 n = ticks, n3 = n * n * n;
  ReferenceCubic overflow;
  overflow.status = Status::Overflow();
  const __int128 d3 = RoundDiv(6 * c3, n3);
  if (!Fits64(d3)) return overflow;
  const __int128 d2 = RoundDiv(2 * (2 * c2 * n + 6 * c3) + (d3 * n3 - 6 * c3) * (2 - n), 2 * n3);
  if (!Fits64(d2)) return overflow;
  const __int128 d1 =
      RoundDiv(c1 + c2 + c3 - d2 * (n * (n - 1) / 2) - d3 * (n * (n - 1) * (n - 2) / 6), n);
  if (!Fits64(d1)) return overflow;
  return ReferenceDifferences(c0, static_cast<int64_t>(d1), static_cast<int64_t>(d2),
                              static_cast<int64_t>(d3), ticks);
}

ReferenceCubic ReferenceHermite(int64_t p0, int64_t v0, int64_t p1, int64_t v1, uint32_t ticks) {
  const __int128 n = ticks, delta = static_cast<__int128>(p1) - p0;
  const __int128 c1 = v0 * n, c2 = 3 * delta - (2 * static_cast<__int128>(v0) + v1) * n;
  const __int128 c3 = -2 * delta + (static_cast<__int128>(v0) + v1) * n;
  return ReferenceNormalized(p0, c1, c2, c3, ticks);
}

void ExpectAsReference(const Result<AxisCubic>& got, const ReferenceCubic& want) {
  ASSERT_EQ(got.status(), want.status);
  if (!got.ok()) return;
  EXPECT_EQ(got->d1(), want.d1);
  EXPECT_EQ(got->d2(), want.d2);
  EXPECT_EQ(got->d3(), want.d3);
  EXPECT_EQ(got->end_position().raw(), want.end);
  EXPECT_EQ(got->feed_forward_fits(), want.feed_forward_fits);
}

// The 64-bit fast paths (the int64 attempt of every exact sum, the quotients of magnitudes below
// 2^64, the 64-bit bounds of FromDifferences) and the rearranged quotients (d2 over 2 N^2, not
// 2 N^3) give what the construction as documented gives, for inputs of every size: 200,000
// Hermite segments, 200,000 power-basis cubics and 200,000 difference sets, lengths 1 .. 65,536.
TEST(AxisCubic, FastPathsAgreeWithTheExactConstruction) {
  std::mt19937_64 rng(17004);
  int admitted = 0;
  for (int i = 0; i < 200000; ++i) {
    const uint32_t n = RandomTicks(rng, 1, kMaxSegmentTicks);
    const int64_t p0 = RandomMagnitude(rng, 63), p1 = RandomMagnitude(rng, 63);
    const int64_t v0 = RandomMagnitude(rng, 63), v1 = RandomMagnitude(rng, 63);
    const ReferenceCubic want = ReferenceHermite(p0, v0, p1, v1, n);
    admitted += want.status.ok() ? 1 : 0;
    ASSERT_NO_FATAL_FAILURE(ExpectAsReference(
        AxisCubic::FromHermite(PositionQ32_32::FromRaw(p0), VelocityQ32_32::FromRaw(v0),
                               PositionQ32_32::FromRaw(p1), VelocityQ32_32::FromRaw(v1), n),
        want))
        << "n=" << n << " p0=" << p0 << " v0=" << v0 << " p1=" << p1 << " v1=" << v1;
  }
  EXPECT_GT(admitted, 20000);
  int power_admitted = 0;
  for (int i = 0; i < 200000; ++i) {
    const uint32_t n = RandomTicks(rng, 1, kMaxSegmentTicks);
    const int64_t c0 = RandomMagnitude(rng, 63), c1 = RandomMagnitude(rng, 63);
    const int64_t c2 = RandomMagnitude(rng, 63), c3 = RandomMagnitude(rng, 63);
    const ReferenceCubic want = ReferenceNormalized(c0, c1, c2, c3, n);
    power_admitted += want.status.ok() ? 1 : 0;
    ASSERT_NO_FATAL_FAILURE(ExpectAsReference(
        AxisCubic::FromPowerBasis(PositionQ32_32::FromRaw(c0), PositionQ32_32::FromRaw(c1),
                                  PositionQ32_32::FromRaw(c2), PositionQ32_32::FromRaw(c3), n),
        want))
        << "n=" << n << " c0=" << c0 << " c1=" << c1 << " c2=" << c2 << " c3=" << c3;
  }
  EXPECT_GT(power_admitted, 20000);
  for (int i = 0; i < 200000; ++i) {
    const uint32_t n = RandomTicks(rng, 1, kMaxSegmentTicks);
    const int64_t p0 = RandomMagnitude(rng, 63), d1 = RandomMagnitude(rng, 63);
    const int64_t d2 = RandomMagnitude(rng, 63), d3 = RandomMagnitude(rng, 63);
    ASSERT_NO_FATAL_FAILURE(
        ExpectAsReference(AxisCubic::FromDifferences(PositionQ32_32::FromRaw(p0), d1, d2, d3, n),
                          ReferenceDifferences(p0, d1, d2, d3, n)))
        << "n=" << n << " p0=" << p0 << " d1=" << d1 << " d2=" << d2 << " d3=" << d3;
  }
}

TEST(AxisCubic, DirectEvaluationAndSetpoints) {
  // 2.5 counts rounds to 3, -2.5 to -3 (ties away from zero).
  const auto up = AxisCubic::FromDifferences(PositionQ32_32::FromRaw(int64_t{5} << 31), 0, 0, 0, 4);
  ASSERT_TRUE(up.ok());
  EXPECT_EQ(*up->SetpointAt(2), 3);
  const auto down = AxisCubic::FromDifferences(PositionQ32_32::FromRaw(-(int64_t{5} << 31)), 0, 0, 0, 4);
  ASSERT_TRUE(down.ok());
  EXPECT_EQ(*down->SetpointAt(4), -3);
  EXPECT_EQ(down->PositionAt(5).status(), Status::OutOfRange());
  EXPECT_EQ(down->SetpointAt(5).status(), Status::OutOfRange());
  // P(k) = 10 + 3k + 2 C(k,2) + 6 C(k,3) = 10 + 3k + k(k-1) + k(k-1)(k-2).
  const auto cubic = AxisCubic::FromDifferences(PositionQ32_32::FromRaw(10), 3, 2, 6, 100);
  ASSERT_TRUE(cubic.ok());
  for (int64_t k = 0; k <= 100; ++k) {
    ASSERT_EQ(cubic->PositionAt(static_cast<uint32_t>(k))->raw(), 10 + 3 * k + k * (k - 1) + k * (k - 1) * (k - 2));
  }
}

TEST(Segment, WellFormedness) {
  Segment<3> s;
  EXPECT_FALSE(s.IsWellFormed());
  s.ticks = 10;
  s.axis_count = 2;
  s.axes[0] = *AxisCubic::FromDifferences(PositionQ32_32::FromRaw(0), 1, 0, 0, 10);
  EXPECT_FALSE(s.IsWellFormed());  // axis 1 is still empty
  s.axes[1] = *AxisCubic::FromDifferences(PositionQ32_32::FromRaw(0), 1, 0, 0, 10);
  EXPECT_TRUE(s.IsWellFormed());
  EXPECT_TRUE(s.FeedForwardFits());
  s.axes[1] = *AxisCubic::FromDifferences(PositionQ32_32::FromRaw(0), kMaxFeedForwardStepRaw + 1, 0, 0, 10);
  EXPECT_FALSE(s.FeedForwardFits());
  s.axis_count = 4;
  EXPECT_FALSE(s.IsWellFormed());
}

}  // namespace
}  // namespace glidepath
