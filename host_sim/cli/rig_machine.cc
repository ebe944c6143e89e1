// RigMachine: start, write, lines by role, settle and disable, through the HardwareRig.
#include "rig_machine.h"

namespace glidepath::host::cli {

RigMachine::RigMachine(drivers::HardwareRig& rig, size_t axis_count) : rig_(rig), last_(axis_count, 0) {}

Status RigMachine::Start(Span<const AxisSetpoint> start) {
  for (size_t i = 0; i < start.size() && i < last_.size(); ++i) last_[i] = start[i].position;
  started_ = true;
  return rig_.Start(Span<const int32_t>(last_.data(), last_.size()));
}

Result<bool> RigMachine::ReadEstop() { return rig_.estop() == nullptr ? Result<bool>(false) : rig_.estop()->Read(); }

Result<bool> RigMachine::ReadLimit(size_t axis, LimitEnd end) {
  DigitalInput* line = end == LimitEnd::kMin ? rig_.limit_min(axis) : rig_.limit_max(axis);
  return line == nullptr ? Result<bool>(false) : line->Read();
}

Status RigMachine::Write(uint64_t tick, Span<const AxisSetpoint> setpoints, const std::vector<bool>& /*live*/) {
  if (!failure_.empty()) return Status::Unavailable();
  if (!rig_.sink().Write(tick, setpoints).ok()) {
    failure_ = rig_.error();
    if (failure_.empty()) failure_ = "the rig did not accept the setpoints";
    return Status::Unavailable();
  }
  for (size_t i = 0; i < setpoints.size() && i < last_.size(); ++i) last_[i] = setpoints[i].position;
  return Status::Ok();
}

Status RigMachine::SetTrigger(bool on) { return rig_.trigger() == nullptr ? Status::Ok() : rig_.trigger()->Set(on); }

Status RigMachine::Finish() { return rig_.Finish(); }

void RigMachine::Disable() {
  if (started_) rig_.Stop();
}

}  // namespace glidepath::host::cli
