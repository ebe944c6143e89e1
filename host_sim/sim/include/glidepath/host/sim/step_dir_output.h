// StepDirOutput: a stepper axis behind SetpointSink, each tick's setpoint change sent as step
// pulses and a direction level on two DigitalOutput lines.
#pragma once

#include <stdint.h>

#include "glidepath/devices/digital_io.h"
#include "glidepath/devices/setpoint_sink.h"

namespace glidepath::host {

// The pulse count of a tick is exactly the change of the setpoint, so that no step is lost or
// added; the direction line changes only between pulses, before the first pulse that needs it.
// (The drivers' step generator, which spaces the pulses in time, takes this place on hardware.)
class StepDirOutput final : public SetpointSink {
 public:
  StepDirOutput(DigitalOutput& step, DigitalOutput& dir) : step_(step), dir_(dir) {}

  // Sets where the motor stands (counts) without pulsing.
  void PowerUp(int32_t position) { position_ = position; }

  // Returns:
  //   kOk: all pulses sent.
  //   kInvalidArgument: not exactly one axis.
  //   kUnavailable: a line could not be driven; position() counts the pulses that went out.
  Status Write(uint64_t tick, Span<const AxisSetpoint> axes) override;

  int32_t position() const { return position_; }
  uint64_t pulses() const { return pulses_; }

 private:
  DigitalOutput& step_;
  DigitalOutput& dir_;
  int32_t position_ = 0;
  bool dir_known_ = false;
  bool forward_ = false;
  uint64_t pulses_ = 0;
};

}  // namespace glidepath::host
