// ScriptedFaults: the scenario's "faults" played into any Machine, the fakes or a hardware rig.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <string>
#include <vector>

#include "glidepath/host/sim/faults.h"
#include "glidepath/host/sim/machine.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/tick_source.h"

namespace glidepath::host {

// Wraps `inner`: every call goes through, and from each fault's tick on the wrapper changes
// what the loop sees. `estop`: the e-stop reads pressed. `limit`: the axis stands on the
// switch of its `end` (absent: the one ahead of it, the end its last setpoint moved toward; max
// when standing). `drive_timeout`, `drive_error`: the axis is not written any more (its drive
// holds) and AxisFailure says "drive stopped answering (timeout)" or "drive reports a fault:
// MESSAGE". `starve`: the source stops being fed for the fault's duration.
class ScriptedFaults final : public Machine {
 public:
  ScriptedFaults(Machine& inner, const std::vector<Fault>& faults, const SimProgram& program, TickSource& source);

  size_t axis_count() const override { return inner_.axis_count(); }
  void BeginTick(uint64_t tick, std::vector<std::string>* fault_labels) override;
  Status Start(Span<const AxisSetpoint> start) override { return inner_.Start(start); }
  Result<bool> ReadEstop() override;
  Result<bool> ReadLimit(size_t axis, LimitEnd end) override;
  Status Write(uint64_t tick, Span<const AxisSetpoint> setpoints, const std::vector<bool>& live) override;
  Status SetTrigger(bool on) override { return inner_.SetTrigger(on); }
  void EndTick(uint64_t tick) override { inner_.EndTick(tick); }
  std::string AxisFailure(size_t axis) const override;
  MotorState Motor(size_t axis) const override { return inner_.Motor(axis); }
  Status Finish() override { return inner_.Finish(); }
  void Disable() override { inner_.Disable(); }
  std::string error() const override { return inner_.error(); }

 private:
  void Apply(const Fault& fault, std::vector<std::string>* fault_labels);

  Machine& inner_;
  const std::vector<Fault>& faults_;
  const SimProgram& program_;
  TickSource& source_;
  size_t next_ = 0;
  bool estop_ = false;
  std::vector<bool> on_min_, on_max_;
  std::vector<std::string> failure_;    // per axis, the scripted drive failure
  std::vector<int32_t> last_velocity_;  // raw, of the last setpoint written
  bool starving_ = false;
  uint64_t feed_resumes_at_ = 0;
};

}  // namespace glidepath::host
