// SimRig: the fake machine: a servo drive or a step/dir stepper per axis, and the GPIO lines.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <memory>
#include <string>
#include <vector>

#include "glidepath/devices/step_dir.h"
#include "glidepath/host/fakes/fake_gpio.h"
#include "glidepath/host/fakes/fake_servo_drive.h"
#include "glidepath/host/fakes/fake_stepper.h"
#include "glidepath/host/fakes/spring_load.h"
#include "glidepath/host/sim/machine.h"
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sim_program.h"

namespace glidepath::host {

// Lines, by name: inputs "estop", "limit_min.AXIS" and "limit_max.AXIS"; outputs "trigger",
// "enable.AXIS", and for a stepper axis "step.AXIS" and "dir.AXIS". The runtime loop sees the
// Machine (per axis a SetpointSink, the lines as DigitalInput / DigitalOutput); the test side
// reaches the fakes. A stepper axis is the core's own step generator (StepDirSink) on the fake
// lines, with a FakeStepper listening to them. An axis with a resonance carries a SpringLoad
// on its motor (the servo's position, or the stepper's steps).
class SimRig final : public Machine {
 public:
  SimRig(const SimProgram& program, const PlantConfig& plants);

  bool is_stepper(size_t axis) const { return axes_[axis].stepper != nullptr; }

  // The Machine: Start powers every motor up at rest at its start setpoint and drives the
  // enable lines; Write writes each live axis's sink; EndTick lets the motors follow one tick.
  size_t axis_count() const override { return axes_.size(); }
  void BeginTick(uint64_t tick, std::vector<std::string>* fault_labels) override;
  Status Start(Span<const AxisSetpoint> start) override;
  Result<bool> ReadEstop() override { return estop_->Read(); }
  Result<bool> ReadLimit(size_t axis, LimitEnd end) override;
  Status Write(uint64_t tick, Span<const AxisSetpoint> setpoints, const std::vector<bool>& live) override;
  Status SetTrigger(bool on) override { return trigger_->Set(on); }
  void EndTick(uint64_t tick) override { AdvanceTick(tick); }
  std::string AxisFailure(size_t axis) const override { return Failure(axis); }
  MotorState Motor(size_t axis) const override;
  // The motors follow on their own; where a load rings, the rig keeps watching it for the settle
  // window (ResonanceSettleTicks of the slowest-decaying load) with every target held, and keeps
  // each load's largest |deflection| over that window (settle_peak).
  Status Finish() override;
  void Disable() override;
  std::string error() const override { return error_; }

  // The runtime side of one axis: its drive, or the core's step generator.
  SetpointSink& sink(size_t axis);

  // Test side: the world.
  void PowerUp(size_t axis, int32_t position);  // motor at rest at `position` counts
  void AdvanceTick(uint64_t tick);              // the motors follow for one tick
  double position(size_t axis) const;            // counts
  // counts/s and counts/s^2; for a stepper, from the steps counted over 10 ms windows (the
  // velocity over the last window, the acceleration between the last two), so they lag by
  // about 10 ms and 20 ms.
  double velocity(size_t axis) const;
  double acceleration(size_t axis) const;
  // The axis's device failure (a faulted drive, a stalled stepper, a sink that refused), or "".
  std::string Failure(size_t axis) const;

  // The load on the axis's carriage (nullptr: none), and what Finish saw of it: the largest
  // |load - carriage| (counts) over the settle_ticks it watched (0 before Finish).
  const SpringLoad* load(size_t axis) const { return axes_[axis].load.get(); }
  bool has_loads() const;
  double settle_peak(size_t axis) const { return axes_[axis].settle_peak; }
  uint64_t settle_ticks() const { return settle_ticks_; }

  FakeGpioBank& gpio() { return gpio_; }
  FakeServoDrive* servo(size_t axis) { return axes_[axis].servo.get(); }
  FakeStepper* stepper(size_t axis) { return axes_[axis].stepper.get(); }
  StepDirSink<1>* step_output(size_t axis) { return axes_[axis].step_output.get(); }

 private:
  struct Axis {
    std::unique_ptr<FakeServoDrive> servo;
    std::unique_ptr<StepDirSink<1>> step_output;
    std::unique_ptr<FakeStepper> stepper;
    std::unique_ptr<SpringLoad> load;
    double settle_peak = 0.0;
    double carriage() const {  // counts: the motor a load rides on
      return servo ? servo->position() : static_cast<double>(stepper->position());
    }
    FakeInputLine* limit_min = nullptr;
    FakeInputLine* limit_max = nullptr;
    FakeOutputLine* enable = nullptr;
    // Stepper: positions at the ends of the last 2 * window ticks, for a rate that is not just
    // the whole steps of one tick (which would make the acceleration pure quantization noise).
    std::vector<int64_t> history;
    size_t history_at = 0;
    double velocity = 0.0;
    double acceleration = 0.0;
    std::string refused;  // the sink refused a setpoint without a fault of its own
  };

  FakeGpioBank gpio_;
  FakeInputLine* estop_ = nullptr;
  FakeOutputLine* trigger_ = nullptr;
  std::vector<Axis> axes_;
  uint32_t tick_hz_;
  size_t window_;  // ticks in the stepper rate window (10 ms)
  uint64_t settle_ticks_ = 0;
  std::vector<std::string> names_;
  std::string error_;
};

}  // namespace glidepath::host
