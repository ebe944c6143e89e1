// FakeServoDrive: one servo axis behind SetpointSink, a ServoPlant inside, faults on demand.
#pragma once

#include <stdint.h>

#include <string>

#include "glidepath/devices/setpoint_sink.h"
#include "glidepath/host/fakes/servo_plant.h"

namespace glidepath::host {

// Like a drive in cyclic synchronous position mode: each Write hands it the tick's target and
// velocity feed-forward, and over the tick that follows (AdvanceTick, the test side's "time
// passes") the motor follows target + feed-forward * t. A tick without a Write holds the last
// target. The drive trips when its following error exceeds the limit, or when the test makes it
// stop answering or raise a fault; from then on every Write fails and fault() says why.
class FakeServoDrive final : public SetpointSink {
 public:
  FakeServoDrive(std::string axis_name, const ServoSettings& settings, uint32_t tick_hz);

  // Returns:
  //   kOk: accepted.
  //   kInvalidArgument: not exactly one axis.
  //   kUnavailable: the drive does not answer or is faulted (see fault()); the setpoint is dropped.
  Status Write(uint64_t tick, Span<const AxisSetpoint> axes) override;

  // Test side: the world.
  void PowerUp(double position);  // at rest at `position`, target there too
  void AdvanceTick();

  // Test side: what a scope on the motor would show (counts, counts/s, counts/s^2).
  double position() const { return plant_.position(); }
  double velocity() const { return plant_.velocity(); }
  double acceleration() const { return plant_.acceleration(); }
  double target() const { return target_; }
  double following_error() const { return target_ - plant_.position(); }
  double max_following_error() const { return max_following_error_; }
  uint64_t saturated_ticks() const { return plant_.saturated_ticks(); }
  const ServoSettings& settings() const { return settings_; }

  // Test side: faults.
  void StopAnswering();                    // as a drive whose link went dead
  void RaiseFault(const std::string& why);  // as a drive that reports an alarm
  bool faulted() const { return !fault_.empty(); }
  const std::string& fault() const { return fault_; }
  const std::string& axis_name() const { return axis_name_; }

 private:
  std::string axis_name_;
  ServoSettings settings_;
  uint32_t tick_hz_;
  ServoPlant plant_;
  double target_ = 0.0;
  double feed_forward_ = 0.0;  // counts/s, for the tick after the last Write
  bool written_this_tick_ = false;
  double max_following_error_ = 0.0;
  std::string fault_;
};

}  // namespace glidepath::host
