// FakeStepper: a stepper driver on two fake output lines, counting steps and checking their rate.
#pragma once

#include <stdint.h>

#include <string>

#include "glidepath/host/fakes/fake_gpio.h"

namespace glidepath::host {

struct StepperSettings {
  double max_step_hz = 100000.0;  // the most steps per second the driver and motor follow
};

// Listens to a step line and a direction line as a stepper driver's inputs would: each
// activation of `step` is one step, forward while `dir` is active, backward otherwise. The rate
// is checked per tick (EndTick): the steps that arrived in one tick, times the tick rate, must
// not exceed max_step_hz, since a motor driven faster stalls and loses its position. A direction
// change while the step line is active is a timing violation too. The first violation is kept.
class FakeStepper {
 public:
  FakeStepper(std::string axis_name, FakeOutputLine& step, FakeOutputLine& dir,
              const StepperSettings& settings, uint32_t tick_hz);
  FakeStepper(const FakeStepper&) = delete;
  FakeStepper& operator=(const FakeStepper&) = delete;

  // Test side: the world. Closes the current tick's step count.
  void EndTick(uint64_t tick);

  // Sets the motor's position (power-up), in steps.
  void PowerUp(int64_t position) { position_ = position; }

  int64_t position() const { return position_; }
  uint64_t forward_steps() const { return forward_steps_; }
  uint64_t backward_steps() const { return backward_steps_; }
  double peak_step_hz() const { return peak_step_hz_; }
  double velocity() const { return last_tick_steps_ * static_cast<double>(tick_hz_); }  // steps/s
  bool violated() const { return !violation_.empty(); }
  const std::string& violation() const { return violation_; }
  uint64_t violations() const { return violations_; }
  const std::string& axis_name() const { return axis_name_; }

 private:
  void OnStep(bool active);
  void OnDirection();
  void Violate(const std::string& what);

  std::string axis_name_;
  FakeOutputLine& step_;
  FakeOutputLine& dir_;
  StepperSettings settings_;
  uint32_t tick_hz_;
  int64_t position_ = 0;
  uint64_t forward_steps_ = 0;
  uint64_t backward_steps_ = 0;
  int64_t tick_steps_ = 0;       // signed steps in the tick being counted
  uint64_t tick_pulses_ = 0;     // pulses in the tick being counted
  int64_t last_tick_steps_ = 0;
  double peak_step_hz_ = 0.0;
  std::string violation_;
  uint64_t violations_ = 0;
};

}  // namespace glidepath::host
