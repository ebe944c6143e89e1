// Modbus faults, over TCP and RTU: each stops the run in a controlled way with a clear message.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "fake_modbus_drive.h"
#include "glidepath/drivers/modbus/modbus_driver.h"
#include "modbus_test_maps.h"
#include "setpoint_script.h"

namespace glidepath::drivers::testing {
namespace {

constexpr uint32_t kTickHz = 1000;
constexpr int kFaultAfter = 40;  // target writes served before the fault

enum class Link { kTcp, kRtu };
struct Mode {
  Link link;
  bool pipelined;
};

class ModbusFault : public ::testing::TestWithParam<Mode> {
 protected:
  // Starts the fake with the script, and a driver on it (every tick sent, 100 ms timeout, one
  // retry: generous, so that a loaded machine or an emulator does not time out a healthy reply).
  void Start(FakeScript script, FakeAxis axis = FakeAxisAt(0), int following_limit = 0) {
    nlohmann::json entry = AxisJson("slide", 1, 0);
    if (following_limit > 0) entry["max_following_error_counts"] = following_limit;
    nlohmann::json json;
    if (GetParam().link == Link::kTcp) {
      fake_ = FakeModbusDrive::StartTcp({FakeSlave{1, {axis}}}, script);
      json = TcpMap(fake_->port(), {entry});
      link_ = "tcp 127.0.0.1:" + std::to_string(fake_->port());
    } else {
      fake_ = FakeModbusDrive::StartRtu(FakeSlave{1, {axis}}, script);
      json = RtuMap(fake_->device(), {entry});
      link_ = "rtu " + fake_->device();
    }
    json["link"]["response_timeout_ms"] = 100;
    json["link"]["send_every_ticks"] = 1;
    json["link"]["pipelined"] = GetParam().pipelined;
    driver_ = std::make_unique<ModbusDriver>(ParseModbusMap(json, "test-map.json"), kTickHz);
    ASSERT_TRUE(driver_->Open().ok()) << driver_->fault()->Message();
  }

  // Plays the move; expects it to stop with kUnavailable and returns the fault message.
  std::string RunUntilStopped() {
    stream_ = SmoothMove({0}, {50000}, 300, 0);
    const auto start = std::chrono::steady_clock::now();
    outcome_ = Play(*driver_, stream_);
    elapsed_ms_ = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(outcome_.status, Status::Unavailable());
    EXPECT_LT(outcome_.ticks_accepted, stream_.size());
    if (!driver_->fault()) return "(no fault recorded)";
    // Sticky: the run cannot go on after the fault, and Finish says so too.
    const std::vector<AxisSetpoint>& next = stream_[outcome_.ticks_accepted];
    EXPECT_EQ(driver_->Write(outcome_.ticks_accepted, Span<const AxisSetpoint>(next.data(), next.size())),
              Status::Unavailable());
    EXPECT_EQ(driver_->Finish(), Status::Unavailable());
    return driver_->fault()->Message();
  }

  // Ticks accepted before the stop: pipelined, a send's failure surfaces at the next send tick.
  uint64_t Accepted(int sends_served) const {
    return static_cast<uint64_t>(sends_served) + (GetParam().pipelined ? 1 : 0);
  }

  std::string Prefix(int address, const std::string& role) const {
    return "modbus drive \"slide\" (slave 1 on " + link_ + "): register " + std::to_string(address) + " (" + role + "): ";
  }

  std::unique_ptr<FakeModbusDrive> fake_;
  std::unique_ptr<ModbusDriver> driver_;
  std::string link_;
  SetpointStream stream_;
  StreamOutcome outcome_;
  long long elapsed_ms_ = 0;
};

TEST_P(ModbusFault, ServerKilledMidMove) {
  Start({FakeFault::kDie, kFaultAfter});
  const std::string message = RunUntilStopped();
  // The drive got exactly the stream up to the stop, and nothing after it.
  EXPECT_EQ(outcome_.ticks_accepted, Accepted(kFaultAfter));
  EXPECT_EQ(fake_->ReceivedTargets(1, 0), Decimated(stream_, 0, 1, kFaultAfter, false));
  if (GetParam().link == Link::kTcp) {
    // The connection drops; the retry's reconnect is refused.
    EXPECT_EQ(message, Prefix(0, "target position") + "failed after 2 tries (reconnecting: Connection refused)");
    EXPECT_EQ(driver_->counters().reconnects, 1u);
  } else {
    EXPECT_EQ(message, Prefix(0, "target position") + "no answer after 2 tries (Connection timed out)");
  }
  EXPECT_LT(elapsed_ms_, 5000);  // bounded: a couple of timeouts, not a hang
}

TEST_P(ModbusFault, ExceptionReply) {
  Start({FakeFault::kException, kFaultAfter, MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE});
  const std::string message = RunUntilStopped();
  EXPECT_EQ(outcome_.ticks_accepted, Accepted(kFaultAfter));
  EXPECT_EQ(message, Prefix(0, "target position") + "exception reply: Illegal data value (exception code 3)");
  EXPECT_EQ(driver_->counters().retries, 0u);  // a definite answer is not retried
}

TEST_P(ModbusFault, FaultBit) {
  Start({FakeFault::kFaultBit, kFaultAfter});
  const std::string message = RunUntilStopped();
  // The write of tick kFaultAfter is acknowledged, then its status poll shows the fault.
  EXPECT_EQ(outcome_.ticks_accepted, Accepted(kFaultAfter));
  EXPECT_EQ(fake_->ReceivedTargets(1, 0).size(), static_cast<size_t>(kFaultAfter + 1));
  EXPECT_EQ(message, Prefix(20, "status") + "fault bit 3 is set (status 0x0008, fault code 0x7500 in register 30)");
  // Disable still reaches the faulted drive: its controller can take the off command.
  EXPECT_TRUE(driver_->Disable().ok());
  EXPECT_EQ(fake_->SingleWrites(1).back(), (std::pair<int, uint16_t>{40, 0}));
}

TEST_P(ModbusFault, ReplySlowerThanTheTimeout) {
  Start({FakeFault::kSlowReply, kFaultAfter, 0, 400});  // longer than both tries together
  const std::string message = RunUntilStopped();
  EXPECT_EQ(outcome_.ticks_accepted, Accepted(kFaultAfter));
  EXPECT_EQ(message, Prefix(0, "target position") + "no answer after 2 tries (Connection timed out)");
  EXPECT_EQ(driver_->counters().timeouts, 2u);
}

// One reply later than the timeout, then the drive is on time again: the run goes on. Over TCP
// the late reply must not answer the next request, so the socket is reopened (outside the
// reconnect budget); the retried write repeats a target the drive already has.
TEST_P(ModbusFault, OneLateReplyIsRetriedAndTheRunCompletes) {
  Start({FakeFault::kSlowReplyOnce, kFaultAfter, 0, 150});  // the retry comes in time
  stream_ = SmoothMove({0}, {50000}, 300, 0);
  outcome_ = Play(*driver_, stream_);
  ASSERT_EQ(outcome_.status, Status::Ok()) << (driver_->fault() ? driver_->fault()->Message() : "");
  ASSERT_TRUE(driver_->Finish().ok()) << (driver_->fault() ? driver_->fault()->Message() : "");
  EXPECT_EQ(outcome_.ticks_accepted, stream_.size());
  std::vector<int32_t> received = fake_->ReceivedTargets(1, 0);
  received.erase(std::unique(received.begin(), received.end()), received.end());
  std::vector<int32_t> expected = Decimated(stream_, 0, 1, stream_.size(), false);
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  EXPECT_EQ(received, expected);
  EXPECT_EQ(driver_->counters().timeouts, 1u);
  EXPECT_EQ(driver_->counters().resyncs, GetParam().link == Link::kTcp ? 1u : 0u);
  EXPECT_EQ(driver_->counters().reconnects, 0u);
}

TEST_P(ModbusFault, FollowingErrorLimit) {
  FakeAxis sluggish = FakeAxisAt(0);
  sluggish.max_step = 30;  // 90 units per tick (a write and two reads), half the move's mean speed
  Start({}, sluggish, 2000);
  const std::string message = RunUntilStopped();
  ASSERT_GT(outcome_.ticks_accepted, 0u);
  EXPECT_NE(message.find(Prefix(10, "actual position") + "axis \"slide\" is -"), std::string::npos) << message;
  EXPECT_NE(message.find("beyond its following-error limit of 2000"), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(Links, ModbusFault,
                         ::testing::Values(Mode{Link::kTcp, false}, Mode{Link::kTcp, true}, Mode{Link::kRtu, true},
                                           Mode{Link::kRtu, false}),
                         [](const ::testing::TestParamInfo<Mode>& info) {
                           return std::string(info.param.link == Link::kTcp ? "Tcp" : "Rtu") +
                                  (info.param.pipelined ? "Pipelined" : "Synchronous");
                         });

}  // namespace
}  // namespace glidepath::drivers::testing

namespace glidepath::drivers::testing {
namespace {

// Pipelined RTU, a send every 4th tick, ticks paced at 1 ms: the drive answers its 41st target
// write (tick 160) with an exception, which the sender thread learns within a tick or two; the
// failure is reported at the next send tick's Write (164), not at whichever tick came after the
// sender found out: the same tick on every run (the drivers README's promise).
TEST(ModbusPipelined, AFailureIsReportedAtTheSameTickEveryRun) {
  const SetpointStream stream = SmoothMove({0}, {50000}, 600, 0);
  for (int run = 0; run < 3; ++run) {
    auto fake = FakeModbusDrive::StartRtu(FakeSlave{1, {FakeAxisAt(0)}}, FakeScript{FakeFault::kException, 40});
    nlohmann::json json = RtuMap(fake->device(), {AxisJson("slide", 1, 0)});
    json["link"]["send_every_ticks"] = 4;
    json["link"]["status_every_sends"] = 1000;
    json["link"]["pipelined"] = true;
    ModbusDriver driver(ParseModbusMap(json, "test-map.json"), kTickHz);
    ASSERT_TRUE(driver.Open().ok()) << driver.fault()->Message();
    uint64_t failed_at = 0;
    for (uint64_t tick = 0; tick < stream.size(); ++tick) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      if (!driver.Write(tick, Span<const AxisSetpoint>(stream[tick].data(), stream[tick].size())).ok()) {
        failed_at = tick;
        break;
      }
    }
    EXPECT_EQ(failed_at, 164u) << "run " << run;
    driver.Disable().IgnoreError();
  }
}

}  // namespace
}  // namespace glidepath::drivers::testing
