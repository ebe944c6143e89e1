// RunOnHardware: the `glidepath run` loop over a rig: completion, e-stop, trigger, device failure.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "fake_modbus_drive.h"
#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/run/hardware_run.h"
#include "glidepath/host/sim/sampled_source.h"
#include "modbus_test_maps.h"

namespace glidepath::host {
namespace {

using drivers::testing::FakeModbusDrive;
using drivers::testing::FakeSlave;
using drivers::testing::FakeScript;
using drivers::testing::FakeFault;

constexpr uint32_t kTickHz = 1000;

// One axis from 0 to `distance` counts over `ticks` (a cosine blend), then a dwell with a trigger.
SampledSource Move(double distance, uint64_t ticks, uint64_t dwell_ticks) {
  std::vector<double> samples;
  for (uint64_t t = 0; t <= ticks + dwell_ticks; ++t) {
    const double phase = t >= ticks ? 1.0 : static_cast<double>(t) / static_cast<double>(ticks);
    samples.push_back(distance * (0.5 - 0.5 * std::cos(M_PI * phase)));
  }
  std::vector<SimMove> moves(1);
  moves[0].start_tick = 0;
  moves[0].end_tick = ticks;
  moves[0].dwell_end_tick = ticks + dwell_ticks;
  moves[0].trigger_pulse_s = 0.005;
  return SampledSource(1, std::move(samples), kTickHz, {2.0e6}, 8, moves);
}

// A rig of test doubles: records every write, an e-stop that presses at a tick, a trigger line.
class TestRig final : public drivers::HardwareRig, public SetpointSink {
 public:
  struct Line final : public DigitalInput, public DigitalOutput {
    bool level = false;
    std::vector<bool>* log = nullptr;
    Result<bool> Read() override { return level; }
    Status Set(bool active) override {
      level = active;
      if (log) log->push_back(active);
      return Status::Ok();
    }
  };

  Status Start(Span<const int32_t> start) override {
    started_at.assign(start.begin(), start.end());
    return Status::Ok();
  }
  SetpointSink& sink() override { return *this; }
  Status Write(uint64_t tick, Span<const AxisSetpoint> axes) override {
    if (tick == press_estop_at) estop_line.level = true;
    if (tick == fail_at) return Status::Unavailable();
    written.push_back(axes[0].position);
    return Status::Ok();
  }
  Status Finish() override {
    finished = true;
    return Status::Ok();
  }
  void Stop() override { stopped = true; }
  std::string error() const override { return "test drive: register 0 (target position): no answer"; }
  DigitalInput* estop() override { return &estop_line; }
  DigitalInput* limit_min(size_t) override { return &min_line; }
  DigitalInput* limit_max(size_t) override { return &max_line; }
  DigitalOutput* trigger() override { return &trigger_line; }

  uint64_t press_estop_at = UINT64_MAX;
  uint64_t fail_at = UINT64_MAX;
  std::vector<int32_t> started_at;
  std::vector<int32_t> written;
  std::vector<bool> trigger_log;
  bool finished = false, stopped = false;
  Line estop_line;
  Line trigger_line;
  Line min_line;
  Line max_line;
  TestRig() { trigger_line.log = &trigger_log; }
};

TEST(HardwareRun, CompletesWritesEveryTickPulsesTheTriggerAndStopsTheRig) {
  SampledSource source = Move(5000, 200, 20);
  FakeClock clock(kTickHz);
  TestRig rig;
  const HardwareRunReport report = RunOnHardware(source, clock, rig, {"slide"}, 5000);
  EXPECT_EQ(report.outcome, HardwareOutcome::kCompleted) << report.message;
  EXPECT_EQ(HardwareExitCode(report.outcome), 0);
  EXPECT_EQ(report.ticks, 221u);
  ASSERT_EQ(rig.written.size(), 221u);
  EXPECT_EQ(rig.started_at, std::vector<int32_t>{0});
  EXPECT_EQ(rig.written.back(), 5000);
  EXPECT_EQ(report.trigger_pulses, 1u);
  EXPECT_EQ(rig.trigger_log, (std::vector<bool>{true, false}));
  EXPECT_TRUE(rig.finished);
  EXPECT_TRUE(rig.stopped);
}

TEST(HardwareRun, AnEstopBringsTheAxesToAControlledStop) {
  SampledSource source = Move(50000, 400, 0);
  FakeClock clock(kTickHz);
  TestRig rig;
  rig.press_estop_at = 150;
  const HardwareRunReport report = RunOnHardware(source, clock, rig, {"slide"}, 5000);
  EXPECT_EQ(report.outcome, HardwareOutcome::kStopped) << report.message;
  EXPECT_EQ(HardwareExitCode(report.outcome), 3);
  EXPECT_EQ(report.stop_request_tick, 150u);
  EXPECT_EQ(report.message.rfind("e-stop at tick 150: the axes came to rest at tick ", 0), 0u) << report.message;
  // Continuous: the last setpoints creep to rest, short of the target.
  ASSERT_GE(rig.written.size(), 3u);
  EXPECT_LT(rig.written.back(), 50000);
  EXPECT_EQ(rig.written[rig.written.size() - 1], rig.written[rig.written.size() - 2]);
  EXPECT_TRUE(rig.stopped);
}

TEST(HardwareRun, ALimitSwitchCountsOnlyWhileTheAxisMovesTowardIt) {
  SampledSource source = Move(5000, 200, 0);
  FakeClock clock(kTickHz);
  TestRig rig;
  rig.min_line.level = true;  // homed onto its min switch: moving away is allowed
  const HardwareRunReport away = RunOnHardware(source, clock, rig, {"slide"}, 5000);
  EXPECT_EQ(away.outcome, HardwareOutcome::kCompleted) << away.message;

  SampledSource again = Move(5000, 200, 0);
  FakeClock clock2(kTickHz);
  TestRig toward;
  toward.max_line.level = true;  // the max switch is pressed: moving up runs into it
  const HardwareRunReport report = RunOnHardware(again, clock2, toward, {"slide"}, 5000);
  EXPECT_EQ(report.outcome, HardwareOutcome::kStopped);
  EXPECT_EQ(report.message.rfind("max limit switch of axis \"slide\" at tick ", 0), 0u) << report.message;
  EXPECT_LE(report.stop_request_tick, 2u) << report.message;  // the first tick that moves up
}

TEST(HardwareRun, ADeviceFailureEndsTheRunWithTheRigsMessage) {
  SampledSource source = Move(5000, 200, 0);
  FakeClock clock(kTickHz);
  TestRig rig;
  rig.fail_at = 77;
  const HardwareRunReport report = RunOnHardware(source, clock, rig, {"slide"}, 5000);
  EXPECT_EQ(report.outcome, HardwareOutcome::kDeviceFailed);
  EXPECT_EQ(HardwareExitCode(report.outcome), 4);
  EXPECT_EQ(report.message, "test drive: register 0 (target position): no answer");
  EXPECT_EQ(report.ticks, 77u);
  EXPECT_TRUE(rig.stopped);
  EXPECT_FALSE(rig.finished);
}

std::string WriteMap(const nlohmann::json& json) {
  const std::string path = ::testing::TempDir() + "/hardware_run_map.json";
  std::ofstream(path) << json.dump();
  return path;
}

TEST(HardwareRun, OverModbusTheDriveGetsTheStreamAndAKilledDriveStopsTheRun) {
  using drivers::testing::AxisJson;
  using drivers::testing::FakeAxisAt;
  using drivers::testing::TcpMap;
  {
    auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}});
    auto rig = drivers::HardwareRig::Create(
        drivers::ParseDriverFlag("modbus:" + WriteMap(TcpMap(fake->port(), {AxisJson("slide", 1, 0)}))), {"slide"}, kTickHz);
    SampledSource source = Move(-7000, 150, 10);
    FakeClock clock(kTickHz);
    const HardwareRunReport report = RunOnHardware(source, clock, *rig, {"slide"}, 5000);
    EXPECT_EQ(report.outcome, HardwareOutcome::kCompleted) << report.message;
    EXPECT_EQ(fake->ReceivedTargets(1, 0).size(), 161u);
    EXPECT_EQ(fake->Actual(1, 0), -7000);
    EXPECT_EQ(fake->SingleWrites(1).back(), (std::pair<int, uint16_t>{40, 0}));  // disabled at the end
  }
  {
    auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}}, FakeScript{FakeFault::kDie, 60});
    auto rig = drivers::HardwareRig::Create(
        drivers::ParseDriverFlag("modbus:" + WriteMap(TcpMap(fake->port(), {AxisJson("slide", 1, 0)}))), {"slide"}, kTickHz);
    SampledSource source = Move(-7000, 150, 10);
    FakeClock clock(kTickHz);
    const HardwareRunReport report = RunOnHardware(source, clock, *rig, {"slide"}, 5000);
    EXPECT_EQ(report.outcome, HardwareOutcome::kDeviceFailed);
    EXPECT_EQ(report.ticks, 60u);
    EXPECT_EQ(report.message.rfind("modbus drive \"slide\" (slave 1 on tcp 127.0.0.1:", 0), 0u) << report.message;
    EXPECT_NE(report.message.find("register 0 (target position): failed after 2 tries"), std::string::npos)
        << report.message;
  }
}

}  // namespace
}  // namespace glidepath::host
