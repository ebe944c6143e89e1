// ModbusDriver: a SetpointSink that streams target positions to Modbus servo drives.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/devices/setpoint_sink.h"
#include "glidepath/drivers/modbus/drive_fault.h"
#include "glidepath/drivers/modbus/link_budget.h"
#include "glidepath/drivers/modbus/modbus_map.h"

namespace glidepath::drivers {

class ModbusLink;

struct ModbusLinkCounters {
  uint64_t requests = 0;    // requests sent, tries included
  uint64_t retries = 0;
  uint64_t reconnects = 0;
  uint64_t timeouts = 0;
  uint64_t resyncs = 0;     // TCP sockets reopened after a timeout or a stray reply
};

// What the drives receive is exactly the decimated setpoint stream, whatever the timing:
// - synchronous (the TCP default): a send tick's Write returns when every drive has acknowledged;
// - pipelined (the RTU default, map link "pipelined"): a send tick's Write waits for the previous
//   send to end, reports its failure if it failed, and hands this send to the driver's sender
//   thread, so that a send spanning N ticks does not stall the tick loop. A failure then surfaces
//   at the next send tick's Write (or at Finish), one send later, always the same one.
// The first fault is sticky: every later call returns kUnavailable and fault() keeps the first
// cause. The caller then stops streaming and may call Disable(). Not thread-safe (the sender is
// internal); last_sent(), sends() and counters() are settled after Finish, Disable,
// ReadActualPositions or a failed call.
//
// Use:  ModbusDriver drive(LoadModbusMap(path), tick_hz);   // no I/O yet; warnings() is ready
//       drive.Open();  for (tick...) drive.Write(tick, axes);  drive.Finish();  drive.Disable();
class ModbusDriver final : public SetpointSink {
 public:
  ModbusDriver(ModbusMap map, uint32_t tick_hz);
  ~ModbusDriver();
  ModbusDriver(const ModbusDriver&) = delete;
  ModbusDriver& operator=(const ModbusDriver&) = delete;

  const ModbusMap& map() const { return map_; }
  size_t axis_count() const { return map_.axes.size(); }
  uint32_t send_every_ticks() const { return budget_.send_every_ticks; }
  const LinkBudget& budget() const { return budget_; }
  // Link-budget warnings, for the CLI to print before the run.
  const std::vector<std::string>& warnings() const { return budget_.warnings; }

  // Connect(), then Enable().
  // Returns: kOk; kUnavailable (fault() names the drive, the register and the error).
  Status Open();

  // Connects every link and reads every drive's status and actual position (a drive already in
  // fault does not start); initial_positions() is then known, and nothing is enabled yet.
  // Returns: kOk; kUnavailable (fault()).
  Status Connect();

  // After Connect: writes the enable sequences and starts the sender (pipelined).
  // Returns: kOk; kUnavailable (fault()).
  Status Enable();

  // Takes the setpoints of `tick`; on ticks that are multiples of send_every_ticks() writes every
  // slave's targets (one write-multiple-registers request per slave) and, on every
  // status_every_sends-th send, polls status and actual positions.
  // Returns:
  //   kOk: accepted (and, on a send tick, acknowledged by every drive).
  //   kInvalidArgument: axes.size() is not axis_count().
  //   kOutOfRange: a scaled position does not fit the drive's 32-bit register (a fault).
  //   kUnavailable: a drive did not answer, answered with an exception, reported its fault bit,
  //     or exceeded its following-error limit; or an earlier call failed. See fault().
  Status Write(uint64_t tick, Span<const AxisSetpoint> axes) override;

  // Ends a run: sends the last setpoints if decimation held them back, then polls until every
  // axis is within the map's settle tolerance of its last target.
  // Returns: kOk; kUnavailable (a drive failed, or did not settle in time: see fault()).
  Status Finish();

  // Reads every axis's actual position, in counts (the scale undone), in axis order.
  // Returns: kOk; kInvalidArgument (counts.size() != axis_count()); kUnavailable (see fault()).
  Status ReadActualPositions(Span<int32_t> counts);

  // Best effort, also after a fault: writes every enable register's "off" sequence, one try each
  // (point "off" at the drive's quick-stop command to let it ramp down on its own).
  // Returns: kOk; kUnavailable when a drive did not take it (disable_errors() says which).
  Status Disable();

  // Positions read by Open(), in counts: where the drives stood before the run.
  const std::vector<int32_t>& initial_positions() const { return initial_positions_; }
  // The positions last acknowledged by the drives (sent targets), in counts.
  const std::vector<int32_t>& last_sent() const { return last_sent_; }
  const std::optional<DriveFault>& fault() const { return fault_; }
  const std::vector<std::string>& disable_errors() const { return disable_errors_; }
  ModbusLinkCounters counters() const;  // summed over the links
  uint64_t sends() const { return sends_; }

 private:
  Status WriteTick(uint64_t tick, Span<const AxisSetpoint> axes);  // Write, before the fault is made sticky
  Status Fail(const DriveLayout& drive, int address, const std::string& role, const std::string& error);
  // Writes `targets` to every slave, then polls when due. Runs on the sender thread when pipelined.
  Status Send(const std::vector<int32_t>& targets);
  // Pipelined: waits until the sender is idle. Returns: kUnavailable when a send failed.
  Status WaitForSender();
  void SenderLoop();
  void StopSender();
  Status Poll(std::vector<int32_t>* actual);
  Status CheckStatus(const DriveLayout& drive, size_t axis, uint16_t status);

  ModbusMap map_;
  LinkBudget budget_;
  std::vector<std::unique_ptr<ModbusLink>> links_;  // one per map link (unused ones stay closed)
  bool connected_ = false;
  bool open_ = false;
  bool reported_ = false;            // Write returned the sender's failure: every later call fails
  std::vector<int32_t> pending_;     // the latest setpoints, in counts
  std::vector<uint16_t> scratch_;
  bool held_ = false;                // pending_ differs from what was last sent
  std::vector<int32_t> last_sent_;
  std::vector<int32_t> initial_positions_;
  uint64_t sends_ = 0;
  std::optional<DriveFault> fault_;
  std::atomic<bool> failed_{false};  // fault_ is set (readable from any thread)
  std::vector<std::string> disable_errors_;

  // The sender (pipelined): one send at a time, handed over under mutex_.
  std::thread sender_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool job_ = false;      // a send is waiting or running
  bool quit_ = false;
  std::vector<int32_t> job_targets_;
};

}  // namespace glidepath::drivers
