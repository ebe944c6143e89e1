// FakeModbusDrive: a real libmodbus server (TCP on 127.0.0.1, or RTU on a pty) with a plant.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <modbus.h>

#include "glidepath/drivers/modbus/modbus_map.h"

namespace glidepath::drivers::testing {

// One axis of a fake drive: its registers (holding; mirrored into the input table) and its plant.
struct FakeAxis {
  int target = 0;           // two registers
  int actual = 2;           // two registers
  int status = 4;
  int fault_code = 5;
  int enable = -1;          // -1: always enabled
  uint16_t enabled_value = 15;
  WordOrder order = WordOrder::kHighFirst;
  int32_t max_step = 1 << 20;  // the plant: actual moves toward target by at most this per request
  int32_t start = 0;           // initial actual position (and target), in drive units
};

struct FakeSlave {
  int id = 1;
  std::vector<FakeAxis> axes;
};

// kSlowReplyOnce delays only the first reply of the fault, by reply_delay_ms; the rest are on time.
enum class FakeFault { kNone, kDie, kException, kFaultBit, kSlowReply, kSlowReplyOnce };

// What goes wrong from the first target write after `after_target_writes` of them were served
// (counted over all slaves); from then on every request is affected.
struct FakeScript {
  FakeFault fault = FakeFault::kNone;
  int after_target_writes = 0;
  int exception_code = MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS;
  int reply_delay_ms = 0;
};

class FakeModbusDrive {
 public:
  static std::unique_ptr<FakeModbusDrive> StartTcp(std::vector<FakeSlave> slaves, FakeScript script = {});
  // RTU over a pseudo-terminal pair: one slave id per bus (libmodbus's RTU server answers one).
  static std::unique_ptr<FakeModbusDrive> StartRtu(FakeSlave slave, FakeScript script = {});
  ~FakeModbusDrive();

  int port() const { return port_; }
  const std::string& device() const { return device_; }

  // Every target position written to the axis (write-multiple requests), in order, drive units.
  std::vector<int32_t> ReceivedTargets(int slave, size_t axis) const;
  // The register count of every write-multiple request to the slave.
  std::vector<int> WriteRequestSizes(int slave) const;
  // Every single-register write (address, value) to the slave, in order.
  std::vector<std::pair<int, uint16_t>> SingleWrites(int slave) const;
  // The function code of every request to the slave, in order (the last says what came last).
  std::vector<int> Functions(int slave) const;
  int32_t Actual(int slave, size_t axis) const;
  int32_t Target(int slave, size_t axis) const;
  void SetStatus(int slave, size_t axis, uint16_t value);
  int requests_served() const;

 private:
  struct SlaveState {
    FakeSlave config;
    modbus_mapping_t* registers = nullptr;
    std::vector<std::vector<int32_t>> received;
    std::vector<int> write_sizes;
    std::vector<std::pair<int, uint16_t>> single_writes;
    std::vector<int> functions;
  };

  FakeModbusDrive(std::vector<FakeSlave> slaves, FakeScript script);
  void ServeTcp();
  void ServeRtu();
  // Answers one request; returns false when the script says the server dies now.
  bool Handle(const uint8_t* request, int length);
  void StepPlant();
  SlaveState* Find(int id);
  const SlaveState& Get(int id) const;
  bool SleepUnlessStopped(int ms);

  std::vector<SlaveState> slaves_;
  FakeScript script_;
  modbus_t* ctx_ = nullptr;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  int pty_master_ = -1;
  int pty_slave_ = -1;
  int port_ = 0;
  std::string device_;
  int target_writes_ = 0;
  bool fault_started_ = false;
  bool slow_reply_served_ = false;
  int requests_ = 0;
  mutable std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace glidepath::drivers::testing
