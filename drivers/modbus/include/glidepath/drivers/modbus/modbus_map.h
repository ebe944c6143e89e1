// ModbusMap: which drive holds which axis in which registers, and how the link behaves.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace glidepath::drivers {

enum class WordOrder { kHighFirst, kLowFirst };    // which 16-bit word of an int32 comes first
enum class RegisterTable { kHolding, kInput };     // read with function 3 or function 4

struct RegisterRef {
  int address = 0;  // 0-based protocol address (holding register 40001 is address 0)
  RegisterTable table = RegisterTable::kHolding;
};

// An enable (control) register: the values written in order at Open, and at Disable.
struct EnableRegister {
  int address = 0;
  std::vector<uint16_t> on;
  std::vector<uint16_t> off;
};

// The scale from setpoint counts to drive units: drive = counts * numerator / denominator,
// rounded to nearest (ties away from zero). A negative numerator reverses the axis.
struct Scale {
  int64_t numerator = 1;
  int64_t denominator = 1;
};

struct AxisMap {
  std::string name;
  int slave = 1;
  size_t link = 0;  // index into ModbusMap::links
  WordOrder word_order = WordOrder::kHighFirst;
  Scale scale;
  int target_register = 0;  // two holding registers: the 32-bit target position
  RegisterRef actual;       // two registers: the 32-bit actual position, same word order
  RegisterRef status;       // one register
  int fault_bit = 0;        // the status bit that means "faulted"
  bool has_fault_code = false;
  RegisterRef fault_code;   // read once when the fault bit is seen, for the message
  bool has_enable = false;
  EnableRegister enable;
  int64_t max_following_error = 0;  // counts between sent target and actual; 0 = not checked
};

enum class Transport { kTcp, kRtu };

// One connection: a TCP endpoint, or the one serial bus of an RTU map.
struct LinkMap {
  Transport transport = Transport::kTcp;
  std::string host;      // TCP
  int port = 502;        // TCP
  std::string device;    // RTU
  int baud = 19200;      // RTU
  char parity = 'E';     // RTU: 'N', 'E' or 'O' (Modbus's default is even parity)
  int data_bits = 8;     // RTU
  int stop_bits = 1;     // RTU
  std::string Label() const;  // "tcp 127.0.0.1:502", "rtu /dev/ttyUSB0"
};

// Timeouts, retries and the link budget, shared by every link of the map.
struct LinkTiming {
  int response_timeout_ms = 50;
  int byte_timeout_ms = 0;        // 0: the response timeout covers the whole reply
  int retries = 1;                // extra tries after a timeout, a broken connection or a garbled reply
  int reconnects = 3;             // how often over a run a broken link may be reopened
  int reconnect_delay_ms = 100;
  int reply_latency_us = 0;       // RTU budget: the drive's time to answer beyond the 3.5-character gap
  int send_every_ticks = 0;       // 0: computed from the link budget
  int status_every_sends = 1;     // poll status and actual position on every Nth send
  bool pipelined = false;         // a sender thread carries each send while the ticks go on
};

// What Finish() waits for: every axis within tolerance of its last target.
struct SettleRule {
  int64_t tolerance_counts = 0;
  int timeout_ms = 2000;
  int poll_interval_ms = 5;
};

// One slave: the axes written by one write-multiple-registers request, and what is polled.
struct DriveLayout {
  std::string label;           // the axis names joined by '+'
  size_t link = 0;
  int slave = 1;
  int target_start = 0;        // first register of the target block
  std::vector<size_t> axes;    // axis indices in register order; axis k's target is at start + 2k
  struct ReadBlock {
    RegisterTable table = RegisterTable::kHolding;
    int start = 0;
    int count = 0;
  };
  std::vector<ReadBlock> reads;        // contiguous runs of the status and actual registers
  std::vector<EnableRegister> enables; // distinct enable registers of the slave's axes
};

struct ModbusMap {
  std::string file;
  std::vector<LinkMap> links;
  LinkTiming timing;
  SettleRule settle;
  std::vector<AxisMap> axes;     // in the order setpoints arrive
  std::vector<DriveLayout> drives;
};

// Reads a map file (format: drivers/modbus/README.md). Throws InputError naming the file and the
// JSON pointer of the wrong field.
ModbusMap LoadModbusMap(const std::string& path);
// The same from parsed JSON; `file` is only used in messages.
ModbusMap ParseModbusMap(const nlohmann::json& json, const std::string& file);

}  // namespace glidepath::drivers
