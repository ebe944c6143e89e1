// Modbus end to end: the driver against real libmodbus servers over TCP and over a pty (RTU).
#include <gtest/gtest.h>

#include <fstream>
#include <vector>

#include "fake_modbus_drive.h"
#include "glidepath/drivers/modbus/modbus_driver.h"
#include "modbus_test_maps.h"
#include "setpoint_script.h"

namespace glidepath::drivers::testing {
namespace {

constexpr uint32_t kTickHz = 1000;

ModbusMap Parse(const nlohmann::json& json) { return ParseModbusMap(json, "test-map.json"); }

TEST(ModbusTcp, TwoAxesOfOneDriveGetEveryTickInOneRequestAndEndOnTarget) {
  FakeSlave slave{1, {FakeAxisAt(0), FakeAxisAt(1)}};
  auto fake = FakeModbusDrive::StartTcp({slave});
  ModbusDriver driver(Parse(TcpMap(fake->port(), {AxisJson("pan", 1, 0), AxisJson("tilt", 1, 1)})), kTickHz);
  EXPECT_EQ(driver.send_every_ticks(), 1u);
  EXPECT_TRUE(driver.warnings().empty());
  ASSERT_TRUE(driver.Open().ok()) << driver.fault()->Message();

  const SetpointStream stream = SmoothMove({0, 0}, {12000, -7000}, 400, 20);
  const StreamOutcome run = Play(driver, stream);
  ASSERT_TRUE(run.status.ok()) << driver.fault()->Message();
  ASSERT_TRUE(driver.Finish().ok()) << driver.fault()->Message();

  for (size_t axis = 0; axis < 2; ++axis) {
    EXPECT_EQ(fake->ReceivedTargets(1, axis), Decimated(stream, axis, 1, stream.size(), true)) << axis;
  }
  // One write-multiple-registers request per tick carries both axes (4 registers).
  EXPECT_EQ(fake->WriteRequestSizes(1), std::vector<int>(stream.size(), 4));
  EXPECT_EQ(fake->Actual(1, 0), 12000);
  EXPECT_EQ(fake->Actual(1, 1), -7000);
  int32_t actual[2] = {};
  ASSERT_TRUE(driver.ReadActualPositions(actual).ok());
  EXPECT_EQ(actual[0], 12000);
  EXPECT_EQ(actual[1], -7000);

  // The enable sequence went out in order at Open; Disable writes the off value.
  const std::vector<std::pair<int, uint16_t>> on = {{40, 6}, {40, 7}, {40, 15}};
  EXPECT_EQ(fake->SingleWrites(1), on);
  ASSERT_TRUE(driver.Disable().ok());
  EXPECT_EQ(fake->SingleWrites(1).back(), (std::pair<int, uint16_t>{40, 0}));
}

TEST(ModbusTcp, UnitIdsBehindOneEndpointAndASecondEndpointWithWordOrderAndScale) {
  // Endpoint A: a gateway with slaves 1 and 2; endpoint B: slave 7, low word first, 4 units/count.
  auto gateway = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}, FakeSlave{2, {FakeAxisAt(0)}}});
  auto second = FakeModbusDrive::StartTcp({FakeSlave{7, {FakeAxisAt(0, WordOrder::kLowFirst)}}});
  nlohmann::json z = AxisJson("z", 7, 0, "low_first");
  z["endpoint"] = {{"host", "127.0.0.1"}, {"port", second->port()}};
  z["scale"] = {{"numerator", 4}, {"denominator", 1}};
  ModbusMap map = Parse(TcpMap(gateway->port(), {AxisJson("x", 1, 0), AxisJson("y", 2, 0), z}));
  ASSERT_EQ(map.links.size(), 2u);
  ASSERT_EQ(map.drives.size(), 3u);
  ModbusDriver driver(std::move(map), kTickHz);
  ASSERT_TRUE(driver.Open().ok()) << driver.fault()->Message();

  const SetpointStream stream = SmoothMove({0, 100, -50}, {-30000, 2500, 70000}, 250, 5);
  ASSERT_TRUE(Play(driver, stream).status.ok()) << driver.fault()->Message();
  ASSERT_TRUE(driver.Finish().ok()) << driver.fault()->Message();

  EXPECT_EQ(gateway->ReceivedTargets(1, 0), Decimated(stream, 0, 1, stream.size(), true));
  EXPECT_EQ(gateway->ReceivedTargets(2, 0), Decimated(stream, 1, 1, stream.size(), true));
  std::vector<int32_t> z_units = Decimated(stream, 2, 1, stream.size(), true);
  for (int32_t& v : z_units) v *= 4;
  EXPECT_EQ(second->ReceivedTargets(7, 0), z_units);
  EXPECT_EQ(second->Actual(7, 0), 4 * 70000);
  int32_t actual[3] = {};
  ASSERT_TRUE(driver.ReadActualPositions(actual).ok());
  EXPECT_EQ(actual[0], -30000);
  EXPECT_EQ(actual[1], 2500);
  EXPECT_EQ(actual[2], 70000);  // the scale is undone on the way back
}

TEST(ModbusTcp, OpenReadsWhereTheDrivesStandAndMapSendEveryIsHonoured) {
  FakeAxis a = FakeAxisAt(0);
  a.start = 5000;
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{3, {a}}});
  nlohmann::json json = TcpMap(fake->port(), {AxisJson("slide", 3, 0)});
  json["link"]["send_every_ticks"] = 7;
  ModbusDriver driver(Parse(json), kTickHz);
  ASSERT_TRUE(driver.Open().ok()) << driver.fault()->Message();
  EXPECT_EQ(driver.initial_positions(), std::vector<int32_t>{5000});
  EXPECT_EQ(driver.send_every_ticks(), 7u);

  const SetpointStream stream = SmoothMove({5000}, {-1234}, 100, 0);  // 101 ticks: the last is held back
  ASSERT_TRUE(Play(driver, stream).status.ok());
  EXPECT_EQ(fake->ReceivedTargets(3, 0), Decimated(stream, 0, 7, stream.size(), false));
  ASSERT_TRUE(driver.Finish().ok()) << driver.fault()->Message();
  EXPECT_EQ(fake->ReceivedTargets(3, 0), Decimated(stream, 0, 7, stream.size(), true));
  EXPECT_EQ(fake->Actual(3, 0), -1234);
}

TEST(ModbusRtu, OverAPtyTheBudgetDecimatesAndTheMoveEndsOnTarget) {
  FakeSlave slave{5, {FakeAxisAt(0), FakeAxisAt(1)}};
  auto fake = FakeModbusDrive::StartRtu(slave);
  ModbusDriver driver(Parse(RtuMap(fake->device(), {AxisJson("pan", 5, 0), AxisJson("tilt", 5, 1)})), kTickHz);
  // 115200 8N1, 1.75 ms frame gaps. Write of 4 registers: 17 + 8 bytes = 2.17 ms + 3.5 ms; two
  // reads (actual 10-13, status 20-21): 8 + 13 and 8 + 9 bytes = 1.82 ms + 1.48 ms + 7 ms.
  // 15.97 ms in all: every 16th tick at 1 kHz, with a warning.
  EXPECT_EQ(driver.send_every_ticks(), 16u);
  ASSERT_EQ(driver.warnings().size(), 1u);
  EXPECT_NE(driver.warnings()[0].find("sending every 16th tick"), std::string::npos) << driver.warnings()[0];
  ASSERT_TRUE(driver.Open().ok()) << driver.fault()->Message();

  const SetpointStream stream = SmoothMove({0, 0}, {90000, 45000}, 600, 0);
  ASSERT_TRUE(Play(driver, stream).status.ok()) << driver.fault()->Message();
  ASSERT_TRUE(driver.Finish().ok()) << driver.fault()->Message();
  for (size_t axis = 0; axis < 2; ++axis) {
    EXPECT_EQ(fake->ReceivedTargets(5, axis), Decimated(stream, axis, 16, stream.size(), true)) << axis;
  }
  EXPECT_EQ(fake->Actual(5, 0), 90000);
  EXPECT_EQ(fake->Actual(5, 1), 45000);
  EXPECT_EQ(driver.counters().retries, 0u);
}

TEST(ModbusRtu, InputRegisterTableIsReadWithFunctionFour) {
  auto fake = FakeModbusDrive::StartRtu(FakeSlave{9, {FakeAxisAt(0)}});
  nlohmann::json axis = AxisJson("slide", 9, 0);
  axis["actual_position"]["table"] = "input";
  axis["status"]["table"] = "input";
  nlohmann::json json = RtuMap(fake->device(), {axis});
  json["link"]["send_every_ticks"] = 1;  // the pty carries it; only a real bus would not
  ModbusDriver driver(Parse(json), kTickHz);
  ASSERT_EQ(driver.warnings().size(), 1u);  // the map asks for more than 115200 baud carries
  EXPECT_NE(driver.warnings()[0].find("more than the link can carry"), std::string::npos);
  ASSERT_TRUE(driver.Open().ok()) << driver.fault()->Message();
  const SetpointStream stream = SmoothMove({0}, {-800}, 40, 0);
  ASSERT_TRUE(Play(driver, stream).status.ok());
  ASSERT_TRUE(driver.Finish().ok()) << driver.fault()->Message();
  EXPECT_EQ(fake->ReceivedTargets(9, 0), Decimated(stream, 0, 1, stream.size(), true));
  EXPECT_EQ(fake->Actual(9, 0), -800);
}

TEST(ModbusTcp, ADriveInFaultBeforeTheRunDoesNotStart) {
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}});
  fake->SetStatus(1, 0, 1u << 3);
  ModbusDriver driver(Parse(TcpMap(fake->port(), {AxisJson("slide", 1, 0)})), kTickHz);
  EXPECT_EQ(driver.Open(), Status::Unavailable());
  ASSERT_TRUE(driver.fault().has_value());
  EXPECT_EQ(driver.fault()->Message(),
            "modbus drive \"slide\" (slave 1 on tcp 127.0.0.1:" + std::to_string(fake->port()) +
                "): register 20 (status): fault bit 3 is set (status 0x0008, fault code 0x0000 in register 30)");
  EXPECT_TRUE(fake->SingleWrites(1).empty());  // not enabled
}

TEST(ModbusTcp, NobodyListeningIsAClearErrorAtOpen) {
  int port = 0;
  {
    auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}});
    port = fake->port();
  }  // the server is gone: its port refuses connections
  ModbusDriver driver(Parse(TcpMap(port, {AxisJson("slide", 1, 0)})), kTickHz);
  EXPECT_EQ(driver.Open(), Status::Unavailable());
  EXPECT_EQ(driver.fault()->Message(), "modbus drive \"slide\" (slave 1 on tcp 127.0.0.1:" + std::to_string(port) +
                                           "): cannot connect: Connection refused");
}

TEST(ModbusTcp, TheShippedGenericMapDrivesADriveWithItsLayout) {
  // The shipped map's registers and enable sequence, its link swapped for the fake's endpoint.
  nlohmann::json json = nlohmann::json::parse(std::ifstream(GLIDEPATH_SOURCE_DIR "/drivers/modbus/maps/generic_drive.json"));
  json["link"].erase("rtu");
  json["link"].erase("reply_latency_us");
  FakeAxis axis;  // target 0, actual 2, status 4, fault code 5
  axis.enable = 6;
  axis.enabled_value = 15;
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {axis}}});
  json["link"]["tcp"] = {{"host", "127.0.0.1"}, {"port", fake->port()}};
  ModbusDriver driver(Parse(json), kTickHz);
  ASSERT_TRUE(driver.Open().ok()) << driver.fault()->Message();
  const SetpointStream stream = SmoothMove({0}, {4000}, 150, 0);
  ASSERT_TRUE(Play(driver, stream).status.ok()) << driver.fault()->Message();
  ASSERT_TRUE(driver.Finish().ok()) << driver.fault()->Message();
  EXPECT_EQ(fake->ReceivedTargets(1, 0), Decimated(stream, 0, 1, stream.size(), true));
  EXPECT_EQ(fake->Actual(1, 0), 4000);
  ASSERT_TRUE(driver.Disable().ok());
  const std::vector<std::pair<int, uint16_t>> writes = {{6, 6}, {6, 7}, {6, 15}, {6, 2}};
  EXPECT_EQ(fake->SingleWrites(1), writes);
}

}  // namespace
}  // namespace glidepath::drivers::testing
