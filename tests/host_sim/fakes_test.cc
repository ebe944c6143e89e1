// Tests of the fake devices: clocks, GPIO lines, the servo plant and drive, the stepper.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/fakes/fake_gpio.h"
#include "glidepath/host/fakes/fake_servo_drive.h"
#include "glidepath/host/fakes/fake_stepper.h"
#include "glidepath/host/fakes/realtime_clock.h"
#include "glidepath/host/fakes/servo_plant.h"
#include "glidepath/host/fakes/tick_time.h"
#include "glidepath/devices/step_dir.h"

namespace glidepath::host {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(TickTime, ExactNanosecondsAtAnyRate) {
  EXPECT_EQ(TickInstantNs(1500, 1000), 1500000000);
  EXPECT_EQ(TickInstantNs(1, 3), 333333333);
  EXPECT_EQ(TickInstantNs(3, 3), 1000000000);
  EXPECT_EQ(TickInstantNs(7, 20000), 350000);
  // An hour at 20 kHz, with no drift.
  EXPECT_EQ(TickInstantNs(3600ull * 20000, 20000), 3600ll * 1000000000);
}

TEST(FakeClock, AdvancesVirtualTimeAndRefusesToGoBack) {
  FakeClock clock(1000);
  ASSERT_TRUE(clock.WaitForTick(0).ok());
  ASSERT_TRUE(clock.WaitForTick(250).ok());
  EXPECT_EQ(clock.now_ns(), 250000000);
  EXPECT_EQ(clock.current_tick(), 250u);
  EXPECT_EQ(clock.WaitForTick(249).code(), StatusCode::kInvalidArgument);
  clock.FailFrom(300);
  EXPECT_TRUE(clock.WaitForTick(299).ok());
  EXPECT_EQ(clock.WaitForTick(300).code(), StatusCode::kUnavailable);
}

TEST(RealtimeClock, SummarizesLatenessByNearestRank) {
  std::vector<int64_t> samples;
  for (int i = 100; i >= 1; --i) samples.push_back(i * 1000);
  const JitterReport report = SummarizeLateness(samples, 3);
  EXPECT_EQ(report.ticks, 100u);
  EXPECT_EQ(report.overruns, 3u);
  EXPECT_EQ(report.min_ns, 1000);
  EXPECT_EQ(report.median_ns, 50000);
  EXPECT_EQ(report.p99_ns, 99000);
  EXPECT_EQ(report.max_ns, 100000);
  EXPECT_EQ(SummarizeLateness({}, 0).ticks, 0u);
}

TEST(RealtimeClock, SleepsToAbsoluteDeadlinesAndCountsOverruns) {
  RealtimeClock clock(1000, 64);
  const auto start = std::chrono::steady_clock::now();
  for (uint64_t tick = 0; tick < 40; ++tick) ASSERT_TRUE(clock.WaitForTick(tick).ok());
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(waited, 0.039);  // 39 periods after the first tick, however late each one woke
  JitterReport report = clock.Report();
  EXPECT_EQ(report.ticks, 40u);
  EXPECT_GE(report.min_ns, 0);
  EXPECT_LE(report.min_ns, report.median_ns);
  EXPECT_LE(report.p99_ns, report.max_ns);

  // A loop that works 3 ms per 1 ms tick finds its deadlines already past.
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  ASSERT_TRUE(clock.WaitForTick(40).ok());
  EXPECT_GE(clock.Report().overruns, 1u);
  EXPECT_EQ(clock.WaitForTick(39).code(), StatusCode::kInvalidArgument);
}

TEST(FakeGpio, OutputLevelsEdgesAndActiveLow) {
  FakeGpioBank bank;
  FakeOutputLine& enable = bank.AddOutput("enable", /*active_low=*/true);
  EXPECT_EQ(bank.output("enable"), &enable);
  EXPECT_EQ(bank.output("nope"), nullptr);
  EXPECT_TRUE(enable.physical_level());  // inactive, active-low: high
  bank.set_time_ns(5);
  ASSERT_TRUE(enable.Set(true).ok());
  EXPECT_TRUE(enable.active());
  EXPECT_FALSE(enable.physical_level());
  ASSERT_TRUE(enable.Set(true).ok());  // no change, no edge
  bank.set_time_ns(9);
  ASSERT_TRUE(enable.Set(false).ok());
  ASSERT_EQ(enable.edges().size(), 2u);
  EXPECT_EQ(enable.edges()[0].time_ns, 5);
  EXPECT_TRUE(enable.edges()[0].active);
  EXPECT_EQ(enable.edges()[1].time_ns, 9);
  EXPECT_EQ(enable.activations(), 1u);
  EXPECT_EQ(enable.deactivations(), 1u);
  int heard = 0;
  enable.set_listener([&](bool) { ++heard; });
  enable.FailWrites(true);
  EXPECT_EQ(enable.Set(true).code(), StatusCode::kUnavailable);
  EXPECT_FALSE(enable.active());
  enable.FailWrites(false);
  ASSERT_TRUE(enable.Set(true).ok());
  EXPECT_EQ(heard, 1);
}

TEST(FakeGpio, InputsAreDrivenByTheTest) {
  FakeGpioBank bank;
  FakeInputLine& estop = bank.AddInput("estop", /*active_low=*/true);
  Result<bool> level = estop.Read();
  ASSERT_TRUE(level.ok());
  EXPECT_TRUE(*level);  // physical low on an active-low line reads active
  estop.SetPhysicalLevel(true);
  EXPECT_FALSE(*estop.Read());
  estop.SetActive(true);
  EXPECT_TRUE(*estop.Read());
  estop.FailReads(true);
  EXPECT_EQ(estop.Read().status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(estop.reads(), 4u);
}

// The settings' second-order response, checked against the closed forms.
TEST(ServoPlant, StepOvershootIsTheSecondOrderOne) {
  for (double zeta : {0.3, 0.5, 0.7}) {
    ServoSettings settings;
    settings.natural_hz = 20.0;
    settings.damping = zeta;
    ServoPlant plant(settings, 1000);
    plant.Reset(0.0);
    double peak = 0.0;
    for (int i = 0; i < 1000; ++i) {
      plant.AdvanceTick(1000.0, 0.0);
      peak = std::max(peak, plant.position());
    }
    const double overshoot = std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta));
    EXPECT_NEAR(peak, 1000.0 * (1.0 + overshoot), 1e-3 * 1000.0) << "zeta " << zeta;
    EXPECT_NEAR(plant.position(), 1000.0, 1e-3);
  }
}

TEST(ServoPlant, ConstantAccelerationLagsByAOverWnSquared) {
  ServoSettings settings;
  settings.natural_hz = 25.0;
  settings.damping = 0.7;
  const uint32_t hz = 2000;
  ServoPlant plant(settings, hz);
  plant.Reset(0.0);
  const double a = 50000.0;  // counts/s^2
  double error = 0.0;
  for (uint32_t i = 0; i < hz; ++i) {
    const double t = static_cast<double>(i) / hz;
    plant.AdvanceTick(0.5 * a * t * t, a * t);
    const double t1 = static_cast<double>(i + 1) / hz;
    error = 0.5 * a * t1 * t1 - plant.position();
  }
  EXPECT_NEAR(error, SteadyFollowingError(settings, a), 0.01 * SteadyFollowingError(settings, a) + 0.1);
}

TEST(ServoPlant, LimitsHoldAndAreCounted) {
  ServoSettings settings;
  settings.natural_hz = 30.0;
  settings.velocity_limit = 2000.0;
  settings.acceleration_limit = 20000.0;
  ServoPlant plant(settings, 1000);
  plant.Reset(0.0);
  double v_peak = 0.0;
  double a_peak = 0.0;
  for (int i = 0; i < 2000; ++i) {
    plant.AdvanceTick(1000.0, 0.0);
    v_peak = std::max(v_peak, std::fabs(plant.velocity()));
    a_peak = std::max(a_peak, std::fabs(plant.acceleration()));
  }
  EXPECT_LE(v_peak, 2000.0);
  EXPECT_GT(v_peak, 1999.0);
  EXPECT_LE(a_peak, 20000.0 * (1 + 1e-12));
  EXPECT_GT(plant.saturated_ticks(), 0u);
  EXPECT_NEAR(plant.position(), 1000.0, 1.0);
}

TEST(ServoPlant, SameInputsSameBits) {
  ServoSettings settings;
  settings.acceleration_limit = 1e5;
  auto run = [&] {
    ServoPlant plant(settings, 1000);
    plant.Reset(3.0);
    for (int i = 0; i < 3000; ++i) plant.AdvanceTick(std::sin(i * 0.01) * 500.0, std::cos(i * 0.01) * 5000.0);
    return plant.position();
  };
  const double a = run();
  const double b = run();
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

// A rounded setpoint stream from a smooth move through the drive, with the feed-forward as the
// forward difference or as the derivative: the error stays within what the settings predict
// and reaches a good part of the constant-acceleration lag.
TEST(FakeServoDrive, FollowingErrorWithinPrediction) {
  for (bool derivative : {false, true})
  for (double zeta : {0.5, 0.7, 1.0}) {
    ServoSettings settings;
    settings.natural_hz = 25.0;
    settings.damping = zeta;
    const uint32_t hz = 1000;
    FakeServoDrive drive("x", settings, hz);
    drive.PowerUp(0.0);
    // Accelerate at a for 0.5 s, cruise 0.5 s, decelerate 0.5 s: positions in counts.
    const double a = 100000.0;
    auto p = [&](double t) {
      const double t1 = 0.5, v = a * t1;
      if (t <= t1) return 0.5 * a * t * t;
      if (t <= 2 * t1) return 0.5 * a * t1 * t1 + v * (t - t1);
      const double td = std::min(t, 3 * t1) - 2 * t1;
      return 0.5 * a * t1 * t1 + v * t1 + v * td - 0.5 * a * td * td;
    };
    double worst = 0.0;
    for (int i = 0; i <= 2 * static_cast<int>(hz); ++i) {
      const double t = static_cast<double>(i) / hz;
      AxisSetpoint sp;
      sp.position = static_cast<int32_t>(std::lround(p(t)));
      const double ff = derivative ? (p(t + 1e-7) - p(t - 1e-7)) / 2e-7 / hz : p(t + 1.0 / hz) - p(t);
      sp.velocity = VelocityQ16_16::FromRaw(static_cast<int32_t>(std::lround(ff * 65536.0)));
      ASSERT_TRUE(drive.Write(i, Span<const AxisSetpoint>(&sp, 1)).ok());
      worst = std::max(worst, std::fabs(drive.following_error()));
      drive.AdvanceTick();
    }
    EXPECT_EQ(drive.saturated_ticks(), 0u);
    EXPECT_LE(worst, PredictedMaxFollowingError(settings, hz, a)) << "zeta " << zeta << " " << derivative;
    EXPECT_GE(worst, 0.9 * SteadyFollowingError(settings, a)) << "zeta " << zeta;
    EXPECT_EQ(drive.max_following_error(), worst);
  }
}

TEST(FakeServoDrive, RefusesWrongAxisCountAndReportsFaults) {
  ServoSettings settings;
  settings.following_error_limit = 50.0;
  FakeServoDrive drive("pan", settings, 1000);
  drive.PowerUp(0.0);
  AxisSetpoint two[2];
  EXPECT_EQ(drive.Write(0, Span<const AxisSetpoint>(two, 2)).code(), StatusCode::kInvalidArgument);
  AxisSetpoint far;
  far.position = 51;
  EXPECT_EQ(drive.Write(0, Span<const AxisSetpoint>(&far, 1)).code(), StatusCode::kUnavailable);
  EXPECT_EQ(drive.fault(), "following error 51 counts exceeds the drive's limit 50 counts");
  // A tiny limit is said as it is (it used to read "exceeds the drive's limit 0.0").
  settings.following_error_limit = 0.004;
  FakeServoDrive stiff("pan", settings, 1000);
  stiff.PowerUp(0.0);
  AxisSetpoint one;
  one.position = 1;
  EXPECT_EQ(stiff.Write(0, Span<const AxisSetpoint>(&one, 1)).code(), StatusCode::kUnavailable);
  EXPECT_EQ(stiff.fault(), "following error 1 counts exceeds the drive's limit 0.004 counts");

  FakeServoDrive dead("tilt", ServoSettings{}, 1000);
  AxisSetpoint zero;
  ASSERT_TRUE(dead.Write(0, Span<const AxisSetpoint>(&zero, 1)).ok());
  dead.StopAnswering();
  EXPECT_EQ(dead.Write(1, Span<const AxisSetpoint>(&zero, 1)).code(), StatusCode::kUnavailable);
  EXPECT_EQ(dead.fault(), "stopped answering (timeout)");
  FakeServoDrive alarmed("tilt", ServoSettings{}, 1000);
  alarmed.RaiseFault("E.21 overcurrent");
  EXPECT_EQ(alarmed.Write(0, Span<const AxisSetpoint>(&zero, 1)).code(), StatusCode::kUnavailable);
  EXPECT_EQ(alarmed.fault(), "reports a fault: E.21 overcurrent");
}

TEST(FakeStepper, CountsEveryStepOfARandomStream) {
  FakeGpioBank bank;
  FakeOutputLine& step = bank.AddOutput("step");
  FakeOutputLine& dir = bank.AddOutput("dir");
  FakeStepper stepper("slide", step, dir, StepperSettings{}, 1000);
  const StepDirLines lines{&step, &dir};
  StepDirSink<1> output(Span<const StepDirLines>(&lines, 1));
  ASSERT_TRUE(output.SetPosition(0, -7).ok());
  stepper.PowerUp(-7);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> change(-40, 40);
  int32_t setpoint = -7;
  uint64_t path = 0;
  for (uint64_t tick = 0; tick < 5000; ++tick) {
    const int delta = change(rng);
    setpoint += delta;
    path += static_cast<uint64_t>(std::abs(delta));
    AxisSetpoint sp;
    sp.position = setpoint;
    ASSERT_TRUE(output.Write(tick, Span<const AxisSetpoint>(&sp, 1)).ok());
    stepper.EndTick(tick);
    ASSERT_EQ(stepper.position(), setpoint) << "tick " << tick;
  }
  EXPECT_EQ(stepper.forward_steps() + stepper.backward_steps(), path);
  EXPECT_EQ(step.activations(), path);
  EXPECT_FALSE(stepper.violated()) << stepper.violation();
  EXPECT_LE(stepper.peak_step_hz(), 40000.0);
  EXPECT_GE(stepper.peak_step_hz(), 35000.0);
}

TEST(FakeStepper, FlagsTooFastAndBadDirectionTiming) {
  FakeGpioBank bank;
  FakeOutputLine& step = bank.AddOutput("step");
  FakeOutputLine& dir = bank.AddOutput("dir");
  StepperSettings settings;
  settings.max_step_hz = 20000.0;
  FakeStepper stepper("slide", step, dir, settings, 1000);
  const StepDirLines lines{&step, &dir};
  StepDirSink<1> output(Span<const StepDirLines>(&lines, 1));
  AxisSetpoint sp;
  sp.position = 20;
  ASSERT_TRUE(output.Write(0, Span<const AxisSetpoint>(&sp, 1)).ok());
  stepper.EndTick(0);
  EXPECT_FALSE(stepper.violated());
  sp.position = 41;
  ASSERT_TRUE(output.Write(1, Span<const AxisSetpoint>(&sp, 1)).ok());
  stepper.EndTick(1);
  ASSERT_TRUE(stepper.violated());
  EXPECT_EQ(stepper.violation(), "21 steps in tick 1 is 21000 steps/s, above the stepper's 20000 steps/s");

  FakeStepper other("pan", bank.AddOutput("step2"), bank.AddOutput("dir2"), StepperSettings{}, 1000);
  ASSERT_TRUE(bank.output("step2")->Set(true).ok());
  ASSERT_TRUE(bank.output("dir2")->Set(true).ok());
  EXPECT_EQ(other.violation(), "direction changed while the step line was active");
}

}  // namespace
}  // namespace glidepath::host
