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
#include "glidepath/host/sim/plant_config.h"
#include "glidepath/host/sim/sim_program.h"

namespace glidepath::host {

// Lines, by name: inputs "estop" and "limit.AXIS"; outputs "trigger", "enable.AXIS", and for a
// stepper axis "step.AXIS" and "dir.AXIS". The runtime side sees only the device interfaces
// (SetpointSink per axis, DigitalInput, DigitalOutput); the test side reaches the fakes. A
// stepper axis is the core's own step generator (StepDirSink) on the fake lines, with a
// FakeStepper listening to them.
class SimRig {
 public:
  SimRig(const SimProgram& program, const PlantConfig& plants);

  size_t axis_count() const { return axes_.size(); }
  bool is_stepper(size_t axis) const { return axes_[axis].stepper != nullptr; }

  // Runtime side.
  SetpointSink& sink(size_t axis);
  DigitalInput& estop_input() { return *estop_; }
  DigitalInput& limit_input(size_t axis) { return *axes_[axis].limit; }
  DigitalOutput& trigger_output() { return *trigger_; }
  DigitalOutput& enable_output(size_t axis) { return *axes_[axis].enable; }

  // Test side: the world.
  void PowerUp(size_t axis, int32_t position);  // motor at rest at `position` counts
  void AdvanceTick(uint64_t tick);              // the motors follow for one tick
  double position(size_t axis) const;            // counts
  // counts/s and counts/s^2; for a stepper, from the steps counted over 10 ms windows (the
  // velocity over the last window, the acceleration between the last two), so they lag by
  // about 10 ms and 20 ms.
  double velocity(size_t axis) const;
  double acceleration(size_t axis) const;
  // The axis's device failure (a faulted drive, a stalled stepper), or "".
  std::string Failure(size_t axis) const;

  FakeGpioBank& gpio() { return gpio_; }
  FakeServoDrive* servo(size_t axis) { return axes_[axis].servo.get(); }
  FakeStepper* stepper(size_t axis) { return axes_[axis].stepper.get(); }
  StepDirSink<1>* step_output(size_t axis) { return axes_[axis].step_output.get(); }

 private:
  struct Axis {
    std::unique_ptr<FakeServoDrive> servo;
    std::unique_ptr<StepDirSink<1>> step_output;
    std::unique_ptr<FakeStepper> stepper;
    FakeInputLine* limit = nullptr;
    FakeOutputLine* enable = nullptr;
    // Stepper: positions at the ends of the last 2 * window ticks, for a rate that is not just
    // the whole steps of one tick (which would make the acceleration pure quantization noise).
    std::vector<int64_t> history;
    size_t history_at = 0;
    double velocity = 0.0;
    double acceleration = 0.0;
  };

  FakeGpioBank gpio_;
  FakeInputLine* estop_ = nullptr;
  FakeOutputLine* trigger_ = nullptr;
  std::vector<Axis> axes_;
  uint32_t tick_hz_;
  size_t window_;  // ticks in the stepper rate window (10 ms)
};

}  // namespace glidepath::host
