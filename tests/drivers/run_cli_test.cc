// `glidepath run --driver modbus:MAP`: the binary, in real time, against fake drives in this process.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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
  const CliRun run = Glidepath("run " + Scenario().string() + " --driver modbus:" + map.string());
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
  const CliRun run = Glidepath("run " + Scenario().string() + " --driver modbus:" + map.string());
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
  const CliRun run = Glidepath("run " + Scenario().string() + " --driver modbus:" + map.string());
  EXPECT_EQ(run.status, 4) << run.out << run.err;
  const std::string drive = "modbus drive \"x\" (slave 1 on tcp 127.0.0.1:" + std::to_string(fake->port()) + ")";
  // The cause, then that the dead drive could not be disabled either (the operator must know).
  EXPECT_NE(run.err.find("glidepath: error: " + drive +
                         ": register 0 (target position): failed after 2 tries (reconnecting: Connection refused); "
                         "disabling: " + drive + ": register 40 (enable): writing 0: failed after 1 try (the "
                         "connection is lost)\n"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(fake->ReceivedTargets(1, 0).size(), 100u);
}

TEST(RunCli, ADriveAwayFromThePlansStartDoesNotMove) {
  FakeAxis away = FakeAxisAt(0);
  away.start = 500;
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {away}}});
  const fs::path map = Write("run_away.json", TcpMap(fake->port(), {AxisJson("x", 1, 0)}).dump());
  const CliRun run = Glidepath("run " + Scenario().string() + " --driver modbus:" + map.string());
  EXPECT_EQ(run.status, 4) << run.out << run.err;
  EXPECT_NE(run.err.find("glidepath: error: modbus axis \"x\" stands at 500 counts but the plan starts at 0"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(fake->ReceivedTargets(1, 0).empty());
}

TEST(RunCli, BadDriverFlagsAndMapsExitTwoBeforeAnythingMoves) {
  CliRun run = Glidepath("run " + Scenario().string() + " --driver canopen:x.json");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "glidepath: error: --driver: \"canopen:x.json\" is not a driver: use sim, modbus:MAPFILE or "
                     "gpio:MAPFILE\n");
  const fs::path map = Write("run_names.json", TcpMap(1, {AxisJson("slide", 1, 0)}).dump());
  run = Glidepath("run " + Scenario().string() + " --driver modbus:" + map.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "glidepath: error: " + map.string() +
                         ": /axes/0/name: \"slide\" is not an axis of the scenario (its axes: x)\n");
}

}  // namespace
}  // namespace glidepath::drivers::testing
