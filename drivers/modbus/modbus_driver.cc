// ModbusDriver: decimation, one write per slave, status polling, settling, controlled failure.
#include "glidepath/drivers/modbus/modbus_driver.h"

#include <chrono>
#include <cstdio>
#include <thread>
#include <utility>

#include "glidepath/base/assert.h"
#include "glidepath/drivers/modbus/register_codec.h"
#include "modbus_link.h"

namespace glidepath::drivers {

namespace {

std::string Role(const char* what, RegisterTable table) {
  return table == RegisterTable::kInput ? std::string(what) + ", input register" : std::string(what);
}

std::string Hex(unsigned value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", value);
  return text;
}

// The registers a poll read for one drive, looked up by table and address.
struct PolledRegisters {
  const DriveLayout* drive = nullptr;
  std::vector<std::vector<uint16_t>> blocks;

  uint16_t At(RegisterTable table, int address) const {
    for (size_t b = 0; b < drive->reads.size(); ++b) {
      const DriveLayout::ReadBlock& block = drive->reads[b];
      if (block.table == table && address >= block.start && address < block.start + block.count) {
        return blocks[b][static_cast<size_t>(address - block.start)];
      }
    }
    GLIDEPATH_ASSERT(false && "the layout reads every status and actual register");
    return 0;
  }
};

}  // namespace

ModbusDriver::ModbusDriver(ModbusMap map, uint32_t tick_hz)
    : map_(std::move(map)), budget_(PlanLinkBudget(map_, tick_hz)) {
  for (const LinkMap& link : map_.links) links_.push_back(std::make_unique<ModbusLink>(link, map_.timing));
  pending_.assign(map_.axes.size(), 0);
  last_sent_.assign(map_.axes.size(), 0);
}

ModbusDriver::~ModbusDriver() { StopSender(); }

void ModbusDriver::StopSender() {
  if (!sender_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  sender_.join();
}

void ModbusDriver::SenderLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return job_ || quit_; });
    if (quit_) return;
    lock.unlock();
    // The caller waits in WaitForSender before it touches the driver's state again.
    Send(job_targets_).IgnoreError();  // a failure is kept in fault_
    lock.lock();
    job_ = false;
    wake_.notify_all();
  }
}

Status ModbusDriver::WaitForSender() {
  if (sender_.joinable()) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [this] { return !job_; });
  }
  return fault_ ? Status::Unavailable() : Status::Ok();
}

ModbusLinkCounters ModbusDriver::counters() const {
  ModbusLinkCounters sum;
  for (const auto& link : links_) {
    sum.requests += link->counters().requests;
    sum.retries += link->counters().retries;
    sum.reconnects += link->counters().reconnects;
    sum.timeouts += link->counters().timeouts;
    sum.resyncs += link->counters().resyncs;
  }
  return sum;
}

Status ModbusDriver::Fail(const DriveLayout& drive, int address, const std::string& role, const std::string& error) {
  // One thread at a time gets here: the sender during a send, the caller while it is idle.
  if (!fault_) {
    fault_ = DriveFault{drive.label, drive.slave, links_[drive.link]->label(), address, role, error};
    failed_.store(true, std::memory_order_release);
  }
  return Status::Unavailable();
}

Status ModbusDriver::Open() {
  GLIDEPATH_TRY(Connect());
  return Enable();
}

Status ModbusDriver::Connect() {
  GLIDEPATH_ASSERT(!open_ && !connected_);
  if (fault_) return Status::Unavailable();
  for (const DriveLayout& drive : map_.drives) {
    std::string error;
    if (!links_[drive.link]->Open(&error)) return Fail(drive, -1, "", error);
  }
  std::vector<int32_t> actual;
  GLIDEPATH_TRY(Poll(&actual));
  initial_positions_ = actual;
  last_sent_ = actual;
  pending_ = actual;
  connected_ = true;
  return Status::Ok();
}

Status ModbusDriver::Enable() {
  GLIDEPATH_ASSERT(connected_ && !open_);
  if (fault_) return Status::Unavailable();
  for (const DriveLayout& drive : map_.drives) {
    for (const EnableRegister& enable : drive.enables) {
      for (uint16_t value : enable.on) {
        std::string error;
        if (!links_[drive.link]->WriteRegister(drive.slave, enable.address, value, false, &error)) {
          return Fail(drive, enable.address, "enable", "writing " + std::to_string(value) + ": " + error);
        }
      }
    }
  }
  open_ = true;
  if (map_.timing.pipelined) sender_ = std::thread([this] { SenderLoop(); });
  return Status::Ok();
}

Status ModbusDriver::Write(uint64_t tick, Span<const AxisSetpoint> axes) {
  const Status status = WriteTick(tick, axes);
  if (!status.ok() && status != Status::InvalidArgument()) reported_ = true;
  return status;
}

Status ModbusDriver::WriteTick(uint64_t tick, Span<const AxisSetpoint> axes) {
  if (axes.size() != map_.axes.size()) return Status::InvalidArgument();
  // Pipelined, the sender's failure is reported at the next send tick's WaitForSender, never
  // on whichever tick the sender thread happened to fail during: the same tick every run.
  if (reported_ || (!sender_.joinable() && failed_.load(std::memory_order_acquire))) return Status::Unavailable();
  GLIDEPATH_ASSERT(open_);
  for (size_t i = 0; i < axes.size(); ++i) {
    if (!CountsToDrive(axes[i].position, map_.axes[i].scale)) {
      if (!WaitForSender().ok()) return Status::Unavailable();  // the sender failed first
      for (const DriveLayout& drive : map_.drives) {
        for (size_t a : drive.axes) {
          if (a != i) continue;
          Fail(drive, map_.axes[i].target_register, "target position",
               "setpoint " + std::to_string(axes[i].position) + " counts at tick " + std::to_string(tick) +
                   " does not fit the drive's 32-bit register after scaling")
              .IgnoreError();  // the code to return is kOutOfRange, the fault is recorded
        }
      }
      return Status::OutOfRange();
    }
    pending_[i] = axes[i].position;
  }
  held_ = true;
  if (tick % budget_.send_every_ticks != 0) return Status::Ok();
  held_ = false;
  if (!sender_.joinable()) return Send(pending_);
  GLIDEPATH_TRY(WaitForSender());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_targets_ = pending_;
    job_ = true;
  }
  wake_.notify_all();
  return Status::Ok();
}

Status ModbusDriver::Send(const std::vector<int32_t>& targets) {
  for (const DriveLayout& drive : map_.drives) {
    scratch_.assign(2 * drive.axes.size(), 0);
    for (size_t k = 0; k < drive.axes.size(); ++k) {
      const AxisMap& axis = map_.axes[drive.axes[k]];
      // Checked in Write, so the conversion succeeds.
      PutInt32(*CountsToDrive(targets[drive.axes[k]], axis.scale), axis.word_order, &scratch_[2 * k]);
    }
    std::string error;
    if (!links_[drive.link]->WriteRegisters(drive.slave, drive.target_start, scratch_, false, &error)) {
      return Fail(drive, drive.target_start, "target position", error);
    }
  }
  last_sent_ = targets;
  ++sends_;
  if (sends_ % static_cast<uint64_t>(map_.timing.status_every_sends) != 0) return Status::Ok();
  return Poll(nullptr);
}

Status ModbusDriver::CheckStatus(const DriveLayout& drive, size_t axis_index, uint16_t status) {
  const AxisMap& axis = map_.axes[axis_index];
  if ((status >> axis.fault_bit & 1u) == 0) return Status::Ok();
  std::string error = "fault bit " + std::to_string(axis.fault_bit) + " is set (status " + Hex(status);
  if (axis.has_fault_code) {
    uint16_t code = 0;
    std::string why;
    if (links_[drive.link]->ReadRegisters(drive.slave, axis.fault_code.table, axis.fault_code.address, 1, &code,
                                          true, &why)) {
      error += ", fault code " + Hex(code) + " in register " + std::to_string(axis.fault_code.address);
    } else {
      error += ", fault code unreadable: " + why;
    }
  }
  return Fail(drive, axis.status.address, Role("status", axis.status.table), error + ")");
}

Status ModbusDriver::Poll(std::vector<int32_t>* actual) {
  if (actual != nullptr) actual->assign(map_.axes.size(), 0);
  for (const DriveLayout& drive : map_.drives) {
    PolledRegisters polled;
    polled.drive = &drive;
    for (const DriveLayout::ReadBlock& block : drive.reads) {
      polled.blocks.emplace_back(static_cast<size_t>(block.count));
      std::string error;
      if (!links_[drive.link]->ReadRegisters(drive.slave, block.table, block.start, block.count,
                                             polled.blocks.back().data(), false, &error)) {
        const bool status_block = [&] {
          for (size_t a : drive.axes) {
            const RegisterRef& s = map_.axes[a].status;
            if (s.table == block.table && s.address >= block.start && s.address < block.start + block.count) return true;
          }
          return false;
        }();
        return Fail(drive, block.start, Role(status_block ? "status" : "actual position", block.table), error);
      }
    }
    for (size_t a : drive.axes) {
      const AxisMap& axis = map_.axes[a];
      GLIDEPATH_TRY(CheckStatus(drive, a, polled.At(axis.status.table, axis.status.address)));
      const uint16_t words[2] = {polled.At(axis.actual.table, axis.actual.address),
                                 polled.At(axis.actual.table, axis.actual.address + 1)};
      const int32_t raw = GetInt32(words, axis.word_order);
      const std::optional<int32_t> counts = DriveToCounts(raw, axis.scale);
      if (!counts) {
        return Fail(drive, axis.actual.address, Role("actual position", axis.actual.table),
                    "value " + std::to_string(raw) + " does not fit 32-bit counts after scaling");
      }
      if (actual != nullptr) (*actual)[a] = *counts;
      const int64_t following = int64_t{*counts} - last_sent_[a];
      if (open_ && axis.max_following_error > 0 &&
          (following > axis.max_following_error || -following > axis.max_following_error)) {
        return Fail(drive, axis.actual.address, Role("actual position", axis.actual.table),
                    "axis \"" + axis.name + "\" is " + std::to_string(following) +
                        " counts from its target (actual " + std::to_string(*counts) + ", target " +
                        std::to_string(last_sent_[a]) + "), beyond its following-error limit of " +
                        std::to_string(axis.max_following_error));
      }
    }
  }
  return Status::Ok();
}

Status ModbusDriver::Finish() {
  GLIDEPATH_TRY(WaitForSender());
  GLIDEPATH_ASSERT(open_);
  if (held_) GLIDEPATH_TRY(Send(pending_));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(map_.settle.timeout_ms);
  std::vector<int32_t> actual;
  for (;;) {
    GLIDEPATH_TRY(Poll(&actual));
    size_t worst = 0;
    int64_t worst_error = -1;
    for (size_t i = 0; i < actual.size(); ++i) {
      const int64_t e = int64_t{actual[i]} - last_sent_[i];
      const int64_t magnitude = e < 0 ? -e : e;
      if (magnitude > worst_error) {
        worst_error = magnitude;
        worst = i;
      }
    }
    if (worst_error <= map_.settle.tolerance_counts) return Status::Ok();
    if (std::chrono::steady_clock::now() >= deadline) {
      for (const DriveLayout& drive : map_.drives) {
        for (size_t a : drive.axes) {
          if (a != worst) continue;
          const AxisMap& axis = map_.axes[a];
          return Fail(drive, axis.actual.address, Role("actual position", axis.actual.table),
                      "axis \"" + axis.name + "\" did not settle within " + std::to_string(map_.settle.timeout_ms) +
                          " ms (actual " + std::to_string(actual[a]) + ", target " + std::to_string(last_sent_[a]) +
                          " counts, tolerance " + std::to_string(map_.settle.tolerance_counts) + ")");
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(map_.settle.poll_interval_ms));
  }
}

Status ModbusDriver::ReadActualPositions(Span<int32_t> counts) {
  if (counts.size() != map_.axes.size()) return Status::InvalidArgument();
  GLIDEPATH_TRY(WaitForSender());
  std::vector<int32_t> actual;
  GLIDEPATH_TRY(Poll(&actual));
  for (size_t i = 0; i < actual.size(); ++i) counts[i] = actual[i];
  return Status::Ok();
}

Status ModbusDriver::Disable() {
  WaitForSender().IgnoreError();  // disabling is wanted after a failed send too
  disable_errors_.clear();
  for (const DriveLayout& drive : map_.drives) {
    for (const EnableRegister& enable : drive.enables) {
      for (uint16_t value : enable.off) {
        std::string error;
        if (!links_[drive.link]->WriteRegister(drive.slave, enable.address, value, true, &error)) {
          const DriveFault why{drive.label, drive.slave, links_[drive.link]->label(), enable.address, "enable",
                               "writing " + std::to_string(value) + ": " + error};
          disable_errors_.push_back(why.Message());
          break;  // the rest of this sequence would not make sense
        }
      }
    }
  }
  return disable_errors_.empty() ? Status::Ok() : Status::Unavailable();
}

}  // namespace glidepath::drivers
