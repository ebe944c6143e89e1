// Tests of the simulation loop against synthetic sources: runs, faults, stops, steps, bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/fakes/realtime_clock.h"
#include "glidepath/host/sim/simulation.h"
#include "synthetic_program.h"

namespace glidepath::host {
namespace {

using synthetic::CameraSlider;
using synthetic::Synthetic;

// Keeps every row, for the checks.
class MemoryTrace final : public TraceSink {
 public:
  void Row(const TraceRow& row) override { rows.push_back(row); }
  std::vector<TraceRow> rows;
};

PlantConfig Servos(size_t axes) {
  PlantConfig plants;
  plants.axes.resize(axes);
  return plants;
}

Fault MakeFault(FaultType type, double at_s, uint32_t hz, int axis = -1, double duration_s = 0.0) {
  Fault f;
  f.type = type;
  f.at_s = at_s;
  f.at_tick = static_cast<uint64_t>(std::llround(at_s * hz));
  f.axis = axis;
  f.duration_s = duration_s;
  f.duration_ticks = static_cast<uint64_t>(std::llround(duration_s * hz));
  f.message = "E.21 overcurrent";
  return f;
}

struct SimRun {
  SimReport report;
  MemoryTrace trace;
};

SimRun Simulate(const Synthetic& s, const PlantConfig& plants, const std::vector<Fault>& faults,
             TickSource* source_override = nullptr, TickClock* clock_override = nullptr) {
  SimRun run;
  auto source = s.Source();
  FakeClock clock(s.program.tick_hz);
  SimRig rig(s.program, plants);
  SimRunOptions options;
  options.sinks.push_back(&run.trace);
  run.report = RunSimulation(s.program, faults, source_override ? *source_override : *source,
                             clock_override ? *clock_override : clock, rig, options);
  return run;
}

TEST(SimLoop, CompletesTheProgramWithTriggersDwellsAndBoundedError) {
  const Synthetic s = CameraSlider();
  const PlantConfig plants = Servos(3);
  const SimRun run = Simulate(s, plants, {});
  EXPECT_EQ(run.report.outcome, SimOutcome::kCompleted) << run.report.message;
  EXPECT_EQ(run.report.ticks, s.program.program_ticks);
  ASSERT_EQ(run.trace.rows.size(), s.program.program_ticks);
  EXPECT_EQ(run.report.trigger_pulses, 3u);
  ASSERT_EQ(run.report.dwells.size(), 3u);
  EXPECT_EQ(run.report.dwells[0].first, s.moves[0].end_tick + 1);
  EXPECT_EQ(run.report.dwells[0].last, s.moves[0].dwell_end_tick);
  // The trigger is on for the first 50 ticks of each dwell.
  for (const SimMove& m : s.moves) {
    EXPECT_FALSE(run.trace.rows[m.end_tick].trigger);
    EXPECT_TRUE(run.trace.rows[m.end_tick + 1].trigger);
    EXPECT_TRUE(run.trace.rows[m.end_tick + 50].trigger);
    EXPECT_FALSE(run.trace.rows[m.end_tick + 51].trigger);
    EXPECT_TRUE(run.trace.rows[m.end_tick + 51].dwell);
  }
  for (size_t i = 0; i < 3; ++i) {
    const double bound = PredictedMaxFollowingError(plants.axes[i].servo, s.program.tick_hz, s.peak_acceleration[i]);
    const double steady = SteadyFollowingError(plants.axes[i].servo, s.peak_acceleration[i]);
    EXPECT_LE(run.report.axes[i].max_following_error, bound) << s.program.axes[i].name;
    EXPECT_GE(run.report.axes[i].max_following_error, 0.8 * steady) << s.program.axes[i].name;
    EXPECT_EQ(run.report.axes[i].saturated_ticks, 0u);
    EXPECT_EQ(run.trace.rows.back().axes[i].setpoint, std::lround(s.samples[s.samples.size() - 3 + i]));
  }
}

TEST(SimLoop, StepperAxisGetsEveryStepOfTheSetpointStream) {
  const Synthetic s = CameraSlider(2000);
  PlantConfig plants = Servos(3);
  plants.axes[0].stepper = true;
  plants.axes[2].stepper = true;
  auto source = s.Source();
  FakeClock clock(s.program.tick_hz);
  SimRig rig(s.program, plants);
  MemoryTrace trace;
  SimRunOptions options;
  options.sinks.push_back(&trace);
  const SimReport report = RunSimulation(s.program, {}, *source, clock, rig, options);
  ASSERT_EQ(report.outcome, SimOutcome::kCompleted) << report.message;
  for (size_t i : {size_t{0}, size_t{2}}) {
    const AxisRunSummary& a = report.axes[i];
    EXPECT_EQ(static_cast<int64_t>(a.forward_steps) - static_cast<int64_t>(a.backward_steps), a.net_setpoint_change);
    EXPECT_EQ(a.forward_steps + a.backward_steps, a.setpoint_path_counts);
    EXPECT_GT(a.setpoint_path_counts, 0u);
    EXPECT_EQ(rig.stepper(i)->position(), trace.rows.back().axes[i].setpoint);
    for (const TraceRow& row : trace.rows) ASSERT_EQ(row.axes[i].following_error, 0.0) << "tick " << row.tick;
    // The peak step rate is the stream's largest change per tick, at 2 kHz.
    EXPECT_LE(a.peak_step_hz, std::ceil(s.peak_velocity[i] / 2000.0 + 1.0) * 2000.0);
  }
  EXPECT_EQ(rig.gpio().output("step.slide")->activations(), report.axes[0].setpoint_path_counts);
  EXPECT_EQ(rig.step_output(0)->position(0), trace.rows.back().axes[0].setpoint);
}

// Every axis stops within its a_max and all together: the axis that needs longest stops over
// exactly v^2 / (2 a), the shortest stop its a_max allows; the others, slowed down to arrive at
// the same moment, over v T / 2 >= v^2 / (2 a); no setpoint change above one tick at v_max.
void ExpectControlledStop(const Synthetic& s, const SimReport& report, const std::vector<TraceRow>& rows) {
  ASSERT_TRUE(report.stop.has_value());
  const StopReport& stop = *report.stop;
  EXPECT_GT(stop.rest_tick, stop.request_tick);
  double longest_s = 0.0;
  size_t limiting = 0;
  for (size_t i = 0; i < s.program.axes.size(); ++i) {
    const AxisStop& a = stop.axes[i];
    const double stop_s = std::fabs(a.velocity_at_request) / *s.program.axes[i].a_max;
    if (stop_s > longest_s) {
      longest_s = stop_s;
      limiting = i;
    }
    const double count = 1.0 / s.program.axes[i].counts_per_unit;
    EXPECT_GE(a.distance, a.bound_distance - 1.5 * count) << s.program.axes[i].name;
    EXPECT_LE(a.max_step_counts, a.step_bound_counts + 1.0) << s.program.axes[i].name;
    EXPECT_EQ(a.rest_counts, rows.back().axes[i].setpoint);
  }
  const AxisStop& lim = stop.axes[limiting];
  EXPECT_GT(lim.velocity_at_request, 0.0);
  EXPECT_NEAR(lim.distance, lim.bound_distance, 0.02 * lim.bound_distance + 1.5 / s.program.axes[limiting].counts_per_unit);
  const double stop_s = static_cast<double>(stop.rest_tick - stop.request_tick) / s.program.tick_hz;
  EXPECT_NEAR(stop_s, longest_s, 2.0 / s.program.tick_hz);
  for (size_t i = 0; i < s.program.axes.size(); ++i) {
    const AxisStop& a = stop.axes[i];
    EXPECT_NEAR(a.distance, std::fabs(a.velocity_at_request) * longest_s / 2.0,
                0.01 * a.distance + 1.5 / s.program.axes[i].counts_per_unit) << s.program.axes[i].name;
  }
  // Every setpoint after the request: acceleration (second difference) within a_max + rounding.
  for (size_t i = 0; i < s.program.axes.size(); ++i) {
    const double a_max_counts_per_tick2 = *s.program.axes[i].a_max * s.program.axes[i].counts_per_unit /
                                          (1.0 * s.program.tick_hz * s.program.tick_hz);
    for (uint64_t t = stop.request_tick + 1; t < rows.size(); ++t) {
      const double second = static_cast<double>(rows[t].axes[i].setpoint) - 2.0 * rows[t - 1].axes[i].setpoint +
                            rows[t - 2].axes[i].setpoint;
      ASSERT_LE(std::fabs(second), a_max_counts_per_tick2 + 2.0) << "tick " << t;
    }
  }
}

TEST(SimLoop, EstopBringsEveryAxisToAControlledStop) {
  const Synthetic s = CameraSlider();
  const SimRun run = Simulate(s, Servos(3), {MakeFault(FaultType::kEstop, 1.3, 1000)});
  ASSERT_EQ(run.report.outcome, SimOutcome::kStopped) << run.report.message;
  EXPECT_EQ(run.report.stop->cause, "e-stop");
  EXPECT_EQ(run.report.stop->request_tick, 1300u);
  ExpectControlledStop(s, run.report, run.trace.rows);
  EXPECT_NE(run.report.message.find("e-stop at 1.300 s: every axis at rest at"), std::string::npos)
      << run.report.message;
  EXPECT_NE(run.report.message.find("slide "), std::string::npos);
  EXPECT_EQ(run.trace.rows.back().state, SourceState::kStopped);
}

TEST(SimLoop, StepperStepsMatchTheStreamThroughUnderrunAndStop) {
  const Synthetic s = CameraSlider();
  PlantConfig plants = Servos(3);
  plants.axes[0].stepper = true;
  const SimRun run = Simulate(s, plants, {MakeFault(FaultType::kStarve, 0.8, 1000, -1, 0.4),
                                          MakeFault(FaultType::kEstop, 4.2, 1000)});
  ASSERT_EQ(run.report.outcome, SimOutcome::kStopped) << run.report.message;
  EXPECT_GT(run.report.underrun_ticks, 0u);
  const AxisRunSummary& slide = run.report.axes[0];
  EXPECT_EQ(static_cast<int64_t>(slide.forward_steps) - static_cast<int64_t>(slide.backward_steps),
            slide.net_setpoint_change);
  EXPECT_EQ(slide.forward_steps + slide.backward_steps, slide.setpoint_path_counts);
  EXPECT_EQ(run.report.stop->axes[0].rest_counts, run.trace.rows.back().axes[0].setpoint);
  for (const TraceRow& row : run.trace.rows) ASSERT_EQ(row.axes[0].following_error, 0.0) << "tick " << row.tick;
}

TEST(SimLoop, LimitSwitchStopsAndNamesTheAxis) {
  const Synthetic s = CameraSlider();
  const SimRun run = Simulate(s, Servos(3), {MakeFault(FaultType::kLimit, 4.0, 1000, 1)});
  ASSERT_EQ(run.report.outcome, SimOutcome::kStopped) << run.report.message;
  // The switch ahead of the axis (no "end" given): the one its setpoints move toward.
  const std::string& cause = run.report.stop->cause;
  EXPECT_TRUE(cause == "min limit switch on axis \"pan\"" || cause == "max limit switch on axis \"pan\"") << cause;
  ExpectControlledStop(s, run.report, run.trace.rows);
}

TEST(SimLoop, EstopDuringADwellIsAtRestAtOnce) {
  const Synthetic s = CameraSlider();
  const SimRun run = Simulate(s, Servos(3), {MakeFault(FaultType::kEstop, 2.8, 1000)});
  ASSERT_EQ(run.report.outcome, SimOutcome::kStopped) << run.report.message;
  EXPECT_EQ(run.report.stop->rest_tick, run.report.stop->request_tick);
  for (const AxisStop& a : run.report.stop->axes) EXPECT_EQ(a.distance, 0.0);
}

TEST(SimLoop, DeadDriveEndsTheRunWithAMessageNamingTheAxis) {
  const Synthetic s = CameraSlider();
  const SimRun run = Simulate(s, Servos(3), {MakeFault(FaultType::kDriveTimeout, 1.0, 1000, 2)});
  ASSERT_EQ(run.report.outcome, SimOutcome::kDriveFailed);
  EXPECT_NE(run.report.message.find("axis \"tilt\": drive stopped answering (timeout) at 1.000 s"), std::string::npos)
      << run.report.message;
  EXPECT_NE(run.report.message.find("the other axes came to a controlled stop"), std::string::npos);
  ExpectControlledStop(s, run.report, run.trace.rows);
  EXPECT_LT(run.report.ticks, 2000u);
}

TEST(SimLoop, DriveErrorCarriesTheDrivesOwnMessage) {
  const Synthetic s = CameraSlider();
  const SimRun run = Simulate(s, Servos(3), {MakeFault(FaultType::kDriveError, 0.5, 1000, 0)});
  ASSERT_EQ(run.report.outcome, SimOutcome::kDriveFailed);
  EXPECT_NE(run.report.message.find("axis \"slide\": drive reports a fault: E.21 overcurrent at 0.500 s"),
            std::string::npos)
      << run.report.message;
}

TEST(SimLoop, StarvedQueueUnderrunsHoldsAndResumes) {
  const Synthetic s = CameraSlider();
  const SimRun run = Simulate(s, Servos(3), {MakeFault(FaultType::kStarve, 1.0, 1000, -1, 0.3)});
  ASSERT_EQ(run.report.outcome, SimOutcome::kCompleted) << run.report.message;
  // 300 ticks without feeding; the queue, topped up to 50 ticks at tick 999, covers 49 of them.
  EXPECT_EQ(run.report.underrun_ticks, 251u);
  EXPECT_EQ(run.report.ticks, s.program.program_ticks + 251);
  EXPECT_NE(run.report.message.find("251 ticks underrun"), std::string::npos);
  // Holding: the setpoints do not move while underrun, and no step is larger than a tick at v_max.
  int32_t held = 0;
  bool seen = false;
  for (size_t t = 1; t < run.trace.rows.size(); ++t) {
    const TraceRow& row = run.trace.rows[t];
    if (row.state == SourceState::kUnderrun) {
      if (!seen) held = run.trace.rows[t - 1].axes[0].setpoint;
      seen = true;
      EXPECT_EQ(row.axes[0].setpoint, held);
      EXPECT_EQ(row.axes[0].feed_forward, 0.0);
    }
  }
  EXPECT_TRUE(seen);
  EXPECT_EQ(run.trace.rows.back().axes[0].setpoint, 900 * 80);
  bool begin = false, end = false;
  for (const SimEvent& e : run.report.events) {
    begin = begin || (e.kind == SimEvent::Kind::kUnderrunBegin && e.tick == 1049);
    end = end || (e.kind == SimEvent::Kind::kUnderrunEnd && e.tick == 1300);
  }
  EXPECT_TRUE(begin && end);
}

TEST(SimLoop, FollowingErrorTripIsADriveFailure) {
  const Synthetic s = CameraSlider();
  PlantConfig plants = Servos(3);
  plants.axes[0].servo.following_error_limit = 0.5;  // counts; the slide lags by about 0.9
  const SimRun run = Simulate(s, plants, {});
  ASSERT_EQ(run.report.outcome, SimOutcome::kDriveFailed);
  EXPECT_NE(run.report.message.find("axis \"slide\": drive following error"), std::string::npos)
      << run.report.message;
}

TEST(SimLoop, StepperDrivenTooFastStallsTheRun) {
  const Synthetic s = CameraSlider();
  PlantConfig plants = Servos(3);
  plants.axes[0].stepper = true;
  plants.axes[0].stepper_settings.max_step_hz = 5000.0;  // the slide needs about 18 000 steps/s
  const SimRun run = Simulate(s, plants, {});
  ASSERT_EQ(run.report.outcome, SimOutcome::kDriveFailed);
  EXPECT_NE(run.report.message.find("axis \"slide\": stepper fault: "), std::string::npos) << run.report.message;
  EXPECT_NE(run.report.message.find("above the stepper's 5000 steps/s"), std::string::npos);
}

TEST(SimLoop, DriveLimitsBelowTheProgramShowAsSaturationAndError) {
  const Synthetic s = CameraSlider();
  PlantConfig plants = Servos(3);
  plants.axes[0].servo.acceleration_limit = 0.5 * s.peak_acceleration[0];
  const SimRun run = Simulate(s, plants, {});
  ASSERT_EQ(run.report.outcome, SimOutcome::kCompleted);
  EXPECT_GT(run.report.axes[0].saturated_ticks, 0u);
  EXPECT_GT(run.report.axes[0].max_following_error,
            PredictedMaxFollowingError(plants.axes[0].servo, 1000, s.peak_acceleration[0]));
}

// A runtime that never finishes nor stops: the loop's bound ends the run.
class StuckSource final : public TickSource {
 public:
  size_t axis_count() const override { return 3; }
  uint64_t program_ticks() const override { return 100; }
  Result<TickStatus> Next(Span<AxisSetpoint> out) override {
    for (AxisSetpoint& a : out) a = AxisSetpoint{};
    TickStatus status;
    status.state = SourceState::kStopping;
    return status;
  }
  void SetFeeding(bool) override {}
  Status RequestStop() override { return Status::Ok(); }
  uint64_t underrun_ticks() const override { return 0; }
};

TEST(SimLoop, NoFaultLeavesTheRunHung) {
  const Synthetic s = CameraSlider();
  StuckSource stuck;
  const SimRun run = Simulate(s, Servos(3), {MakeFault(FaultType::kEstop, 0.01, 1000)}, &stuck);
  EXPECT_EQ(run.report.outcome, SimOutcome::kError);
  EXPECT_NE(run.report.message.find("did not finish within"), std::string::npos) << run.report.message;
  EXPECT_NE(run.report.message.find("stopping"), std::string::npos);
}

TEST(SimLoop, BrokenClockEndsTheRun) {
  const Synthetic s = CameraSlider();
  FakeClock clock(1000);
  clock.FailFrom(10);
  const SimRun run = Simulate(s, Servos(3), {}, nullptr, &clock);
  EXPECT_EQ(run.report.outcome, SimOutcome::kError);
  EXPECT_NE(run.report.message.find("the tick clock failed at tick 10"), std::string::npos);
}

TEST(SimLoop, UnreadableEstopInputStops) {
  const Synthetic s = CameraSlider();
  auto source = s.Source();
  FakeClock clock(1000);
  SimRig rig(s.program, Servos(3));
  rig.gpio().input("estop")->FailReads(true);
  const SimReport report = RunSimulation(s.program, {}, *source, clock, rig, SimRunOptions{});
  ASSERT_EQ(report.outcome, SimOutcome::kStopped);
  EXPECT_EQ(report.stop->cause, "e-stop input unreadable");
  // Enabled at the start, disabled once at rest.
  EXPECT_FALSE(rig.gpio().output("enable.slide")->active());
  EXPECT_EQ(rig.gpio().output("enable.slide")->activations(), 1u);
  EXPECT_EQ(rig.gpio().output("enable.slide")->deactivations(), 1u);
}

TEST(SimLoop, SameRunSameTrace) {
  const Synthetic s = CameraSlider();
  const std::vector<Fault> faults = {MakeFault(FaultType::kStarve, 0.7, 1000, -1, 0.2),
                                     MakeFault(FaultType::kEstop, 5.0, 1000)};
  const SimRun a = Simulate(s, Servos(3), faults);
  const SimRun b = Simulate(s, Servos(3), faults);
  ASSERT_EQ(a.trace.rows.size(), b.trace.rows.size());
  for (size_t t = 0; t < a.trace.rows.size(); ++t) {
    for (size_t i = 0; i < 3; ++i) {
      ASSERT_EQ(a.trace.rows[t].axes[i].setpoint, b.trace.rows[t].axes[i].setpoint);
      ASSERT_EQ(a.trace.rows[t].axes[i].actual, b.trace.rows[t].axes[i].actual);
    }
  }
}

}  // namespace
}  // namespace glidepath::host

namespace glidepath::host {
namespace {

// Two seconds at 1 kHz on the host clock: the same trace as in virtual time, and jitter figures
// (printed, not asserted: the machine is shared).
TEST(SimLoop, RealtimeRunMatchesVirtualTimeAndReportsJitter) {
  std::vector<SimAxis> axes = {SimAxis{"x", "mm", 100.0, 200.0, 2000.0}};
  const synthetic::Synthetic s =
      synthetic::MakeSynthetic(axes, {0.0}, {{{150.0}, 1.5, 0.5, 0.01}}, 1000);
  ASSERT_EQ(s.program.program_ticks, 2001u);
  const SimRun virtual_run = Simulate(s, Servos(1), {});
  RealtimeClock clock(1000, s.program.program_ticks);
  const SimRun real_run = Simulate(s, Servos(1), {}, nullptr, &clock);
  ASSERT_EQ(real_run.report.outcome, SimOutcome::kCompleted) << real_run.report.message;
  ASSERT_EQ(real_run.trace.rows.size(), virtual_run.trace.rows.size());
  for (size_t t = 0; t < real_run.trace.rows.size(); ++t) {
    ASSERT_EQ(real_run.trace.rows[t].axes[0].setpoint, virtual_run.trace.rows[t].axes[0].setpoint);
    ASSERT_EQ(real_run.trace.rows[t].axes[0].actual, virtual_run.trace.rows[t].axes[0].actual);
  }
  const JitterReport jitter = clock.Report();
  EXPECT_EQ(jitter.ticks, 2001u);
  std::printf("realtime 2 s at 1 kHz: lateness min %.1f us, median %.1f us, p99 %.1f us, max %.1f us, "
              "%llu overruns\n",
              jitter.min_ns / 1e3, jitter.median_ns / 1e3, jitter.p99_ns / 1e3, jitter.max_ns / 1e3,
              static_cast<unsigned long long>(jitter.overruns));
}

TEST(ProgressLine, ShowsTicksAndRateOnlyWhenEnabledAndAfterASecond) {
  char* text = nullptr;
  size_t size = 0;
  FILE* out = open_memstream(&text, &size);
  ASSERT_NE(out, nullptr);
  const auto start = ProgressLine::Clock::now();
  ProgressLine line(out, /*enabled=*/true, 1000);
  line.set_start(start);
  line.Refresh(100, start + std::chrono::milliseconds(500));  // under a second: nothing
  EXPECT_FALSE(line.shown());
  line.Refresh(500, start + std::chrono::seconds(2));
  EXPECT_TRUE(line.shown());
  line.Refresh(600, start + std::chrono::milliseconds(2100));  // within 200 ms of the last: nothing
  line.Finish();
  std::fclose(out);
  EXPECT_EQ(std::string(text, size), "\rsim: 500/1000 ticks (50%), 250 ticks/s\x1b[K\r\x1b[K");
  std::free(text);

  out = open_memstream(&text, &size);
  ProgressLine quiet(out, /*enabled=*/false, 1000);
  quiet.set_start(start);
  quiet.Refresh(500, start + std::chrono::seconds(5));
  quiet.Finish();
  std::fclose(out);
  EXPECT_EQ(size, 0u);
  std::free(text);
}

}  // namespace
}  // namespace glidepath::host
