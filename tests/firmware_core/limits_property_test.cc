// Seeded property tests at the edges of the core's integer ranges: adversarial segment inputs are
// refused or run without any silent overflow (checked in native __int128), and the interpolator
// with the most axes, the longest segments and the extreme positions and steps stays exact.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "glidepath/interpolator/interpolator.h"
#include "glidepath/segment/axis_cubic.h"
#include "interpolator_test_util.h"
#include "random_cubics.h"

namespace glidepath {
namespace {

using testing::NativePositionAt;

constexpr __int128 kInt64Min = INT64_MIN;
constexpr __int128 kInt64Max = INT64_MAX;

// Values that sit on or next to every limit the core checks, and random ones of any bit length.
int64_t Adversarial(std::mt19937_64& rng) {
  static constexpr int64_t kEdges[] = {
      0, 1, -1, INT64_MAX, INT64_MIN, INT64_MAX - 1, INT64_MIN + 1,
      kMaxPositionRaw, -kMaxPositionRaw, kMaxPositionRaw + 1, -kMaxPositionRaw - 1,
      kMaxStepRaw, -kMaxStepRaw, kMaxStepRaw - 1, -kMaxStepRaw + 1,
      kMaxFeedForwardStepRaw, -kMaxFeedForwardStepRaw, kMaxFeedForwardStepRaw + 1,
      int64_t{1} << 32, -(int64_t{1} << 32), int64_t{1} << 47, int64_t{1} << 31};
  const uint64_t pick = rng() % 4;
  if (pick == 0) return kEdges[rng() % (sizeof(kEdges) / sizeof(kEdges[0]))];
  const int64_t v = testing::RandomMagnitude(rng, 63);
  // Small offsets from an edge find off-by-one errors in the bounds.
  if (pick == 1) return kEdges[rng() % (sizeof(kEdges) / sizeof(kEdges[0]))] / 2 + v % 1024;
  return v;
}

uint32_t AdversarialTicks(std::mt19937_64& rng) {
  static constexpr uint32_t kEdges[] = {1, 2, 3, 4, 5, 6, 7, 8, 255, 256, 4095, 4096, 65535, kMaxSegmentTicks};
  if (rng() % 2 == 0) return kEdges[rng() % (sizeof(kEdges) / sizeof(kEdges[0]))];
  return testing::RandomTicks(rng, 1, kMaxSegmentTicks);
}

// Runs forward differencing over every tick in int64 (as the interpolator does) and alongside in
// __int128. Every value must stay inside the documented limits, so the int64 run equals the wide
// one; the interpolator's central-velocity sum (two steps) must fit too. Any silent wrap shows as
// a mismatch (and as a UBSan report in the asan build).
void ExpectNoOverflowAnywhere(const AxisCubic& c) {
  ForwardDifferenceState s = c.StartState();
  __int128 position = c.start_position().raw(), d1 = c.d1(), d2 = c.d2();
  const __int128 d3 = c.d3();
  for (uint32_t k = 0;; ++k) {
    ASSERT_LE(position, kMaxPositionRaw) << "k=" << k;
    ASSERT_GE(position, -static_cast<__int128>(kMaxPositionRaw)) << "k=" << k;
    ASSERT_EQ(static_cast<__int128>(s.position), position) << "k=" << k;
    if (k == c.ticks()) break;
    ASSERT_LT(d1, kMaxStepRaw) << "k=" << k;
    ASSERT_GT(d1, -static_cast<__int128>(kMaxStepRaw)) << "k=" << k;
    const __int128 next_d1 = d1 + d2;
    ASSERT_LT(next_d1, kMaxStepRaw) << "k=" << k;
    ASSERT_GT(next_d1, -static_cast<__int128>(kMaxStepRaw)) << "k=" << k;
    ASSERT_TRUE(d1 + next_d1 >= kInt64Min && d1 + next_d1 <= kInt64Max) << "k=" << k;
    ASSERT_TRUE(d2 + d3 >= kInt64Min && d2 + d3 <= kInt64Max) << "k=" << k;
    ASSERT_EQ(static_cast<__int128>(s.d1), d1) << "k=" << k;
    ASSERT_EQ(static_cast<__int128>(s.d2), d2) << "k=" << k;
    if (!c.feed_forward_fits()) {
      // nothing more: the interpolator saturates these
    } else {
      ASSERT_LE(d1 < 0 ? -d1 : d1, kMaxFeedForwardStepRaw) << "k=" << k;
    }
    s.Step();
    position += d1;
    d1 = next_d1;
    d2 += d3;
  }
  ASSERT_EQ(s.position, c.end_position().raw());
  ASSERT_EQ(static_cast<__int128>(c.end_position().raw()), NativePositionAt(c, c.ticks()));
}

// All three builders, fed values on and around every int64 and format limit: each either refuses
// (kOverflow) or gives a segment that never leaves its ranges at any tick.
TEST(LimitsProperty, SegmentConstructionNeverOverflowsSilently) {
  std::mt19937_64 rng(71001);
  int admitted = 0, refused = 0;
  uint64_t ticks_checked = 0;
  for (int trial = 0; trial < 30000; ++trial) {
    const uint32_t n = AdversarialTicks(rng);
    Result<AxisCubic> c = Status::InvalidArgument();
    const auto p = [&] { return PositionQ32_32::FromRaw(Adversarial(rng)); };
    const auto v = [&] { return VelocityQ32_32::FromRaw(Adversarial(rng)); };
    switch (trial % 3) {
      case 0: c = AxisCubic::FromDifferences(p(), Adversarial(rng), Adversarial(rng), Adversarial(rng), n); break;
      case 1: c = AxisCubic::FromHermite(p(), v(), p(), v(), n); break;
      default: c = AxisCubic::FromPowerBasis(p(), p(), p(), p(), n); break;
    }
    if (!c.ok()) {
      ASSERT_EQ(c.status(), Status::Overflow()) << "trial " << trial;
      ++refused;
      continue;
    }
    ++admitted;
    // Long admitted segments are slow to walk; every tick of a sample of them is enough.
    if (n > 1024 && admitted % 16 != 0) continue;
    ASSERT_NO_FATAL_FAILURE(ExpectNoOverflowAnywhere(*c)) << "trial " << trial << " n=" << n;
    ticks_checked += n;
  }
  // Both outcomes are common, so the edges are really being probed.
  EXPECT_GT(admitted, 8000);
  EXPECT_GT(refused, 8000);
  EXPECT_GT(ticks_checked, uint64_t{1000000});
  RecordProperty("admitted", admitted);
  RecordProperty("refused", refused);
}

// The interpolator's feed-forward at tick k, from the wide polynomial (as interpolator_test.cc).
int32_t WideFeedForward(const AxisCubic& c, uint32_t k) {
  const __int128 twice = NativePositionAt(c, k + 1) - NativePositionAt(c, k - 1);
  const __int128 half = static_cast<__int128>(1) << 16;
  __int128 r = twice < 0 ? -((-twice + half) >> 17) : (twice + half) >> 17;
  if (r > INT32_MAX) r = INT32_MAX;
  if (r < INT32_MIN) r = INT32_MIN;
  return static_cast<int32_t>(r);
}

// The setpoint at tick k from the wide polynomial: rounded to nearest counts, ties away from zero.
int32_t WideSetpoint(const AxisCubic& c, uint32_t k) {
  const __int128 p = NativePositionAt(c, k);
  const __int128 half = static_cast<__int128>(1) << 31;
  return static_cast<int32_t>(p < 0 ? -((-p + half) >> 32) : (p + half) >> 32);
}

// A Hermite segment on one axis from `p0` to a random end anywhere in the range (often right at an
// edge), with end velocities up to `speed` raw; retried until the core admits one.
AxisCubic RandomEdgeSegment(std::mt19937_64& rng, PositionQ32_32 p0, uint32_t n, int64_t speed) {
  for (;;) {
    int64_t p1 = testing::RandomRaw(rng, kMaxPositionRaw);
    if (rng() % 3 == 0) p1 = (rng() & 1) ? kMaxPositionRaw : -kMaxPositionRaw;
    const int64_t v0 = testing::RandomRaw(rng, speed), v1 = testing::RandomRaw(rng, speed);
    const Result<AxisCubic> c = AxisCubic::FromHermite(p0, VelocityQ32_32::FromRaw(v0), PositionQ32_32::FromRaw(p1),
                                                       VelocityQ32_32::FromRaw(v1), n);
    if (c.ok()) return *c;
  }
}

// Runs `segments` segments of the given length on every axis of an Interpolator<32> (the most
// axes a build allows), checking every setpoint and feed-forward of every axis against __int128.
template <int Axes>
void RunAtTheLimits(uint64_t seed, int segments, uint32_t (*ticks)(std::mt19937_64&), int64_t speed,
                    uint64_t* axis_ticks) {
  std::mt19937_64 rng(seed);
  constexpr size_t kAxes = static_cast<size_t>(Axes);
  static Interpolator<Axes, 4> interp;  // large: keep it off the stack
  PositionQ32_32 start[kAxes];
  for (int a = 0; a < Axes; ++a) {
    start[a] = PositionQ32_32::FromRaw(a % 2 == 0 ? kMaxPositionRaw : -kMaxPositionRaw);
  }
  ASSERT_TRUE(interp.Reset(Span<const PositionQ32_32>(start, kAxes)).ok());
  AxisSetpoint out[kAxes];
  // At rest on the edges: the setpoints are the extreme counts.
  ASSERT_EQ(interp.Tick(out), RunState::kIdle);
  for (int a = 0; a < Axes; ++a) ASSERT_EQ(out[a].position, a % 2 == 0 ? INT32_MAX : -INT32_MAX);
  for (int seg = 0; seg < segments; ++seg) {
    Segment<Axes> s;
    s.ticks = ticks(rng);
    s.axis_count = static_cast<uint8_t>(Axes);
    s.last = seg + 1 == segments;
    for (int a = 0; a < Axes; ++a) s.axes[a] = RandomEdgeSegment(rng, interp.producer_end(a), s.ticks, speed);
    ASSERT_TRUE(interp.TryPush(s).ok());
    for (uint32_t k = 1; k <= s.ticks; ++k) {
      interp.Tick(out);
      for (int a = 0; a < Axes; ++a) {
        ASSERT_EQ(out[a].position, WideSetpoint(s.axes[a], k)) << "seg " << seg << " axis " << a << " k " << k;
        ASSERT_EQ(out[a].velocity.raw(), WideFeedForward(s.axes[a], k)) << "seg " << seg << " axis " << a << " k " << k;
      }
    }
    *axis_ticks += uint64_t{s.ticks} * kAxes;
  }
  ASSERT_EQ(interp.state(), RunState::kFinished);
  ASSERT_EQ(interp.underrun_ticks(), 0u);
}

// 32 axes, segments of the longest length swinging between the ends of the position range
// (+-(2^31 - 1) counts): every setpoint exact.
TEST(LimitsProperty, MostAxesLongestSegmentsFullRangeAreExact) {
  uint64_t axis_ticks = 0;
  RunAtTheLimits<32>(
      71002, 4, [](std::mt19937_64&) { return kMaxSegmentTicks; }, int64_t{1} << 46, &axis_ticks);
  EXPECT_EQ(axis_ticks, uint64_t{4} * kMaxSegmentTicks * 32);
}

// Short segments whose steps reach the largest the core admits (near 2^30 counts per tick, where
// the feed-forward saturates) and whose positions touch both edges: still exact, feed-forward
// saturated rather than wrapped.
TEST(LimitsProperty, ExtremeStepsAndCountsAreExact) {
  uint64_t axis_ticks = 0;
  RunAtTheLimits<8>(
      71003, 3000, [](std::mt19937_64& rng) { return static_cast<uint32_t>(1 + rng() % 4); }, kMaxStepRaw / 2,
      &axis_ticks);
  EXPECT_GT(axis_ticks, uint64_t{40000});
}

}  // namespace
}  // namespace glidepath
