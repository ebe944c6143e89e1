// ScriptedFaults: each fault applied at its tick, on top of whatever machine runs underneath.
#include "glidepath/host/sim/scripted_faults.h"

#include <algorithm>
#include <cstdio>

#include "glidepath/base/assert.h"

namespace glidepath::host {

ScriptedFaults::ScriptedFaults(Machine& inner, const std::vector<Fault>& faults, const SimProgram& program,
                               TickSource& source)
    : inner_(inner), faults_(faults), program_(program), source_(source), on_min_(inner.axis_count(), false),
      on_max_(inner.axis_count(), false), failure_(inner.axis_count()), last_velocity_(inner.axis_count(), 0) {
  GLIDEPATH_ASSERT(program.axes.size() == inner.axis_count());
}

void ScriptedFaults::BeginTick(uint64_t tick, std::vector<std::string>* fault_labels) {
  inner_.BeginTick(tick, fault_labels);
  while (next_ < faults_.size() && faults_[next_].at_tick <= tick) {
    const Fault& fault = faults_[next_++];
    if (fault.type == FaultType::kStarve) feed_resumes_at_ = std::max(feed_resumes_at_, tick + fault.duration_ticks);
    Apply(fault, fault_labels);
  }
  if (starving_ && tick >= feed_resumes_at_) {
    source_.SetFeeding(true);
    starving_ = false;
  }
}

void ScriptedFaults::Apply(const Fault& fault, std::vector<std::string>* fault_labels) {
  const size_t axis = fault.axis >= 0 ? static_cast<size_t>(fault.axis) : 0;
  const std::string name = fault.axis >= 0 ? program_.axes[axis].name : "";
  std::string label;
  switch (fault.type) {
    case FaultType::kEstop:
      estop_ = true;
      label = "e-stop";
      break;
    case FaultType::kLimit: {
      const bool min = fault.end == FaultEnd::kMin || (fault.end == FaultEnd::kAhead && last_velocity_[axis] < 0);
      (min ? on_min_ : on_max_)[axis] = true;
      label = "limit " + name;
      break;
    }
    case FaultType::kDriveTimeout:
      if (failure_[axis].empty()) failure_[axis] = "drive stopped answering (timeout)";
      label = "timeout " + name;
      break;
    case FaultType::kDriveError:
      if (failure_[axis].empty()) failure_[axis] = "drive reports a fault: " + fault.message;
      label = "drive error " + name;
      break;
    case FaultType::kStarve: {
      source_.SetFeeding(false);
      starving_ = true;
      char text[48];
      std::snprintf(text, sizeof text, "starve %g s", fault.duration_s);
      label = text;
      break;
    }
  }
  if (fault_labels != nullptr) fault_labels->push_back(label);
}

Result<bool> ScriptedFaults::ReadEstop() {
  const Result<bool> inner = inner_.ReadEstop();
  if (!inner.ok()) return inner;
  return estop_ || *inner;
}

Result<bool> ScriptedFaults::ReadLimit(size_t axis, LimitEnd end) {
  const Result<bool> inner = inner_.ReadLimit(axis, end);
  if (!inner.ok()) return inner;
  return (end == LimitEnd::kMin ? on_min_ : on_max_)[axis] || *inner;
}

Status ScriptedFaults::Write(uint64_t tick, Span<const AxisSetpoint> setpoints, const std::vector<bool>& live) {
  if (setpoints.size() != failure_.size() || live.size() != failure_.size()) return Status::InvalidArgument();
  for (size_t i = 0; i < setpoints.size(); ++i) last_velocity_[i] = setpoints[i].velocity.raw();
  // A scripted dead drive is not written: it holds its last target, as a real one would.
  std::vector<bool> reachable = live;
  bool failed_now = false;
  for (size_t i = 0; i < reachable.size(); ++i) {
    if (failure_[i].empty() || !reachable[i]) continue;
    reachable[i] = false;
    failed_now = true;
  }
  const Status inner = inner_.Write(tick, setpoints, reachable);
  return failed_now ? Status::Unavailable() : inner;
}

std::string ScriptedFaults::AxisFailure(size_t axis) const {
  return failure_[axis].empty() ? inner_.AxisFailure(axis) : failure_[axis];
}

}  // namespace glidepath::host
