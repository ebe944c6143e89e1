// The runtime loop over a HardwareRig (RigMachine): completion, e-stop, trigger, limits, failure.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "fake_modbus_drive.h"
#include "glidepath/host/fakes/fake_clock.h"
#include "glidepath/host/sim/sampled_source.h"
#include "glidepath/host/sim/simulation.h"
#include "modbus_test_maps.h"
#include "rig_machine.h"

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

// The program as the loop sees it: one axis "slide" in counts.
SimProgram OneAxis(uint64_t ticks) {
  SimProgram program;
  program.tick_hz = kTickHz;
  program.axes.push_back(SimAxis{"slide", "counts", 1.0, 2.0e6, 2.0e6});
  program.program_ticks = ticks;
  return program;
}

// RunLoop over the rig, on the virtual clock.
SimReport RunOnRig(SampledSource& source, drivers::HardwareRig& rig) {
  FakeClock clock(kTickHz);
  cli::RigMachine machine(rig, 1);
  return RunLoop(OneAxis(source.program_ticks()), source, clock, machine, SimRunOptions{});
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
    if (tick == press_min_at) min_line.level = true;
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
  uint64_t press_min_at = UINT64_MAX;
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

TEST(RigLoop, CompletesWritesEveryTickPulsesTheTriggerAndStopsTheRig) {
  SampledSource source = Move(5000, 200, 20);
  TestRig rig;
  const SimReport report = RunOnRig(source, rig);
  EXPECT_EQ(report.outcome, SimOutcome::kCompleted) << report.message;
  EXPECT_EQ(RunExitStatus(report.outcome), 0);
  EXPECT_EQ(report.ticks, 221u);
  EXPECT_EQ(report.streamed_ticks, 221u);
  ASSERT_EQ(rig.written.size(), 221u);
  EXPECT_EQ(rig.started_at, std::vector<int32_t>{0});
  EXPECT_EQ(rig.written.back(), 5000);
  EXPECT_EQ(report.trigger_pulses, 1u);
  EXPECT_EQ(rig.trigger_log, (std::vector<bool>{true, false}));
  EXPECT_TRUE(rig.finished);
  EXPECT_TRUE(rig.stopped);
}

TEST(RigLoop, AnEstopBringsTheAxesToAControlledStop) {
  SampledSource source = Move(50000, 400, 0);
  TestRig rig;
  rig.press_estop_at = 150;  // pressed while tick 150 is written: read at the start of tick 151
  const SimReport report = RunOnRig(source, rig);
  EXPECT_EQ(report.outcome, SimOutcome::kStopped) << report.message;
  EXPECT_EQ(RunExitStatus(report.outcome), 3);
  ASSERT_TRUE(report.stop);
  EXPECT_EQ(report.stop->request_tick, 151u);
  EXPECT_EQ(report.message.rfind("e-stop at 0.151 s: every axis at rest at ", 0), 0u) << report.message;
  // Continuous: the last setpoints creep to rest, short of the target.
  ASSERT_GE(rig.written.size(), 3u);
  EXPECT_LT(rig.written.back(), 50000);
  EXPECT_EQ(rig.written[rig.written.size() - 1], rig.written[rig.written.size() - 2]);
  EXPECT_TRUE(rig.stopped);
  EXPECT_FALSE(rig.finished);
}

TEST(RigLoop, ALimitSwitchStopsWhileTheAxisMovesTowardItOrStandsOnIt) {
  {
    SampledSource source = Move(5000, 200, 0);
    TestRig rig;
    rig.min_line.level = true;  // homed onto its min switch: moving away is allowed
    const SimReport away = RunOnRig(source, rig);
    EXPECT_EQ(away.outcome, SimOutcome::kCompleted) << away.message;
  }
  {
    SampledSource source = Move(5000, 200, 0);
    TestRig rig;
    rig.max_line.level = true;  // the max switch is pressed: moving up runs into it
    const SimReport report = RunOnRig(source, rig);
    EXPECT_EQ(report.outcome, SimOutcome::kStopped);
    EXPECT_EQ(report.message.rfind("max limit switch on axis \"slide\" at ", 0), 0u) << report.message;
    ASSERT_TRUE(report.stop);
    EXPECT_LE(report.stop->request_tick, 2u) << report.message;  // the first tick after one that moves up
  }
  {
    // The program ends standing still; the min switch pressed then (not homed on it) stops it.
    SampledSource source = Move(5000, 100, 100);
    TestRig rig;
    rig.press_min_at = 150;
    const SimReport report = RunOnRig(source, rig);
    EXPECT_EQ(report.outcome, SimOutcome::kStopped) << report.message;
    EXPECT_EQ(report.message.rfind("min limit switch on axis \"slide\" at 0.151 s", 0), 0u) << report.message;
  }
}

TEST(RigLoop, ADeviceFailureEndsTheRunWithTheRigsMessageTimeAndPosition) {
  SampledSource source = Move(5000, 200, 0);
  TestRig rig;
  rig.fail_at = 77;
  const SimReport report = RunOnRig(source, rig);
  EXPECT_EQ(report.outcome, SimOutcome::kDriveFailed);
  EXPECT_EQ(RunExitStatus(report.outcome), 4);
  const std::string held = std::to_string(rig.written.back());
  EXPECT_EQ(report.message, "test drive: register 0 (target position): no answer at 0.077 s; every axis holds (slide " +
                                held + ".000 counts)");
  EXPECT_EQ(report.ticks, 78u);  // tick 77 was tried
  EXPECT_EQ(report.streamed_ticks, 77u);  // and not accepted
  EXPECT_EQ(rig.written.size(), 77u);
  EXPECT_TRUE(rig.stopped);
  EXPECT_FALSE(rig.finished);
}

std::string WriteMap(const nlohmann::json& json) {
  const std::string path = ::testing::TempDir() + "/hardware_run_map.json";
  std::ofstream(path) << json.dump();
  return path;
}

std::unique_ptr<drivers::HardwareRig> ModbusRig(int port) {
  using drivers::testing::AxisJson;
  using drivers::testing::TcpMap;
  return drivers::HardwareRig::Create(
      drivers::ParseDriverFlag("modbus:" + WriteMap(TcpMap(port, {AxisJson("slide", 1, 0)}))), {"slide"}, kTickHz);
}

TEST(RigLoop, OverModbusTheDriveGetsTheStreamAndAKilledDriveStopsTheRun) {
  using drivers::testing::FakeAxisAt;
  {
    auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}});
    auto rig = ModbusRig(fake->port());
    SampledSource source = Move(-7000, 150, 10);
    const SimReport report = RunOnRig(source, *rig);
    EXPECT_EQ(report.outcome, SimOutcome::kCompleted) << report.message;
    EXPECT_EQ(fake->ReceivedTargets(1, 0).size(), 161u);
    EXPECT_EQ(fake->Actual(1, 0), -7000);
    EXPECT_EQ(fake->SingleWrites(1).back(), (std::pair<int, uint16_t>{40, 0}));  // disabled at the end
  }
  {
    auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}}, FakeScript{FakeFault::kDie, 60});
    auto rig = ModbusRig(fake->port());
    SampledSource source = Move(-7000, 150, 10);
    const SimReport report = RunOnRig(source, *rig);
    EXPECT_EQ(report.outcome, SimOutcome::kDriveFailed);
    EXPECT_EQ(report.streamed_ticks, 60u);
    EXPECT_EQ(report.message.rfind("modbus drive \"slide\" (slave 1 on tcp 127.0.0.1:", 0), 0u) << report.message;
    EXPECT_NE(report.message.find("register 0 (target position): failed after 2 tries"), std::string::npos)
        << report.message;
    EXPECT_NE(report.message.find(" at 0.060 s; every axis holds (slide "), std::string::npos) << report.message;
  }
}

// A drive that is not where the plan starts is refused before it is enabled: no enable write.
TEST(RigLoop, ADriveAwayFromTheStartIsRefusedBeforeItIsEnabled) {
  using drivers::testing::FakeAxisAt;
  drivers::testing::FakeAxis away = FakeAxisAt(0);
  away.start = 500;
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {away}}});
  auto rig = ModbusRig(fake->port());
  SampledSource source = Move(-7000, 150, 10);
  const SimReport report = RunOnRig(source, *rig);
  EXPECT_EQ(report.outcome, SimOutcome::kDriveFailed);
  EXPECT_EQ(report.streamed_ticks, 0u);
  EXPECT_EQ(report.message.rfind("modbus axis \"slide\" stands at 500 counts but the plan starts at 0", 0), 0u)
      << report.message;
  EXPECT_NE(report.message.find("(nothing moved)"), std::string::npos) << report.message;
  EXPECT_TRUE(fake->ReceivedTargets(1, 0).empty());
  for (const auto& [address, value] : fake->SingleWrites(1)) {
    EXPECT_FALSE(address == 40 && value != 0) << "enable register written with " << value;
  }
}

}  // namespace
}  // namespace glidepath::host
