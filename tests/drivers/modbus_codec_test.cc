// Register codec and link budget: word orders against hand-made registers, scaling, RTU timing.
#include <gtest/gtest.h>

#include <cstdint>

#include "glidepath/drivers/modbus/link_budget.h"
#include "glidepath/drivers/modbus/register_codec.h"

namespace glidepath::drivers {
namespace {

TEST(RegisterCodec, WordOrdersMatchHandMadeRegisters) {
  uint16_t r[2];
  PutInt32(0x12345678, WordOrder::kHighFirst, r);
  EXPECT_EQ(r[0], 0x1234);
  EXPECT_EQ(r[1], 0x5678);
  PutInt32(0x12345678, WordOrder::kLowFirst, r);
  EXPECT_EQ(r[0], 0x5678);
  EXPECT_EQ(r[1], 0x1234);
  PutInt32(-2, WordOrder::kHighFirst, r);
  EXPECT_EQ(r[0], 0xFFFF);
  EXPECT_EQ(r[1], 0xFFFE);
  const uint16_t low_first[2] = {0x0000, 0x8000};
  EXPECT_EQ(GetInt32(low_first, WordOrder::kLowFirst), INT32_MIN);
  const uint16_t high_first[2] = {0x7FFF, 0xFFFF};
  EXPECT_EQ(GetInt32(high_first, WordOrder::kHighFirst), INT32_MAX);
}

TEST(RegisterCodec, ScaleRoundsToNearestTiesAwayFromZero) {
  const Scale half{1, 2};
  EXPECT_EQ(*CountsToDrive(3, half), 2);    // 1.5 -> 2
  EXPECT_EQ(*CountsToDrive(-3, half), -2);  // -1.5 -> -2
  EXPECT_EQ(*CountsToDrive(-1, Scale{1, 3}), 0);
  EXPECT_EQ(*CountsToDrive(1000, Scale{-4, 1}), -4000);  // reversed axis
  EXPECT_EQ(*DriveToCounts(-4000, Scale{-4, 1}), 1000);
  EXPECT_EQ(*DriveToCounts(7, Scale{2, 1}), 4);  // 3.5 -> 4
  EXPECT_FALSE(CountsToDrive(INT32_MAX, Scale{2, 1}).has_value());
  EXPECT_FALSE(DriveToCounts(INT32_MIN, Scale{1, 2}).has_value());
  EXPECT_EQ(*CountsToDrive(INT32_MIN, Scale{1, 1}), INT32_MIN);
}

LinkMap Rtu(int baud, char parity, int stop_bits) {
  LinkMap link;
  link.transport = Transport::kRtu;
  link.device = "/dev/ttyUSB0";
  link.baud = baud;
  link.parity = parity;
  link.stop_bits = stop_bits;
  return link;
}

TEST(LinkBudget, RtuTransactionTimesFollowTheSerialLineRules) {
  // 115200 8N1: 10 bits a character; frames end with 1.75 ms of silence above 19200 baud.
  // One 32-bit target (2 registers): 13 + 8 bytes = 1.823 ms + 3.5 ms = about 5.3 ms.
  EXPECT_EQ(RtuTransactionNs(Rtu(115200, 'N', 1), 13, 8, 0), 1822917 + 3500000);
  // 9600 8E1: 11 bits; 3.5 characters of silence = 4.010 ms each.
  EXPECT_EQ(RtuTransactionNs(Rtu(9600, 'E', 1), 13, 8, 0), 24062500 + 2 * 4010417);
  EXPECT_EQ(RtuTransactionNs(Rtu(19200, 'N', 2), 8, 9, 500), 9739584 + 2 * 2005209 + 500000);
}

ModbusMap OneAxisRtu(int send_every) {
  ModbusMap map;
  map.links.push_back(Rtu(115200, 'N', 1));
  map.timing.send_every_ticks = send_every;
  AxisMap axis;
  axis.name = "slide";
  map.axes.push_back(axis);
  DriveLayout drive;
  drive.label = "slide";
  drive.axes = {0};
  drive.reads = {{RegisterTable::kHolding, 10, 3}};  // actual and status side by side
  map.drives.push_back(drive);
  return map;
}

TEST(LinkBudget, ComputesEveryNthTickAndWarns) {
  // Write 5.32 ms + read of 3 registers (8 + 11 bytes) 5.15 ms = 10.47 ms.
  const LinkBudget at_1khz = PlanLinkBudget(OneAxisRtu(0), 1000);
  EXPECT_EQ(at_1khz.cycle_ns, 5322917 + 1649306 + 3500000);
  EXPECT_EQ(at_1khz.send_every_ticks, 11u);
  ASSERT_EQ(at_1khz.warnings.size(), 1u);
  EXPECT_EQ(at_1khz.warnings[0],
            "rtu /dev/ttyUSB0 at 115200 baud: one send to 1 drive takes about 10.5 ms, more than the 1.0 ms tick: "
            "sending every 11th tick (90 Hz)");
  const LinkBudget at_50hz = PlanLinkBudget(OneAxisRtu(0), 50);
  EXPECT_EQ(at_50hz.send_every_ticks, 1u);
  EXPECT_TRUE(at_50hz.warnings.empty());
}

TEST(LinkBudget, MapValueTooSmallForTheLinkWarns) {
  const LinkBudget budget = PlanLinkBudget(OneAxisRtu(4), 1000);
  EXPECT_EQ(budget.send_every_ticks, 4u);
  ASSERT_EQ(budget.warnings.size(), 1u);
  EXPECT_NE(budget.warnings[0].find("the tick rate asks for more than the link can carry"), std::string::npos);
  EXPECT_NE(budget.warnings[0].find("set send_every_ticks to 11 or more"), std::string::npos);
  EXPECT_TRUE(PlanLinkBudget(OneAxisRtu(12), 1000).warnings.empty());
}

TEST(LinkBudget, TcpSendsEveryTickUnlessTheMapSaysOtherwise) {
  ModbusMap map = OneAxisRtu(0);
  map.links[0].transport = Transport::kTcp;
  EXPECT_EQ(PlanLinkBudget(map, 4000).send_every_ticks, 1u);
  map.timing.send_every_ticks = 3;
  EXPECT_EQ(PlanLinkBudget(map, 4000).send_every_ticks, 3u);
  EXPECT_TRUE(PlanLinkBudget(map, 4000).warnings.empty());
}

}  // namespace
}  // namespace glidepath::drivers
