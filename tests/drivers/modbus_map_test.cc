// ModbusMap reader: the shipped map, the per-slave layout, and errors that name file and field.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "glidepath/common/input_error.h"
#include "glidepath/drivers/map_node.h"
#include "glidepath/drivers/modbus/modbus_map.h"
#include "modbus_test_maps.h"

namespace glidepath::drivers::testing {
namespace {

std::string ErrorOf(const nlohmann::json& json) {
  try {
    ParseModbusMap(json, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

nlohmann::json TwoAxisTcp() { return TcpMap(1502, {AxisJson("pan", 1, 0), AxisJson("tilt", 1, 1)}); }

TEST(ModbusMap, ShippedGenericDriveMapLoads) {
  const ModbusMap map = LoadModbusMap(GLIDEPATH_SOURCE_DIR "/drivers/modbus/maps/generic_drive.json");
  ASSERT_EQ(map.links.size(), 1u);
  EXPECT_EQ(map.links[0].Label(), "rtu /dev/ttyUSB0");
  EXPECT_EQ(map.links[0].parity, 'E');
  EXPECT_TRUE(map.timing.pipelined);  // the RTU default
  ASSERT_EQ(map.axes.size(), 1u);
  EXPECT_EQ(map.axes[0].enable.on, (std::vector<uint16_t>{6, 7, 15}));
  ASSERT_EQ(map.drives.size(), 1u);
  // Actual (2-3) and status (4) are adjacent: one read per poll.
  ASSERT_EQ(map.drives[0].reads.size(), 1u);
  EXPECT_EQ(map.drives[0].reads[0].start, 2);
  EXPECT_EQ(map.drives[0].reads[0].count, 3);
}

TEST(ModbusMap, AxesOfOneSlaveFormOneWriteBlockInRegisterOrder) {
  // Listed tilt first, but pan's target comes first in the registers.
  const ModbusMap map =
      ParseModbusMap(TcpMap(1502, {AxisJson("tilt", 1, 1), AxisJson("pan", 1, 0), AxisJson("x", 2, 0)}), "t.json");
  EXPECT_FALSE(map.timing.pipelined);  // the TCP default
  ASSERT_EQ(map.drives.size(), 2u);
  EXPECT_EQ(map.drives[0].label, "tilt+pan");
  EXPECT_EQ(map.drives[0].target_start, 0);
  EXPECT_EQ(map.drives[0].axes, (std::vector<size_t>{1, 0}));
  ASSERT_EQ(map.drives[0].reads.size(), 2u);  // actual 10-13, status 20-21
  EXPECT_EQ(map.drives[0].reads[0].count, 4);
  EXPECT_EQ(map.drives[0].reads[1].start, 20);
  EXPECT_EQ(map.drives[0].enables.size(), 1u);  // the shared enable register once
}

TEST(ModbusMap, ErrorsNameTheFileAndTheField) {
  nlohmann::json j = TwoAxisTcp();
  j.erase("link");
  EXPECT_EQ(ErrorOf(j), "test.json: /link: required field is missing");

  j = TwoAxisTcp();
  j["link"]["rtu"] = {{"device", "/dev/ttyS0"}, {"baud", 9600}};
  EXPECT_EQ(ErrorOf(j), "test.json: /link: must have exactly one of \"tcp\" and \"rtu\"");

  j = RtuMap("/dev/ttyS0", {AxisJson("pan", 1, 0)});
  j["link"]["rtu"]["baud"] = 100000;
  EXPECT_EQ(ErrorOf(j), "test.json: /link/rtu/baud: is not a standard serial rate (1200, 2400, 4800, 9600, 19200, "
                        "38400, 57600, 115200, 230400, 460800, 921600)");

  j = RtuMap("/dev/ttyS0", {AxisJson("pan", 0, 0)});
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/slave: must be in 1..247 (is 0)");

  j = TwoAxisTcp();
  j["axes"][1]["target_position"]["register"] = 4;
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/1/target_position/register: the target positions of \"pan\" (registers 0-1) "
                        "and \"tilt\" (registers 4-5) on slave 1 are not adjacent: one slave's axes must have "
                        "adjacent target registers, written by one request");

  j = TwoAxisTcp();
  j["axes"][1]["target_position"]["register"] = 1;
  EXPECT_NE(ErrorOf(j).find("/axes/1/target_position/register: the target positions of \"pan\" (registers 0-1) "
                            "and \"tilt\" (registers 1-2) on slave 1 overlap"),
            std::string::npos);

  j = TwoAxisTcp();
  j["axes"][0]["targte_position"] = j["axes"][0]["target_position"];
  EXPECT_NE(ErrorOf(j).find("test.json: /axes/0/targte_position: unknown field (the fields here are: name, slave,"),
            std::string::npos);

  j = TwoAxisTcp();
  j["axes"][0]["status"]["fault_bit"] = 2.5;
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/status/fault_bit: must be an integer (is a fraction)");

  j = TwoAxisTcp();
  j["axes"][0]["status"]["fault_bit"] = 16;
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/status/fault_bit: must be in 0..15 (is 16)");

  j = TwoAxisTcp();
  j["axes"][1]["word_order"] = "big_endian";
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/1/word_order: must be one of \"high_first\", \"low_first\" (is \"big_endian\")");

  j = TwoAxisTcp();
  j["axes"][1]["name"] = "pan";
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/1/name: \"pan\" names two axes");

  j = RtuMap("/dev/ttyS0", {AxisJson("pan", 1, 0)});
  j["axes"][0]["endpoint"] = {{"host", "10.0.0.2"}};
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/endpoint: only a TCP map can give an axis its own endpoint");

  j = TwoAxisTcp();
  j["axes"][1]["enable"]["on"] = {1};
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/1/enable: slave 1 has enable register 40 with other values for another "
                        "axis; one register, one sequence");

  j = TwoAxisTcp();
  j["axes"][0]["scale"] = {{"numerator", 0}, {"denominator", 1}};
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/scale/numerator: must not be 0");

  j = TwoAxisTcp();
  j["axes"][0]["enable"]["on"] = nlohmann::json::array();
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/enable/on: must list 1 to 8 register values");

  j = TwoAxisTcp();
  j["axes"] = nlohmann::json::array();
  EXPECT_EQ(ErrorOf(j), "test.json: /axes: must list 1 to 64 axes");

  j = TwoAxisTcp();
  j["axes"][0]["actual_position"]["register"] = 65535;  // its second register would not exist
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/actual_position/register: must be in 0..65534 (is 65535)");
}

std::string TextErrorOf(const std::string& text) {
  try {
    ParseModbusMap(ParseMapText(text, "test.json"), "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ModbusMap, RefusesDuplicateKeysEnablesInTheTargetBlockAndHugeIntegers) {
  // A key given twice: the last used to win silently, as nlohmann does.
  std::string text = TwoAxisTcp().dump();
  text.replace(text.find("\"slave\":1"), 9, "\"slave\":1,\"slave\":2");
  EXPECT_EQ(TextErrorOf(text), "test.json: /axes/0/slave: duplicate key");
  EXPECT_EQ(TextErrorOf("{\"link\": {\"tcp\": {\"host\": \"a\", \"port\": 1,}}}"),
            "test.json: /link/tcp: invalid JSON at line 1, column 42: syntax error while parsing object key - "
            "unexpected '}'; expected string literal");

  // An enable register on a target position's low (or high) word.
  nlohmann::json j = TwoAxisTcp();
  for (size_t a : {0, 1}) j["axes"][a]["enable"]["register"] = 3;
  EXPECT_EQ(ErrorOf(j), "test.json: /axes/0/enable/register: enable register 3 is one of the target position "
                        "registers of \"tilt\" (2-3) on slave 1: every setpoint would overwrite it");
  j = TwoAxisTcp();
  j["axes"][0]["enable"]["register"] = 0;
  EXPECT_NE(ErrorOf(j).find("enable register 0 is one of the target position registers of \"pan\" (0-1)"),
            std::string::npos);
  j = TwoAxisTcp();
  j["axes"][0]["enable"]["register"] = 4;  // just past the block: allowed
  EXPECT_EQ(ErrorOf(j), "(no error)");

  // Integers past 64 bits are out of range, not fractions.
  text = TwoAxisTcp().dump();
  text.replace(text.find("\"fault_bit\":3"), 13, "\"fault_bit\":100000000000000000000");
  EXPECT_EQ(TextErrorOf(text), "test.json: /axes/0/status/fault_bit: must be in 0..15 (is 1e+20)");
  text = TwoAxisTcp().dump();
  text.replace(text.find("\"fault_bit\":3"), 13, "\"fault_bit\":18446744073709551615");
  EXPECT_EQ(TextErrorOf(text), "test.json: /axes/0/status/fault_bit: must be in 0..15 (is 18446744073709551615)");
  text = TwoAxisTcp().dump();
  text.replace(text.find("\"fault_bit\":3"), 13, "\"fault_bit\":-1e30");
  EXPECT_EQ(TextErrorOf(text), "test.json: /axes/0/status/fault_bit: must be in 0..15 (is -1e+30)");
}

TEST(ModbusMap, UnreadableAndMalformedFilesAreNamed) {
  try {
    LoadModbusMap("/nonexistent/map.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/map.json: cannot open: No such file or directory");
  }
  const std::string path = ::testing::TempDir() + "/glidepath_bad_map.json";
  std::ofstream(path) << "{\"link\": {\"tcp\": }";
  try {
    LoadModbusMap(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.pointer(), "/link");  // the object being read when the text went wrong
    EXPECT_NE(e.message().find("invalid JSON at line 1, column 18"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace glidepath::drivers::testing
