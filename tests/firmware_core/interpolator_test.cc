// interpolator: setpoints equal direct evaluation, no drift, underrun, finish, feed-forward, axes.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "glidepath/interpolator/interpolator.h"
#include "interpolator_test_util.h"
#include "random_cubics.h"

namespace glidepath {
namespace {

using testing::NativePositionAt;
using testing::RandomTicks;

// The feed-forward the interpolator must give at tick k of a cubic: (P(k+1) - P(k-1)) / 2 in
// Q16.16, rounded to nearest with ties away from zero, saturated to int32.
int32_t ExpectedFeedForward(const AxisCubic& c, uint32_t k) {
  const __int128 twice = NativePositionAt(c, k + 1) - NativePositionAt(c, k - 1);
  const __int128 half = static_cast<__int128>(1) << 16;
  __int128 v = twice < 0 ? -((-twice + half) >> 17) : (twice + half) >> 17;
  if (v > INT32_MAX) v = INT32_MAX;
  if (v < INT32_MIN) v = INT32_MIN;
  return static_cast<int32_t>(v);
}

TEST(Interpolator, EverySetpointEqualsDirectEvaluation) {
  std::mt19937_64 rng(51001);
  Interpolator<3, 4> interp;
  testing::ResetAt(interp, {int64_t{5} << 32, -(int64_t{7} << 32), 0});
  AxisSetpoint out[3];
  uint64_t ticks = 0;
  for (int seg = 0; seg < 3000; ++seg) {
    const uint32_t n = RandomTicks(rng, 1, 2048);
    // One segment in ten moves fast enough to need feed-forward saturation.
    const Segment<3> s = testing::RandomChainedSegment(interp, rng, n, seg % 10 == 9);
    ASSERT_TRUE(interp.TryPush(s).ok());
    for (uint32_t k = 1; k <= n; ++k) {
      ASSERT_EQ(interp.Tick(out), RunState::kMoving);
      ++ticks;
      for (int a = 0; a < 3; ++a) {
        ASSERT_EQ(out[a].position, *s.axes[a].SetpointAt(k)) << "seg " << seg << " k " << k;
        ASSERT_EQ(out[a].velocity.raw(), ExpectedFeedForward(s.axes[a], k)) << "seg " << seg << " k " << k;
        ASSERT_EQ(interp.position(a), *s.axes[a].PositionAt(k));
      }
    }
  }
  EXPECT_EQ(interp.tick_count(), ticks);
  EXPECT_EQ(interp.underrun_ticks(), 0u);
}

// 10^8 ticks of chained segments of 1..65,536 ticks. Each segment aims at an independent ideal
// knot from the previous exact end: every boundary is bit exact and within N/2 of its knot, so
// errors never accumulate.
TEST(Interpolator, NoDriftOver100MillionTicks) {
  std::mt19937_64 rng(51002);
  Interpolator<2, 8> interp;
  testing::ResetAt(interp, {0, 0});
  AxisSetpoint out[2];
  uint64_t total = 0;
  int segments = 0;
  int64_t knot[2] = {0, 0};  // the ideal knots, independent of where segments really end
  while (total < 100000000) {
    const uint32_t n = RandomTicks(rng, 1, 65536);
    Segment<2> s;
    s.ticks = n;
    s.axis_count = 2;
    for (int a = 0; a < 2; ++a) {
      // The next knot within about 16 counts per tick of the last one, inside +-2^28 counts.
      int64_t next = knot[a] + testing::RandomRaw(rng, int64_t{n} << 36);
      if (next > (int64_t{1} << 60) || next < -(int64_t{1} << 60)) next = -next / 2;
      knot[a] = next;
      const int64_t v = testing::RandomRaw(rng, int64_t{1} << 36);
      const auto c = AxisCubic::FromHermite(interp.producer_end(a), VelocityQ32_32::FromRaw(v),
                                            PositionQ32_32::FromRaw(knot[a]), VelocityQ32_32::FromRaw(v), n);
      ASSERT_TRUE(c.ok());
      s.axes[a] = *c;
    }
    ASSERT_TRUE(interp.TryPush(s).ok());
    for (uint32_t k = 0; k < n; ++k) interp.Tick(out);
    total += n;
    ++segments;
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(interp.position(a), s.axes[a].end_position()) << "segment " << segments;
      ASSERT_EQ(out[a].position, *s.axes[a].SetpointAt(n));
      const int64_t miss = s.axes[a].end_position().raw() - knot[a];
      ASSERT_LE(miss < 0 ? -miss : miss, static_cast<int64_t>(n / 2)) << "segment " << segments;
    }
  }
  EXPECT_EQ(interp.tick_count(), total);
  EXPECT_EQ(interp.underrun_ticks(), 0u);
  EXPECT_EQ(interp.state(), RunState::kMoving);
}

TEST(Interpolator, UnderrunHoldsPositionWithZeroVelocityAndCounts) {
  Interpolator<2, 4> interp;
  testing::ResetAt(interp, {0, int64_t{100} << 32});
  AxisSetpoint out[2];
  EXPECT_EQ(interp.Tick(out), RunState::kIdle);  // nothing queued yet: idle, not underrun
  EXPECT_EQ(interp.underrun_ticks(), 0u);
  std::mt19937_64 rng(51003);
  const Segment<2> first = testing::RandomChainedSegment(interp, rng, 50, false);
  ASSERT_TRUE(interp.TryPush(first).ok());
  for (int k = 0; k < 50; ++k) ASSERT_EQ(interp.Tick(out), RunState::kMoving);
  ASSERT_NE(out[0].velocity.raw(), 0);
  // Dry: hold the end exactly, zero velocity, count every tick and the one event.
  for (int k = 0; k < 7; ++k) {
    ASSERT_EQ(interp.Tick(out), RunState::kUnderrun);
    for (int a = 0; a < 2; ++a) {
      EXPECT_EQ(interp.position(a), first.axes[a].end_position());
      EXPECT_EQ(out[a].position, *first.axes[a].SetpointAt(50));
      EXPECT_EQ(out[a].velocity.raw(), 0);
    }
  }
  EXPECT_EQ(interp.underrun_ticks(), 7u);
  EXPECT_EQ(interp.underrun_events(), 1u);
  // More arrives: it resumes from the held position, P(1) of the new segment first.
  Segment<2> second = testing::RandomChainedSegment(interp, rng, 20, false);
  second.last = true;
  second.tag = 42;
  ASSERT_TRUE(interp.TryPush(second).ok());
  for (uint32_t k = 1; k <= 20; ++k) {
    const RunState state = interp.Tick(out);
    EXPECT_EQ(state, k < 20 ? RunState::kMoving : RunState::kFinished);
    EXPECT_EQ(out[1].position, *second.axes[1].SetpointAt(k));
    EXPECT_EQ(interp.tag(), 42u);
  }
  // After the last segment: finished, holding, and no longer counting underruns.
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(interp.Tick(out), RunState::kFinished);
    EXPECT_EQ(out[0].velocity.raw(), 0);
    EXPECT_EQ(interp.position(0), second.axes[0].end_position());
  }
  EXPECT_EQ(interp.underrun_ticks(), 7u);
  EXPECT_EQ(interp.underrun_events(), 1u);
  EXPECT_EQ(interp.tick_count(), 1u + 50u + 7u + 20u + 5u);
  // A new program after the finish runs at once.
  const Segment<2> third = testing::RandomChainedSegment(interp, rng, 3, false);
  ASSERT_TRUE(interp.TryPush(third).ok());
  EXPECT_EQ(interp.Tick(out), RunState::kMoving);
}

TEST(Interpolator, VelocityFeedForward) {
  Interpolator<1, 2> interp;
  testing::ResetAt(interp, {0});
  AxisSetpoint out[1];
  // Constant 3.25 counts per tick: exactly 3.25 in Q16.16 at every tick.
  const int64_t v = (int64_t{13} << 32) / 4;
  Segment<1> line;
  line.ticks = 100;
  line.axis_count = 1;
  line.axes[0] = *AxisCubic::FromDifferences(interp.producer_end(0), v, 0, 0, 100);
  ASSERT_TRUE(interp.TryPush(line).ok());
  for (int k = 0; k < 100; ++k) {
    interp.Tick(out);
    ASSERT_EQ(out[0].velocity.raw(), (13 << 16) / 4);
  }
  // Constant acceleration from rest: the feed-forward is the true derivative a*k (exact for a
  // parabola), not the step just taken (a*k - a/2).
  const int64_t a = int64_t{1} << 28;  // 1/16 count per tick^2
  Segment<1> ramp;
  ramp.ticks = 64;
  ramp.axis_count = 1;
  ramp.axes[0] = *AxisCubic::FromDifferences(interp.producer_end(0), v + a / 2, a, 0, 64);
  ASSERT_TRUE(interp.TryPush(ramp).ok());
  for (int64_t k = 1; k <= 64; ++k) {
    interp.Tick(out);
    ASSERT_EQ(out[0].velocity.raw(), static_cast<int32_t>((v + a * k) >> 16)) << k;
  }
  // Beyond +-32768 counts per tick the feed-forward saturates instead of wrapping.
  for (int sign : {1, -1}) {
    Segment<1> fast;
    fast.ticks = 10;
    fast.axis_count = 1;
    fast.axes[0] = *AxisCubic::FromDifferences(interp.producer_end(0), sign * (int64_t{40000} << 32), 0, 0, 10);
    ASSERT_FALSE(fast.axes[0].feed_forward_fits());
    ASSERT_TRUE(interp.TryPush(fast).ok());
    for (int k = 0; k < 10; ++k) {
      interp.Tick(out);
      ASSERT_EQ(out[0].velocity.raw(), sign > 0 ? INT32_MAX : INT32_MIN);
    }
  }
  // Ties in the feed-forward round away from zero: a step of exactly 0.5 raw Q16.16 units.
  for (int sign : {1, -1}) {
    Segment<1> tie;
    tie.ticks = 4;
    tie.axis_count = 1;
    tie.axes[0] = *AxisCubic::FromDifferences(interp.producer_end(0), sign * (int64_t{1} << 15), 0, 0, 4);
    ASSERT_TRUE(interp.TryPush(tie).ok());
    for (int k = 0; k < 4; ++k) {
      interp.Tick(out);
      EXPECT_EQ(out[0].velocity.raw(), sign);
    }
  }
}

TEST(Interpolator, AllAxesUpToTheMaximumAdvanceTogether) {
  std::mt19937_64 rng(51004);
  Interpolator<8, 4> interp;
  testing::ResetAt(interp, {1, 2, 3, 4, 5, 6, 7, 8});
  AxisSetpoint out[8];
  for (int seg = 0; seg < 50; ++seg) {
    const uint32_t n = RandomTicks(rng, 1, 300);
    const Segment<8> s = testing::RandomChainedSegment(interp, rng, n, false);
    ASSERT_TRUE(interp.TryPush(s).ok());
    for (uint32_t k = 1; k <= n; ++k) {
      interp.Tick(out);
      for (int a = 0; a < 8; ++a) ASSERT_EQ(out[a].position, *s.axes[a].SetpointAt(k));
    }
  }
  // Too many axes, too few, a segment of the wrong width.
  const PositionQ32_32 nine[9] = {};
  EXPECT_EQ(interp.Reset(Span<const PositionQ32_32>(nine, 9)), Status::InvalidArgument());
  EXPECT_EQ(interp.Reset(Span<const PositionQ32_32>(nine, 0)), Status::InvalidArgument());
  const PositionQ32_32 beyond[1] = {PositionQ32_32::FromRaw(kMaxPositionRaw + 1)};
  EXPECT_EQ(interp.Reset(Span<const PositionQ32_32>(beyond, 1)), Status::OutOfRange());
  Interpolator<8, 4> six;
  testing::ResetAt(six, {0, 0, 0, 0, 0, 0});
  EXPECT_EQ(six.axis_count(), 6);
  Segment<8> seven = testing::RandomChainedSegment(six, rng, 5, false);
  seven.axis_count = 7;
  seven.axes[6] = seven.axes[0];
  EXPECT_EQ(six.TryPush(seven), Status::InvalidArgument());
  // The smallest build: one axis.
  Interpolator<1, 2> one;
  testing::ResetAt(one, {0});
  Segment<1> s = testing::RandomChainedSegment(one, rng, 9, false);
  s.last = true;
  ASSERT_TRUE(one.TryPush(s).ok());
  AxisSetpoint single[1];
  for (int k = 0; k < 9; ++k) one.Tick(single);
  EXPECT_EQ(one.state(), RunState::kFinished);
  EXPECT_EQ(single[0].position, *s.axes[0].SetpointAt(9));
}

TEST(Interpolator, RefusesSegmentsThatWouldJumpOrDoNotFit) {
  std::mt19937_64 rng(51005);
  // Random segments jump in velocity by up to 400 counts per tick: each is wide, two slots.
  Interpolator<2, 4> interp;
  testing::ResetAt(interp, {0, 0});
  Segment<2> s = testing::RandomChainedSegment(interp, rng, 10, false);
  Segment<2> jump = s;
  jump.axes[1] = *AxisCubic::FromDifferences(PositionQ32_32::FromRaw(1), 0, 0, 0, 10);
  EXPECT_EQ(interp.TryPush(jump), Status::InvalidArgument());
  Segment<2> ragged = s;
  ragged.ticks = 11;
  EXPECT_EQ(interp.TryPush(ragged), Status::InvalidArgument());
  EXPECT_EQ(interp.TryPush(Segment<2>{}), Status::InvalidArgument());
  ASSERT_TRUE(interp.TryPush(s).ok());
  EXPECT_EQ(interp.TryPush(s), Status::InvalidArgument());  // starts where s started, not ends
  Segment<2> next = testing::RandomChainedSegment(interp, rng, 10, false);
  ASSERT_TRUE(interp.TryPush(next).ok());
  EXPECT_EQ(interp.free_slots(), 0u);
  Segment<2> third = testing::RandomChainedSegment(interp, rng, 10, false);
  EXPECT_EQ(interp.TryPush(third), Status::Full());
}

// A chain of Hermite segments whose velocity is continuous at the joins, as the planner makes
// them: the change of step and D2, D3 fit 32 bits, so each segment takes one slot, and every
// setpoint still equals direct evaluation, across an underrun too.
TEST(Interpolator, QueuesASmoothSegmentInOneSlot) {
  std::mt19937_64 rng(51006);
  Interpolator<2, 4> interp;
  testing::ResetAt(interp, {int64_t{3} << 32, -(int64_t{9} << 32)});
  const int64_t speed = int64_t{1} << 28;  // 1/16 count per tick
  int64_t velocity[2] = {0, 0};
  AxisSetpoint out[2];
  for (int seg = 0; seg < 400; ++seg) {
    const uint32_t n = RandomTicks(rng, 16, 400);
    Segment<2> s;
    s.ticks = n;
    s.axis_count = 2;
    for (int a = 0; a < 2; ++a) {
      const int64_t v1 = testing::RandomRaw(rng, speed);
      const PositionQ32_32 p0 = interp.producer_end(a);
      const int64_t p1 = p0.raw() + (velocity[a] / 2 + v1 / 2) * static_cast<int64_t>(n);
      s.axes[a] =
          *AxisCubic::FromHermite(p0, VelocityQ32_32::FromRaw(velocity[a]),
                                  PositionQ32_32::FromRaw(p1), VelocityQ32_32::FromRaw(v1), n);
      velocity[a] = v1;
    }
    const uint32_t free_before = interp.free_slots();
    ASSERT_TRUE(interp.TryPush(s).ok());
    ASSERT_EQ(interp.free_slots(), free_before - 1u) << "seg " << seg;
    for (uint32_t k = 1; k <= n; ++k) {
      ASSERT_EQ(interp.Tick(out), RunState::kMoving);
      for (int a = 0; a < 2; ++a) {
        ASSERT_EQ(interp.position(a), *s.axes[a].PositionAt(k)) << seg << " " << k;
      }
    }
    if (seg % 50 == 7) {
      ASSERT_EQ(interp.Tick(out), RunState::kUnderrun);
    }
  }
}

// The in-place push: axis by axis into the slot, no Segment; a wide one takes two slots; a push
// abandoned after an axis is written breaks the chain, so pushing is refused until Reset.
TEST(Interpolator, PushesInPlaceAndRefusesAfterAnAbandonedPush) {
  std::mt19937_64 rng(51007);
  Interpolator<2, 4> interp;
  testing::ResetAt(interp, {0, int64_t{1} << 32});
  const Segment<2> s = testing::RandomChainedSegment(interp, rng, 30, false);
  EXPECT_EQ(interp.PushAxis(s.axes[0]), Status::InvalidArgument());  // not begun
  ASSERT_TRUE(interp.BeginPush().ok());
  // Axis 1's start is not axis 0's end.
  EXPECT_EQ(interp.PushAxis(s.axes[1]), Status::InvalidArgument());
  ASSERT_TRUE(interp.PushAxis(s.axes[0]).ok());
  EXPECT_EQ(interp.CommitPush(5, false), Status::InvalidArgument());  // axis 1 missing
  ASSERT_TRUE(interp.PushAxis(s.axes[1]).ok());
  ASSERT_TRUE(interp.CommitPush(5, false).ok());
  EXPECT_EQ(interp.free_slots(), 2u);  // wide
  ASSERT_TRUE(interp.BeginPush().ok());
  const Segment<2> next = testing::RandomChainedSegment(interp, rng, 30, false);
  ASSERT_TRUE(interp.PushAxis(next.axes[0]).ok());
  EXPECT_EQ(interp.BeginPush(), Status::InvalidArgument());  // abandoned with axis 0 written
  EXPECT_EQ(interp.TryPush(next), Status::InvalidArgument());
  AxisSetpoint out[2];
  for (uint32_t k = 1; k <= 30; ++k) {
    ASSERT_EQ(interp.Tick(out), RunState::kMoving);
    EXPECT_EQ(interp.tag(), 5u);
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(out[a].position, *s.axes[a].SetpointAt(k));
    }
  }
  EXPECT_EQ(interp.Tick(out), RunState::kUnderrun);
  testing::ResetAt(interp, {0, 0});
  EXPECT_TRUE(interp.BeginPush().ok());
}

}  // namespace
}  // namespace glidepath
