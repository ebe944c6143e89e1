// SimRig: builds the fakes from the plant settings and advances them tick by tick.
#include "glidepath/host/sim/sim_rig.h"

#include <algorithm>
#include <cmath>

#include "glidepath/base/assert.h"
#include "glidepath/host/fakes/tick_time.h"

namespace glidepath::host {

SimRig::SimRig(const SimProgram& program, const PlantConfig& plants)
    : tick_hz_(program.tick_hz), window_(std::max<size_t>(1, program.tick_hz / 100)) {
  GLIDEPATH_ASSERT(plants.axes.size() == program.axes.size());
  estop_ = &gpio_.AddInput("estop");
  trigger_ = &gpio_.AddOutput("trigger");
  axes_.resize(program.axes.size());
  for (const SimAxis& axis : program.axes) names_.push_back(axis.name);
  for (size_t i = 0; i < axes_.size(); ++i) {
    const std::string& name = program.axes[i].name;
    Axis& axis = axes_[i];
    axis.limit_min = &gpio_.AddInput("limit_min." + name);
    axis.limit_max = &gpio_.AddInput("limit_max." + name);
    axis.enable = &gpio_.AddOutput("enable." + name);
    if (plants.axes[i].stepper) {
      FakeOutputLine& step = gpio_.AddOutput("step." + name);
      FakeOutputLine& dir = gpio_.AddOutput("dir." + name);
      const StepDirLines lines{&step, &dir};
      axis.step_output = std::make_unique<StepDirSink<1>>(Span<const StepDirLines>(&lines, 1));
      axis.stepper = std::make_unique<FakeStepper>(name, step, dir, plants.axes[i].stepper_settings,
                                                   tick_hz_);
      axis.history.assign(2 * window_ + 1, 0);
    } else {
      axis.servo = std::make_unique<FakeServoDrive>(name, plants.axes[i].servo, tick_hz_);
    }
    if (plants.axes[i].resonance)
      axis.load = std::make_unique<SpringLoad>(*plants.axes[i].resonance, tick_hz_);
  }
}

MotorState SimRig::Motor(size_t axis) const {
  MotorState motor{position(axis), velocity(axis), acceleration(axis)};
  if (const SpringLoad* load = axes_[axis].load.get()) {
    motor.has_load = true;
    motor.load_position = load->position();
  }
  return motor;
}

bool SimRig::has_loads() const {
  return std::any_of(axes_.begin(), axes_.end(), [](const Axis& a) { return a.load != nullptr; });
}

Status SimRig::Finish() {
  settle_ticks_ = 0;
  for (const Axis& a : axes_) {
    if (a.load)
      settle_ticks_ = std::max(settle_ticks_, ResonanceSettleTicks(a.load->settings(), tick_hz_));
  }
  // The ticks after the program: no setpoint arrives, so each drive holds its last target and
  // a stepper takes no step; the loads ring down on their carriages (a drive limit acting on a
  // load's servo then still counts in its saturated ticks).
  for (uint64_t k = 0; k < settle_ticks_; ++k) {
    for (Axis& a : axes_) {
      if (!a.load) continue;  // nothing of the others is reported after the program
      if (a.servo) a.servo->AdvanceTick();
      a.load->AdvanceTick(a.carriage());
      a.settle_peak = std::max(a.settle_peak, std::fabs(a.load->deflection()));
    }
  }
  return Status::Ok();
}

SetpointSink& SimRig::sink(size_t axis) {
  if (axes_[axis].servo) return *axes_[axis].servo;
  return *axes_[axis].step_output;
}

void SimRig::BeginTick(uint64_t tick, std::vector<std::string>* /*fault_labels*/) {
  gpio_.set_time_ns(TickInstantNs(tick, tick_hz_));
}

Status SimRig::Start(Span<const AxisSetpoint> start) {
  if (start.size() != axes_.size()) return Status::InvalidArgument();
  for (size_t i = 0; i < axes_.size(); ++i) PowerUp(i, start[i].position);
  for (size_t i = 0; i < axes_.size(); ++i) {
    if (!axes_[i].enable->Set(true).ok()) {
      error_ = "the enable output of axis \"" + names_[i] + "\" could not be driven";
      return Status::Unavailable();
    }
  }
  return Status::Ok();
}

Result<bool> SimRig::ReadLimit(size_t axis, LimitEnd end) {
  return (end == LimitEnd::kMin ? axes_[axis].limit_min : axes_[axis].limit_max)->Read();
}

Status SimRig::Write(uint64_t tick, Span<const AxisSetpoint> setpoints, const std::vector<bool>& live) {
  if (setpoints.size() != axes_.size() || live.size() != axes_.size()) return Status::InvalidArgument();
  bool ok = true;
  for (size_t i = 0; i < axes_.size(); ++i) {
    if (!live[i]) continue;
    if (!sink(i).Write(tick, Span<const AxisSetpoint>(setpoints.data() + i, 1)).ok()) {
      if (Failure(i).empty()) axes_[i].refused = "did not accept the setpoint";
      ok = false;
    }
  }
  return ok ? Status::Ok() : Status::Unavailable();
}

void SimRig::Disable() {
  // Best effort on the way out: a line that cannot be driven changes nothing now.
  for (Axis& a : axes_) a.enable->Set(false).IgnoreError();
}

void SimRig::PowerUp(size_t axis, int32_t position) {
  Axis& a = axes_[axis];
  if (a.servo) {
    a.servo->PowerUp(position);
  } else {
    // Axis 0 of a one-axis sink: cannot be out of range.
    a.step_output->SetPosition(0, position).IgnoreError();
    a.stepper->PowerUp(position);
    std::fill(a.history.begin(), a.history.end(), position);
  }
  if (a.load) a.load->Reset(position);
}

void SimRig::AdvanceTick(uint64_t tick) {
  for (Axis& a : axes_) {
    if (a.servo) {
      a.servo->AdvanceTick();
    } else {
      a.stepper->EndTick(tick);
      // history[history_at] is now; k ticks ago is k slots back in the ring.
      const size_t n = a.history.size();
      a.history_at = (a.history_at + 1) % n;
      a.history[a.history_at] = a.stepper->position();
      const int64_t now = a.history[a.history_at];
      const int64_t one = a.history[(a.history_at + n - window_) % n];
      const int64_t two = a.history[(a.history_at + n - 2 * window_) % n];
      const double window_s = static_cast<double>(window_) / tick_hz_;
      a.velocity = static_cast<double>(now - one) / window_s;
      a.acceleration = static_cast<double>(now - 2 * one + two) / (window_s * window_s);
    }
    if (a.load) a.load->AdvanceTick(a.carriage());
  }
}

double SimRig::position(size_t axis) const { return axes_[axis].carriage(); }

double SimRig::velocity(size_t axis) const {
  const Axis& a = axes_[axis];
  return a.servo ? a.servo->velocity() : a.velocity;
}

double SimRig::acceleration(size_t axis) const {
  const Axis& a = axes_[axis];
  return a.servo ? a.servo->acceleration() : a.acceleration;
}

std::string SimRig::Failure(size_t axis) const {
  const Axis& a = axes_[axis];
  if (a.servo && !a.servo->fault().empty()) return "drive " + a.servo->fault();
  if (a.stepper && a.stepper->violated()) return "stepper fault: " + a.stepper->violation();
  return a.refused;
}

}  // namespace glidepath::host
