// HardwareRig: the --driver flag, axes matched by name, start checks, Modbus and GPIO behind one face.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "fake_gpiod.h"
#include "fake_modbus_drive.h"
#include "glidepath/common/input_error.h"
#include "glidepath/drivers/rig/hardware_rig.h"
#include "modbus_test_maps.h"
#include "setpoint_script.h"

namespace glidepath::drivers::testing {
namespace {

std::string WriteTemp(const std::string& name, const nlohmann::json& json) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << json.dump(2);
  return path;
}

std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DriverFlag, ParsesTheThreeDriversAndNamesMistakes) {
  EXPECT_EQ(ParseDriverFlag("sim").kind, DriverChoice::Kind::kSim);
  const DriverChoice modbus = ParseDriverFlag("modbus:maps/slider.json");
  EXPECT_EQ(modbus.kind, DriverChoice::Kind::kModbus);
  EXPECT_EQ(modbus.map_path, "maps/slider.json");
  EXPECT_EQ(ParseDriverFlag("gpio:/etc/pi.json").kind, DriverChoice::Kind::kGpio);
  EXPECT_EQ(InputErrorOf([] { ParseDriverFlag("modbus:"); }), "--driver: \"modbus:\" needs a map file: modbus:MAPFILE");
  EXPECT_EQ(InputErrorOf([] { ParseDriverFlag("canopen:x.json"); }),
            "--driver: \"canopen:x.json\" is not a driver: use sim, modbus:MAPFILE or gpio:MAPFILE");
}

TEST(ModbusRig, TakesScenarioOrderAndDrivesTheMapsAxes) {
  // The map lists tilt (slave 2) before pan (slave 1); the scenario says pan, tilt.
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {FakeAxisAt(0)}}, FakeSlave{2, {FakeAxisAt(0)}}});
  const std::string path =
      WriteTemp("rig_modbus.json", TcpMap(fake->port(), {AxisJson("tilt", 2, 0), AxisJson("pan", 1, 0)}));
  auto rig = HardwareRig::Create(ParseDriverFlag("modbus:" + path), {"pan", "tilt"}, 1000);
  EXPECT_TRUE(rig->warnings().empty());
  EXPECT_EQ(rig->estop(), nullptr);  // Modbus has no GPIO lines
  const int32_t start[2] = {0, 0};
  ASSERT_TRUE(rig->Start(start).ok()) << rig->error();
  const SetpointStream stream = SmoothMove({0, 0}, {3000, -1000}, 80, 2);
  ASSERT_TRUE(Play(rig->sink(), stream).status.ok()) << rig->error();
  ASSERT_TRUE(rig->Finish().ok()) << rig->error();
  EXPECT_EQ(fake->ReceivedTargets(1, 0), Decimated(stream, 0, 1, stream.size(), true));  // pan
  EXPECT_EQ(fake->ReceivedTargets(2, 0), Decimated(stream, 1, 1, stream.size(), true));  // tilt
  rig->Stop();
  EXPECT_EQ(fake->SingleWrites(1).back(), (std::pair<int, uint16_t>{40, 0}));
  EXPECT_EQ(rig->error(), "");
}

TEST(ModbusRig, RefusesAPlanThatStartsWhereTheDriveIsNot) {
  FakeAxis away = FakeAxisAt(0);
  away.start = 500;
  auto fake = FakeModbusDrive::StartTcp({FakeSlave{1, {away}}});
  const std::string path = WriteTemp("rig_modbus_away.json", TcpMap(fake->port(), {AxisJson("slide", 1, 0)}));
  auto rig = HardwareRig::Create(ParseDriverFlag("modbus:" + path), {"slide"}, 1000);
  const int32_t start[1] = {0};
  EXPECT_EQ(rig->Start(start), Status::Unavailable());
  EXPECT_EQ(rig->error(), "modbus axis \"slide\" stands at 500 counts but the plan starts at 0 (tolerance 0): move it "
                          "to the start, or start the plan where it stands");
}

TEST(ModbusRig, TheMapsAxesMustBeTheScenarios) {
  const std::string path = WriteTemp("rig_names.json", TcpMap(1, {AxisJson("pan", 1, 0), AxisJson("zoom", 2, 0)}));
  EXPECT_EQ(InputErrorOf([&] { HardwareRig::Create(ParseDriverFlag("modbus:" + path), {"pan", "tilt"}, 1000); }),
            path + ": /axes/1/name: \"zoom\" is not an axis of the scenario (its axes: pan, tilt)");
  EXPECT_EQ(InputErrorOf([&] { HardwareRig::Create(ParseDriverFlag("modbus:" + path), {"pan", "zoom", "tilt"}, 1000); }),
            path + ": /axes: has no axis \"tilt\" (the scenario's axes: pan, zoom, tilt)");
}

TEST(GpioRig, StepsInScenarioOrderAndOffersTheLinesByRole) {
  fake_gpiod::Reset();
  fake_gpiod::AddChip("gpiochip0", "pinctrl-bcm2711", 58);
  const std::string map = GLIDEPATH_SOURCE_DIR "/drivers/gpio/maps/camera_slider_pi.json";
  {
    auto rig = HardwareRig::Create(ParseDriverFlag("gpio:" + map), {"tilt", "slide", "pan"}, 1000);
    ASSERT_NE(rig->estop(), nullptr);
    ASSERT_NE(rig->trigger(), nullptr);
    EXPECT_EQ(rig->limit_min(0), nullptr);  // tilt has no limits
    EXPECT_NE(rig->limit_min(1), nullptr);  // slide has both
    EXPECT_NE(rig->limit_max(1), nullptr);
    EXPECT_NE(rig->home(2), nullptr);       // pan homes
    const int32_t start[3] = {10, 0, -5};
    ASSERT_TRUE(rig->Start(start).ok()) << rig->error();
    EXPECT_EQ(fake_gpiod::Physical("gpiochip0", 22), 0);  // enables are active low: on
    const SetpointStream stream = SmoothMove({10, 0, -5}, {-30, 120, 55}, 30, 0);
    ASSERT_TRUE(Play(rig->sink(), stream).status.ok()) << rig->error();
    int rising[58] = {};
    std::vector<int> level(58, 0);
    for (const auto& e : fake_gpiod::Events()) {
      if (e.logical == 1 && level[e.offset] == 0) ++rising[e.offset];
      level[e.offset] = e.logical;
    }
    EXPECT_EQ(rising[5], 40);    // tilt (step line 5): 10 -> -30
    EXPECT_EQ(rising[17], 120);  // slide: 0 -> 120
    EXPECT_EQ(rising[23], 60);   // pan: -5 -> 55
    rig->Stop();
    EXPECT_EQ(fake_gpiod::Physical("gpiochip0", 22), 1);
  }
  EXPECT_EQ(fake_gpiod::OpenChips(), 0);
  fake_gpiod::Reset();
}

}  // namespace
}  // namespace glidepath::drivers::testing
