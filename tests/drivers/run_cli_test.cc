// `glidepath run --driver modbus:MAP`: the binary, in real time, against fake drives in this process.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "fake_modbus_drive.h"
#include "modbus_test_maps.h"

namespace glidepath::drivers::testing {
namespace {

namespace fs = std::filesystem;
using cli_testing::CliRun;

fs::path Work() { return cli_testing::TestWorkDir("run_cli_test_work"); }
fs::path Write(const std::string& name, const std::string& text) { return cli_testing::WriteText(Work() / name, text); }
CliRun Glidepath(const std::string& args) { return cli_testing::RunGlidepath(args, Work()); }

// One axis "x", 0 -> 10 mm (800 counts) in 0.3 s at 1 kHz: 301 ticks.
fs::path Scenario() {
  return Write("run_scenario.json", R"({
    "tick_hz": 1000,
    "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 80, "v_max": 100, "a_max": 2000}],
    "moves": [{"path": {"type": "polyline", "points": [[0], [10]]},
               "profile": {"type": "ease", "k1": 0.3, "k2": 0.7, "duration_s": 0.3}}]
  })");
}

TEST(RunCli, ModbusTcpRunsTheScenarioInRealTimeAndEndsOnTarget) {
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}});
  const fs::path map = Write("run_tcp.json", TcpMap(fake->port(), {AxisJson("x", 1, 0)}).dump());
  const CliRun run = Glidepath("run " + Scenario().string() + " --max-late-ms 0 --driver modbus:" + map.string());
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("tick jitter: "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("completed 301 ticks"), std::string::npos) << run.out;
  const std::vector<int32_t> received = fake->ReceivedTargets(1, 0);
  ASSERT_EQ(received.size(), 301u);
  EXPECT_EQ(received.front(), 0);
  EXPECT_EQ(received.back(), 800);
  EXPECT_EQ(fake->Actual(1, 0), 800);
  EXPECT_EQ(fake->SingleWrites(1).back(), (std::pair<int, uint16_t>{40, 0}));  // disabled at the end
}

TEST(RunCli, ModbusRtuDecimatesWithAWarningAndEndsOnTarget) {
  auto fake = FakeModbusDrive::StartRtu(FakeSlave{1, {FakeAxisAt(0)}});
  const fs::path map = Write("run_rtu.json", RtuMap(fake->device(), {AxisJson("x", 1, 0)}).dump());
  const CliRun run = Glidepath("run " + Scenario().string() + " --max-late-ms 0 --driver modbus:" + map.string());
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  // Write 5.32 ms + reads of actual (10-11) and status (20) 4.98 + 4.80 ms: every 16th tick.
  EXPECT_NE(run.err.find("glidepath: warning: rtu " + fake->device() + " at 115200 baud: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("sending every 16th tick"), std::string::npos) << run.err;
  const std::vector<int32_t> received = fake->ReceivedTargets(1, 0);
  ASSERT_EQ(received.size(), 20u);  // ticks 0, 16, ..., 288, then the last (300) from Finish
  EXPECT_EQ(received.back(), 800);
  EXPECT_EQ(fake->Actual(1, 0), 800);
}

TEST(RunCli, AKilledDriveExitsFourNamingTheDriveTheRegisterAndTheError) {
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}}, FakeScript{FakeFault::kDie, 100});
  const fs::path map = Write("run_die.json", TcpMap(fake->port(), {AxisJson("x", 1, 0)}).dump());
  const CliRun run = Glidepath("run " + Scenario().string() + " --max-late-ms 0 --driver modbus:" + map.string());
  EXPECT_EQ(run.status, 4) << run.out << run.err;
  const std::string drive = "modbus drive \"x\" (slave 1 on tcp 127.0.0.1:" + std::to_string(fake->port()) + ")";
  // The cause, then that the dead drive could not be disabled either (the operator must know).
  EXPECT_NE(run.err.find("glidepath: failed: " + drive +
                         ": register 0 (target position): failed after 2 tries (reconnecting: Connection refused) at "
                         "0.100 s; every axis holds (x "),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find(" mm); disabling: " + drive + ": register 40 (enable): writing 0: failed after 1 try (the "
                         "connection is lost)\n"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(fake->ReceivedTargets(1, 0).size(), 100u);
  // What was streamed: the 100 ticks the drive accepted, not the one whose write failed.
  EXPECT_NE(run.out.find(" (100 ticks streamed; the plan's "), std::string::npos) << run.out;
}

TEST(RunCli, ADriveAwayFromThePlansStartDoesNotMove) {
  FakeAxis away = FakeAxisAt(0);
  away.start = 500;
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {away}}});
  const fs::path map = Write("run_away.json", TcpMap(fake->port(), {AxisJson("x", 1, 0)}).dump());
  const CliRun run = Glidepath("run " + Scenario().string() + " --max-late-ms 0 --driver modbus:" + map.string());
  EXPECT_EQ(run.status, 4) << run.out << run.err;
  EXPECT_NE(run.err.find("glidepath: failed: modbus axis \"x\" stands at 500 counts but the plan starts at 0"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("(nothing moved)"), std::string::npos) << run.err;
  EXPECT_TRUE(fake->ReceivedTargets(1, 0).empty());
  // Refused before it was enabled: no "on" value ever reached the enable register.
  for (const auto& [address, value] : fake->SingleWrites(1)) EXPECT_FALSE(address == 40 && value != 0) << value;
  EXPECT_NE(run.out.find(" (0 ticks streamed; the plan's "), std::string::npos) << run.out;
}

// 0 -> 100 mm (8000 counts) in about 2.3 s with a_max 100 mm/s^2: a stop from 60 mm/s takes 0.6 s.
fs::path SlowScenario() {
  return Write("run_slow.json", R"({
    "tick_hz": 1000,
    "axes": [{"name": "x", "unit": "mm", "counts_per_unit": 80, "v_max": 60, "a_max": 100}],
    "moves": [{"path": {"type": "polyline", "points": [[0], [100]]},
               "profile": {"type": "trapezoid", "v_max": 60, "a_max": 100}}]
  })");
}

// The largest acceleration in what the drive received, in counts/tick^2, from velocities over
// `window` ticks (so that the rounding of each target to a count weighs 2/window^2 at most).
double LargestAcceleration(const std::vector<int32_t>& targets, size_t window) {
  double largest = 0.0;
  for (size_t t = 2 * window; t < targets.size(); ++t) {
    const double v1 = static_cast<double>(targets[t] - targets[t - window]) / window;
    const double v0 = static_cast<double>(targets[t - window] - targets[t - 2 * window]) / window;
    largest = std::max(largest, std::fabs(v1 - v0) / window);
  }
  return largest;
}

CliRun SignalledRun(FakeModbusDrive& fake, const std::string& map_name, const std::vector<int>& signals) {
  const fs::path map = Write(map_name, TcpMap(fake.port(), {AxisJson("x", 1, 0)}).dump());
  cli_testing::BackgroundGlidepath run(
      "run " + SlowScenario().string() + " --max-late-ms 0 --driver modbus:" + map.string(), Work());
  EXPECT_TRUE(run.WaitForOutput("glidepath run: ", 60000));
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));  // at full speed
  for (size_t i = 0; i < signals.size(); ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    run.Signal(signals[i]);
  }
  return run.Wait();
}

void ExpectDisabledLast(const FakeModbusDrive& fake) {
  ASSERT_FALSE(fake.Functions(1).empty());
  EXPECT_EQ(fake.Functions(1).back(), 6) << "the last request is not a single-register write";
  EXPECT_EQ(fake.SingleWrites(1).back(), (std::pair<int, uint16_t>{40, 0}));
}

TEST(RunCli, SigintMidMoveDeceleratesWithinAMaxThenDisablesAndExitsThree) {
  for (const auto& [signal, name] : {std::pair<int, std::string>{SIGINT, "SIGINT"}, {SIGTERM, "SIGTERM"}}) {
    auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}});
    const CliRun run = SignalledRun(*fake, "run_signal.json", {signal});
    EXPECT_EQ(run.status, 3) << run.out << run.err;
    EXPECT_EQ(run.err.rfind("glidepath: stopped: " + name + " at ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(": every axis at rest at "), std::string::npos) << run.err;
    const std::vector<int32_t> received = fake->ReceivedTargets(1, 0);
    ASSERT_GT(received.size(), 1000u);
    EXPECT_LT(received.back(), 8000) << "it stopped short of the end";
    EXPECT_GT(received.back(), 0);
    // a_max 100 mm/s^2 = 8000 counts/s^2 = 0.008 counts/tick^2, plus the rounding's 2/50^2.
    EXPECT_LE(LargestAcceleration(received, 50), 0.008 * 1.05 + 2.0 / 2500) << name;
    ExpectDisabledLast(*fake);
  }
}

TEST(RunCli, ASecondSignalWhileStoppingHoldsAtOnceAndDisables) {
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}});
  const CliRun run = SignalledRun(*fake, "run_two_signals.json", {SIGINT, SIGINT});
  EXPECT_EQ(run.status, 3) << run.out << run.err;
  EXPECT_EQ(run.err.rfind("glidepath: stopped: SIGINT at ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(", then SIGINT at "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(" while stopping: held at once"), std::string::npos) << run.err;
  // Held at once: still moving at the last target (a finished stop would end at rest).
  const std::vector<int32_t> received = fake->ReceivedTargets(1, 0);
  ASSERT_GT(received.size(), 2u);
  EXPECT_NE(received[received.size() - 1], received[received.size() - 2]);
  ExpectDisabledLast(*fake);
}

TEST(RunCli, BadDriverFlagsAndMapsExitTwoBeforeAnythingMoves) {
  CliRun run = Glidepath("run " + Scenario().string() + " --driver canopen:x.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "glidepath: error: --driver: \"canopen:x.json\" is not a driver: use sim, modbus:MAPFILE or "
                     "gpio:MAPFILE\n");
  const fs::path map = Write("run_names.json", TcpMap(1, {AxisJson("slide", 1, 0)}).dump());
  run = Glidepath("run " + Scenario().string() + " --max-late-ms 0 --driver modbus:" + map.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "glidepath: error: " + map.string() +
                         ": /axes/0/name: \"slide\" is not an axis of the scenario (its axes: x)\n");
}

}  // namespace
}  // namespace glidepath::drivers::testing
