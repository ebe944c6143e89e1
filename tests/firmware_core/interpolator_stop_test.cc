// interpolator: controlled stop (limits, synchrony, distance, no speed-up), hold, and the handshake.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "glidepath/interpolator/interpolator.h"
#include "interpolator_test_util.h"
#include "random_cubics.h"

namespace glidepath {
namespace {

using testing::RandomTicks;

constexpr int kAxes = 4;
using Interp = Interpolator<kAxes, 8>;

int64_t Abs(int64_t v) { return v < 0 ? -v : v; }

// From this limit up (2^16 raw) and within kMaxSegmentTicks, every stop takes the split profile,
// whose ramp and distance the first tests below check closely.
constexpr int64_t kSplitFloorRaw = int64_t{1} << 16;

// Runs random motion on every axis for `ticks` ticks, keeping the queue topped up; returns the
// step each axis took on the last tick (exact, from position()).
std::vector<int64_t> RunFor(Interp& interp, std::mt19937_64& rng, uint32_t ticks, bool fast) {
  AxisSetpoint out[kAxes];
  std::vector<int64_t> before(kAxes), step(kAxes);
  for (uint32_t t = 0; t < ticks; ++t) {
    while (interp.free_slots() > 0) {
      EXPECT_TRUE(interp.TryPush(testing::RandomChainedSegment(interp, rng, RandomTicks(rng, 1, 400), fast)).ok());
    }
    for (int a = 0; a < kAxes; ++a) before[static_cast<size_t>(a)] = interp.position(a).raw();
    EXPECT_EQ(interp.Tick(out), RunState::kMoving);
  }
  for (int a = 0; a < kAxes; ++a) {
    step[static_cast<size_t>(a)] = interp.position(a).raw() - before[static_cast<size_t>(a)];
  }
  return step;
}

struct StopRecord {
  std::vector<std::vector<int64_t>> steps;  // steps[tick][axis], the stop's own steps
  std::vector<int64_t> rest;
};

// Ticks until kStopped (at most `limit` ticks), recording every step.
StopRecord RunStop(Interp& interp, uint32_t limit) {
  StopRecord rec;
  AxisSetpoint out[kAxes];
  std::vector<int64_t> before(kAxes);
  for (uint32_t t = 0; t < limit; ++t) {
    for (int a = 0; a < kAxes; ++a) before[static_cast<size_t>(a)] = interp.position(a).raw();
    const RunState state = interp.Tick(out);
    std::vector<int64_t> step(kAxes);
    for (int a = 0; a < kAxes; ++a) step[static_cast<size_t>(a)] = interp.position(a).raw() - before[static_cast<size_t>(a)];
    rec.steps.push_back(step);
    if (state == RunState::kStopped) break;
    EXPECT_EQ(state, RunState::kStopping);
  }
  for (int a = 0; a < kAxes; ++a) rec.rest.push_back(interp.position(a).raw());
  return rec;
}

uint64_t CeilDiv(uint64_t a, uint64_t b) { return a / b + (a % b != 0 ? 1 : 0); }

// The properties RequestStop promises, checked tick by tick.
void ExpectGoodStop(const std::vector<int64_t>& s0, const std::vector<int64_t>& a_max,
                    const StopRecord& rec) {
  uint64_t t_expected = 0;
  for (int a = 0; a < kAxes; ++a) {
    t_expected = std::max(t_expected, CeilDiv(static_cast<uint64_t>(Abs(s0[static_cast<size_t>(a)])),
                                              static_cast<uint64_t>(a_max[static_cast<size_t>(a)])));
  }
  ASSERT_EQ(rec.steps.size(), t_expected);  // every axis at rest on the same tick T
  const int64_t t = static_cast<int64_t>(t_expected);
  for (int a = 0; a < kAxes; ++a) {
    const size_t i = static_cast<size_t>(a);
    const int64_t m = Abs(s0[i]);
    int64_t previous = s0[i];
    int64_t distance = 0;
    for (int64_t j = 1; j <= t; ++j) {
      const int64_t s = rec.steps[static_cast<size_t>(j - 1)][i];
      ASSERT_LE(Abs(s), Abs(previous)) << "axis " << a << " tick " << j << ": the step grew";
      ASSERT_FALSE((s > 0 && s0[i] < 0) || (s < 0 && s0[i] > 0)) << "axis " << a << " reversed";
      ASSERT_LE(Abs(previous - s), a_max[i]) << "axis " << a << " tick " << j << ": beyond a_max";
      // Along the velocity vector: within T/2 + 1 raw units of the ideal linear ramp.
      const long double ideal = static_cast<long double>(m) * (1.0L - (2.0L * j - 1) / (2.0L * t));
      ASSERT_LE(std::fabs(static_cast<long double>(Abs(s)) - ideal), t / 2.0L + 1) << "axis " << a;
      distance += s;
      previous = s;
    }
    ASSERT_LE(Abs(previous), a_max[i]) << "axis " << a << ": the last fall to rest is beyond a_max";
    // Distance |s| T / 2 to within T/2; for the limiting axis that is s^2 / 2a.
    ASSERT_LE(std::fabs(static_cast<long double>(Abs(distance)) - static_cast<long double>(m) * t / 2),
              t / 2.0L + 1)
        << "axis " << a;
    if (CeilDiv(static_cast<uint64_t>(m), static_cast<uint64_t>(a_max[i])) == t_expected && m > 0) {
      const long double v2_2a = static_cast<long double>(m) * m / (2.0L * a_max[i]);
      ASSERT_GE(static_cast<long double>(Abs(distance)), v2_2a - t);
      ASSERT_LE(static_cast<long double>(Abs(distance)), v2_2a + m / 2.0L + t);
    }
  }
}

// The stop is the Hermite FromHermite(p, s, p + s T/2, 0, T) aims at, up to the integer
// profile's rounding: within T^2/8 (remainder spread) + T^2/16 + T (Hermite lattice) raw units.
void ExpectNearHermite(const std::vector<int64_t>& start, const std::vector<int64_t>& s0,
                       const StopRecord& rec) {
  const uint32_t t = static_cast<uint32_t>(rec.steps.size());
  const int64_t tt = static_cast<int64_t>(t);
  for (int a = 0; a < kAxes; ++a) {
    const size_t i = static_cast<size_t>(a);
    const auto hermite = AxisCubic::FromHermite(
        PositionQ32_32::FromRaw(start[i]), VelocityQ32_32::FromRaw(s0[i]),
        PositionQ32_32::FromRaw(start[i] + s0[i] * tt / 2), VelocityQ32_32::FromRaw(0), t);
    ASSERT_TRUE(hermite.ok());
    int64_t p = start[i];
    for (uint32_t k = 1; k <= t; ++k) {
      p += rec.steps[k - 1][i];
      ASSERT_LE(Abs(p - hermite->PositionAt(k)->raw()), tt * tt / 8 + tt * tt / 16 + tt + 2) << "axis " << a;
    }
  }
}

TEST(InterpolatorStop, RandomStopsAreSynchronizedWithinLimitsAndNeverSpeedUp) {
  std::mt19937_64 rng(61001);
  for (int trial = 0; trial < 300; ++trial) {
    Interp interp;
    testing::ResetAt(interp, {0, int64_t{1000} << 32, -(int64_t{1000} << 32), 5});
    const std::vector<int64_t> s0 = RunFor(interp, rng, 1 + static_cast<uint32_t>(rng() % 1500), trial % 5 == 4);
    // Limits: the slowest stop takes 1..3,000 ticks; some axes have far more than they need.
    int64_t m_max = 1;
    for (int64_t s : s0) m_max = std::max(m_max, Abs(s));
    const int64_t base = std::max<int64_t>(kSplitFloorRaw, m_max / (1 + static_cast<int64_t>(rng() % 3000)));
    std::vector<int64_t> a_max(kAxes);
    std::vector<AccelQ32_32> limits(kAxes);
    for (int a = 0; a < kAxes; ++a) {
      a_max[static_cast<size_t>(a)] = base * (1 + static_cast<int64_t>(rng() % 4));
      limits[static_cast<size_t>(a)] = AccelQ32_32::FromRaw(a_max[static_cast<size_t>(a)]);
    }
    std::vector<int64_t> start(kAxes);
    for (int a = 0; a < kAxes; ++a) start[static_cast<size_t>(a)] = interp.position(a).raw();
    ASSERT_TRUE(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())).ok());
    EXPECT_EQ(interp.state(), RunState::kStopping);
    EXPECT_TRUE(interp.stop_requested());
    const StopRecord rec = RunStop(interp, 100000);
    ASSERT_NO_FATAL_FAILURE(ExpectGoodStop(s0, a_max, rec)) << "trial " << trial;
    ASSERT_NO_FATAL_FAILURE(ExpectNearHermite(start, s0, rec)) << "trial " << trial;
    // At rest: held with zero velocity; the discarded queue never runs.
    AxisSetpoint out[kAxes];
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(interp.Tick(out), RunState::kStopped);
      for (int a = 0; a < kAxes; ++a) {
        ASSERT_EQ(interp.position(a).raw(), rec.rest[static_cast<size_t>(a)]);
        ASSERT_EQ(out[a].velocity.raw(), 0);
      }
    }
  }
}

// Tiny velocities (a few raw units per tick) against large T: the integer profile still obeys
// every promise, where rounding a Hermite onto the lattice could not.
TEST(InterpolatorStop, TinyVelocitiesStopCleanly) {
  std::mt19937_64 rng(61002);
  for (int trial = 0; trial < 60; ++trial) {
    Interp interp;
    testing::ResetAt(interp, {0, 0, 0, 0});
    Segment<kAxes> s;
    s.ticks = 100;
    s.axis_count = kAxes;
    std::vector<int64_t> v(kAxes);
    for (int a = 0; a < kAxes; ++a) {
      v[static_cast<size_t>(a)] = testing::RandomRaw(rng, a == 0 ? (int64_t{1} << 28) : 300);
      s.axes[a] = *AxisCubic::FromDifferences(interp.producer_end(a), v[static_cast<size_t>(a)], 0, 0, 100);
    }
    ASSERT_TRUE(interp.TryPush(s).ok());
    AxisSetpoint out[kAxes];
    for (int k = 0; k < 10; ++k) interp.Tick(out);
    std::vector<int64_t> a_max(kAxes, kSplitFloorRaw);
    std::vector<AccelQ32_32> limits(kAxes, AccelQ32_32::FromRaw(kSplitFloorRaw));
    ASSERT_TRUE(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())).ok());
    const StopRecord rec = RunStop(interp, 100000);
    ASSERT_NO_FATAL_FAILURE(ExpectGoodStop(v, a_max, rec)) << "trial " << trial;
  }
}

TEST(InterpolatorStop, SecondRequestWhileStoppingReplansFromTheCurrentStep) {
  std::mt19937_64 rng(61003);
  Interp interp;
  testing::ResetAt(interp, {0, 0, 0, 0});
  RunFor(interp, rng, 500, false);
  std::vector<AccelQ32_32> gentle(kAxes, AccelQ32_32::FromRaw(int64_t{1} << 24));
  ASSERT_TRUE(interp.RequestStop(Span<const AccelQ32_32>(gentle.data(), gentle.size())).ok());
  AxisSetpoint out[kAxes];
  std::vector<int64_t> before(kAxes), step(kAxes);
  for (int k = 0; k < 5; ++k) {
    for (int a = 0; a < kAxes; ++a) before[static_cast<size_t>(a)] = interp.position(a).raw();
    ASSERT_EQ(interp.Tick(out), RunState::kStopping);
  }
  for (int a = 0; a < kAxes; ++a) step[static_cast<size_t>(a)] = interp.position(a).raw() - before[static_cast<size_t>(a)];
  std::vector<int64_t> a_max(kAxes, int64_t{1} << 28);
  std::vector<AccelQ32_32> hard(kAxes, AccelQ32_32::FromRaw(int64_t{1} << 28));
  ASSERT_TRUE(interp.RequestStop(Span<const AccelQ32_32>(hard.data(), hard.size())).ok());
  ASSERT_NO_FATAL_FAILURE(ExpectGoodStop(step, a_max, RunStop(interp, 100000)));
}

TEST(InterpolatorStop, AtRestTheStopIsImmediate) {
  Interp interp;
  testing::ResetAt(interp, {1, 2, 3, 4});
  std::vector<AccelQ32_32> limits(kAxes, AccelQ32_32::FromRaw(kSplitFloorRaw));
  ASSERT_TRUE(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())).ok());
  EXPECT_EQ(interp.state(), RunState::kStopped);
  AxisSetpoint out[kAxes];
  EXPECT_EQ(interp.Tick(out), RunState::kStopped);
  EXPECT_EQ(interp.position(2).raw(), 3);
}

TEST(InterpolatorStop, RefusesBadLimitsWithoutSideEffects) {
  std::mt19937_64 rng(61004);
  Interp interp;
  testing::ResetAt(interp, {0, 0, 0, 0});
  RunFor(interp, rng, 20, false);
  std::vector<AccelQ32_32> three(3, AccelQ32_32::FromRaw(int64_t{1} << 30));
  EXPECT_EQ(interp.RequestStop(Span<const AccelQ32_32>(three.data(), three.size())), Status::InvalidArgument());
  std::vector<AccelQ32_32> negative(kAxes, AccelQ32_32::FromRaw(int64_t{1} << 30));
  negative[2] = AccelQ32_32::FromRaw(-1);
  EXPECT_EQ(interp.RequestStop(Span<const AccelQ32_32>(negative.data(), negative.size())), Status::InvalidArgument());
  EXPECT_EQ(interp.state(), RunState::kMoving);
  EXPECT_FALSE(interp.stop_requested());
  EXPECT_LT(interp.free_slots(), Interp::kQueueCapacity);  // the queue was not discarded
  AxisSetpoint out[kAxes];
  EXPECT_EQ(interp.Tick(out), RunState::kMoving);
}

// Ticks a stop to its end checking, tick by tick and without recording, what RequestStop
// promises for any limit: T = max ceil(|s| / a) ticks for all axes together, steps that never
// grow or reverse, every fall (the last one to rest included) within a, and the rest position
// the one published at once. Returns T.
uint64_t ExpectStopWithinLimits(Interp& interp, const std::vector<int64_t>& s0, const std::vector<int64_t>& a_max) {
  uint64_t t_expected = 0;
  for (int a = 0; a < kAxes; ++a) {
    const size_t i = static_cast<size_t>(a);
    const uint64_t m = static_cast<uint64_t>(Abs(s0[i]));
    const uint64_t t = a_max[i] > 0 ? CeilDiv(m, static_cast<uint64_t>(a_max[i])) : (m > 0 ? 1 : 0);
    t_expected = std::max(t_expected, t);
  }
  PositionQ32_32 published[kAxes];
  EXPECT_TRUE(interp.AcknowledgeStop(Span<PositionQ32_32>(published, kAxes)).ok());
  std::vector<int64_t> previous = s0, before(kAxes);
  AxisSetpoint out[kAxes];
  uint64_t ticks = 0;
  for (RunState state = RunState::kStopping; state == RunState::kStopping;) {
    for (int a = 0; a < kAxes; ++a) before[static_cast<size_t>(a)] = interp.position(a).raw();
    state = interp.Tick(out);
    ++ticks;
    if (ticks > t_expected) {
      ADD_FAILURE() << "still stopping after " << ticks << " ticks, T = " << t_expected;
      return ticks;
    }
    for (int a = 0; a < kAxes; ++a) {
      const size_t i = static_cast<size_t>(a);
      const int64_t s = interp.position(a).raw() - before[i];
      if (Abs(s) > Abs(previous[i]) || (s > 0 && s0[i] < 0) || (s < 0 && s0[i] > 0) ||
          (a_max[i] > 0 && Abs(previous[i] - s) > a_max[i])) {
        ADD_FAILURE() << "axis " << a << " tick " << ticks << ": step " << s << " after " << previous[i] << ", a_max "
                      << a_max[i];
        return ticks;
      }
      previous[i] = s;
    }
  }
  EXPECT_EQ(ticks, t_expected);
  EXPECT_EQ(interp.state(), RunState::kStopped);
  for (int a = 0; a < kAxes; ++a) {
    const size_t i = static_cast<size_t>(a);
    if (a_max[i] > 0) {
      EXPECT_LE(Abs(previous[i]), a_max[i]) << "axis " << a << ": the last fall to rest";
    }
    EXPECT_EQ(interp.position(a), published[a]) << "axis " << a;
  }
  return ticks;
}

// Pushes one segment of constant steps v and runs it a few ticks: the state a stop starts from.
void MoveAtConstantSteps(Interp& interp, const std::vector<int64_t>& v) {
  testing::ResetAt(interp, {0, 0, 0, 0});
  Segment<kAxes> s;
  s.ticks = 100;
  s.axis_count = kAxes;
  for (int a = 0; a < kAxes; ++a) {
    s.axes[a] = *AxisCubic::FromDifferences(interp.producer_end(a), v[static_cast<size_t>(a)], 0, 0, 100);
  }
  ASSERT_TRUE(interp.TryPush(s).ok());
  AxisSetpoint out[kAxes];
  for (int k = 0; k < 3; ++k) interp.Tick(out);
}

// Issue 16 item 21: limits below the old floor of 2^16 raw (1.5e-5 counts/tick^2: the camera
// slider's pan axis at 50 kHz is 61,847 raw, at 1 MHz 155) stop under control, down to 1 raw.
TEST(InterpolatorStop, AnyLimitTheFormatCarriesStopsWithinIt) {
  std::mt19937_64 rng(61007);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<int64_t> v(kAxes), a_max(kAxes);
    const int64_t a_base = 1 + static_cast<int64_t>(rng() % (trial % 2 == 0 ? 70000 : 300));
    const uint64_t t = 1 + rng() % 20000;  // the limiting axis's stop
    for (int a = 0; a < kAxes; ++a) {
      const size_t i = static_cast<size_t>(a);
      a_max[i] = a_base * (1 + static_cast<int64_t>(rng() % 4));
      const int64_t magnitude = static_cast<int64_t>(rng() % (t * static_cast<uint64_t>(a_base) + 1));
      v[i] = rng() % 2 == 0 ? magnitude : -magnitude;
    }
    v[static_cast<size_t>(trial % kAxes)] = static_cast<int64_t>(t) * a_max[static_cast<size_t>(trial % kAxes)];
    if (trial % 7 == 3) a_max[1] = 0;  // an axis without a limit follows the others
    Interp interp;
    ASSERT_NO_FATAL_FAILURE(MoveAtConstantSteps(interp, v));
    std::vector<AccelQ32_32> limits(kAxes);
    for (int a = 0; a < kAxes; ++a) limits[static_cast<size_t>(a)] = AccelQ32_32::FromRaw(a_max[static_cast<size_t>(a)]);
    ASSERT_EQ(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())), Status::Ok());
    ExpectStopWithinLimits(interp, v, a_max);
    if (::testing::Test::HasFailure()) FAIL() << "trial " << trial;
  }
}

TEST(InterpolatorStop, LongerThanOneSegmentStillKeepsTheLimit) {
  // 100 counts per tick against 2^16 raw: 100 * 2^16 ticks (6.6 s at 1 MHz), past kMaxSegmentTicks.
  Interp interp;
  const std::vector<int64_t> v = {int64_t{100} << 32, -(int64_t{37} << 32), int64_t{3} << 20, 0};
  ASSERT_NO_FATAL_FAILURE(MoveAtConstantSteps(interp, v));
  const std::vector<int64_t> a_max(kAxes, int64_t{1} << 16);
  std::vector<AccelQ32_32> limits(kAxes, AccelQ32_32::FromRaw(int64_t{1} << 16));
  ASSERT_EQ(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())), Status::Ok());
  EXPECT_EQ(ExpectStopWithinLimits(interp, v, a_max), uint64_t{100} << 16);
}

TEST(InterpolatorStop, StopThatWouldLeaveThePositionRangeHoldsAtOnce) {
  Interp interp;
  const int64_t near_top = kMaxPositionRaw - (int64_t{200} << 32);
  testing::ResetAt(interp, {near_top, 0, 0, 0});
  Segment<kAxes> s;
  s.ticks = 1;
  s.axis_count = kAxes;
  s.axes[0] = *AxisCubic::FromDifferences(interp.producer_end(0), int64_t{100} << 32, 0, 0, 1);
  for (int a = 1; a < kAxes; ++a) s.axes[a] = *AxisCubic::FromDifferences(interp.producer_end(a), 0, 0, 0, 1);
  ASSERT_TRUE(interp.TryPush(s).ok());
  AxisSetpoint out[kAxes];
  interp.Tick(out);
  std::vector<AccelQ32_32> limits(kAxes, AccelQ32_32::FromRaw(int64_t{1} << 30));  // 400 ticks, 20,000 counts
  EXPECT_EQ(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())), Status::Overflow());
  EXPECT_EQ(interp.state(), RunState::kStopped);
  EXPECT_EQ(interp.Tick(out), RunState::kStopped);
  EXPECT_EQ(interp.position(0).raw(), near_top + (int64_t{100} << 32));
  EXPECT_EQ(out[0].velocity.raw(), 0);
}

TEST(InterpolatorStop, HoldNowIsImmediate) {
  std::mt19937_64 rng(61005);
  Interp interp;
  testing::ResetAt(interp, {0, 0, 0, 0});
  RunFor(interp, rng, 300, false);
  const int64_t here = interp.position(1).raw();
  interp.HoldNow();
  EXPECT_TRUE(interp.stop_requested());
  AxisSetpoint out[kAxes];
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(interp.Tick(out), RunState::kStopped);
    EXPECT_EQ(interp.position(1).raw(), here);
    EXPECT_EQ(out[1].velocity.raw(), 0);
  }
}

// The producer's side: refused until acknowledged, told the rest position, then runs again.
TEST(InterpolatorStop, ProducerAcknowledgesAndResumesFromRest) {
  std::mt19937_64 rng(61006);
  Interp interp;
  testing::ResetAt(interp, {0, 0, 0, 0});
  PositionQ32_32 rest[kAxes];
  EXPECT_EQ(interp.AcknowledgeStop(Span<PositionQ32_32>(rest, kAxes)), Status::Empty());
  RunFor(interp, rng, 200, false);
  // Fill the queue up, so the stop has something to discard.
  while (interp.free_slots() > 0) ASSERT_TRUE(interp.TryPush(testing::RandomChainedSegment(interp, rng, 50, false)).ok());
  std::vector<AccelQ32_32> limits(kAxes, AccelQ32_32::FromRaw(int64_t{1} << 27));
  ASSERT_TRUE(interp.RequestStop(Span<const AccelQ32_32>(limits.data(), limits.size())).ok());
  EXPECT_EQ(interp.free_slots(), Interp::kQueueCapacity);
  EXPECT_TRUE(interp.stop_requested());
  const Segment<kAxes> stale = testing::RandomChainedSegment(interp, rng, 10, false);
  EXPECT_EQ(interp.TryPush(stale), Status::Unavailable());
  EXPECT_EQ(interp.AcknowledgeStop(Span<PositionQ32_32>(rest, 3)), Status::InvalidArgument());
  // The rest position is known as soon as the stop is requested, before the axes get there.
  ASSERT_TRUE(interp.AcknowledgeStop(Span<PositionQ32_32>(rest, kAxes)).ok());
  EXPECT_FALSE(interp.stop_requested());
  EXPECT_EQ(interp.AcknowledgeStop(Span<PositionQ32_32>(rest, kAxes)), Status::Empty());
  for (int a = 0; a < kAxes; ++a) EXPECT_EQ(interp.producer_end(a), rest[a]);
  // A new plan from the rest position waits for the stop to finish, then runs.
  Segment<kAxes> resume = testing::RandomChainedSegment(interp, rng, 30, false);
  resume.tag = 7;
  ASSERT_TRUE(interp.TryPush(resume).ok());
  RunStop(interp, 100000);
  for (int a = 0; a < kAxes; ++a) EXPECT_EQ(interp.position(a), rest[a]);
  AxisSetpoint out[kAxes];
  EXPECT_EQ(interp.Tick(out), RunState::kMoving);
  EXPECT_EQ(interp.tag(), 7u);
  EXPECT_EQ(out[0].position, *resume.axes[0].SetpointAt(1));
}

// A push begun before a stop may land after it (the consumer's discard came between the
// producer's check and its commit): it is never run, whether the consumer ticks before the
// producer acknowledges the stop or after; the first segment pushed after the acknowledgement runs.
TEST(InterpolatorStop, APushBegunBeforeAStopNeverRunsWhereverItLands) {
  for (const bool tick_before_acknowledging : {true, false}) {
    std::mt19937_64 rng(61007);
    Interp interp;
    testing::ResetAt(interp, {0, 0, 0, 0});
    RunFor(interp, rng, 200, false);
    AxisSetpoint out[kAxes];
    while (interp.free_slots() < 2) ASSERT_EQ(interp.Tick(out), RunState::kMoving);
    const Segment<kAxes> in_flight = testing::RandomChainedSegment(interp, rng, 40, false);
    ASSERT_TRUE(interp.BeginPush().ok());
    for (int a = 0; a < kAxes; ++a) ASSERT_TRUE(interp.PushAxis(in_flight.axes[a]).ok());
    interp.HoldNow();  // two stops while the push is in flight
    interp.HoldNow();
    const int64_t here = interp.position(0).raw();
    ASSERT_TRUE(interp.CommitPush(99, false).ok());  // lands after the stops' discards
    if (tick_before_acknowledging) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(interp.Tick(out), RunState::kStopped);
        EXPECT_EQ(interp.position(0).raw(), here);
      }
    }
    PositionQ32_32 rest[kAxes];
    ASSERT_TRUE(interp.AcknowledgeStop(Span<PositionQ32_32>(rest, kAxes)).ok());
    EXPECT_EQ(rest[0].raw(), here);
    Segment<kAxes> resume = testing::RandomChainedSegment(interp, rng, 30, false);
    resume.tag = 7;
    ASSERT_TRUE(interp.TryPush(resume).ok());
    EXPECT_EQ(interp.Tick(out), RunState::kMoving) << tick_before_acknowledging;
    EXPECT_EQ(interp.tag(), 7u);
    EXPECT_EQ(out[0].position, *resume.axes[0].SetpointAt(1));
  }
}

}  // namespace
}  // namespace glidepath
