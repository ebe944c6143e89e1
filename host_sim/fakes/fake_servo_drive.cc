// FakeServoDrive: setpoints in, plant advanced per tick, following-error trip and injected faults.
#include "glidepath/host/fakes/fake_servo_drive.h"

#include <cmath>
#include <utility>

#include "glidepath/common/message_text.h"
namespace glidepath::host {

FakeServoDrive::FakeServoDrive(std::string axis_name, const ServoSettings& settings,
                               uint32_t tick_hz)
    : axis_name_(std::move(axis_name)), settings_(settings), tick_hz_(tick_hz),
      plant_(settings, tick_hz) {}

Status FakeServoDrive::Write(uint64_t /*tick*/, Span<const AxisSetpoint> axes) {
  if (axes.size() != 1) return Status::InvalidArgument();
  if (faulted()) return Status::Unavailable();
  target_ = axes[0].position;
  // Feed-forward arrives in counts per tick, Q16.16.
  feed_forward_ = static_cast<double>(axes[0].velocity.raw()) / 65536.0 * tick_hz_;
  written_this_tick_ = true;
  const double error = std::fabs(following_error());
  if (error > max_following_error_) max_following_error_ = error;
  if (error > settings_.following_error_limit) {
    fault_ = "following error " + MessageNumber(error) + " counts exceeds the drive's limit " +
             MessageNumber(settings_.following_error_limit) + " counts";
    return Status::Unavailable();
  }
  return Status::Ok();
}

void FakeServoDrive::PowerUp(double position) {
  plant_.Reset(position);
  target_ = position;
  feed_forward_ = 0.0;
  max_following_error_ = 0.0;
}

void FakeServoDrive::AdvanceTick() {
  // No setpoint this tick: a drive in position mode holds its last target.
  if (!written_this_tick_) feed_forward_ = 0.0;
  plant_.AdvanceTick(target_, feed_forward_);
  written_this_tick_ = false;
}

void FakeServoDrive::StopAnswering() {
  if (!faulted()) fault_ = "stopped answering (timeout)";
}

void FakeServoDrive::RaiseFault(const std::string& why) {
  if (!faulted()) fault_ = "reports a fault: " + why;
}

}  // namespace glidepath::host
