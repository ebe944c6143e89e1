// RigMachine: the drivers' HardwareRig (Modbus, GPIO) as the runtime loop's Machine.
#pragma once

#include <string>
#include <vector>

#include "glidepath/drivers/rig/hardware_rig.h"
#include "glidepath/host/sim/machine.h"

namespace glidepath::host::cli {

// Where the two sides meet, so that neither host_sim's stages nor the drivers know the other.
// A rig has one sink for every axis: a failed write fails every axis (the rig's error() for
// each), and the loop ends at once with every drive holding. Motor() is the last setpoint sent
// (a rig reports no feedback to the loop).
class RigMachine final : public Machine {
 public:
  explicit RigMachine(drivers::HardwareRig& rig, size_t axis_count);

  size_t axis_count() const override { return last_.size(); }
  void BeginTick(uint64_t /*tick*/, std::vector<std::string>* /*fault_labels*/) override {}
  Status Start(Span<const AxisSetpoint> start) override;
  Result<bool> ReadEstop() override;
  Result<bool> ReadLimit(size_t axis, LimitEnd end) override;
  Status Write(uint64_t tick, Span<const AxisSetpoint> setpoints, const std::vector<bool>& live) override;
  Status SetTrigger(bool on) override;
  void EndTick(uint64_t /*tick*/) override {}
  std::string AxisFailure(size_t /*axis*/) const override { return failure_; }
  MotorState Motor(size_t axis) const override { return {static_cast<double>(last_[axis]), 0.0, 0.0}; }
  Status Finish() override;
  void Disable() override;
  std::string error() const override { return rig_.error(); }

 private:
  drivers::HardwareRig& rig_;
  std::vector<int32_t> last_;
  std::string failure_;
  bool started_ = false;  // Start was tried: from then on Disable reaches the drives
};

}  // namespace glidepath::host::cli
