// StepDirOutput: direction first, then one step pulse per count of setpoint change.
#include "glidepath/host/sim/step_dir_output.h"

namespace glidepath::host {

Status StepDirOutput::Write(uint64_t /*tick*/, Span<const AxisSetpoint> axes) {
  if (axes.size() != 1) return Status::InvalidArgument();
  const int64_t delta = static_cast<int64_t>(axes[0].position) - position_;
  if (delta == 0) return Status::Ok();
  const bool forward = delta > 0;
  if (!dir_known_ || forward != forward_) {
    GLIDEPATH_TRY(dir_.Set(forward));
    dir_known_ = true;
    forward_ = forward;
  }
  const int64_t count = forward ? delta : -delta;
  for (int64_t i = 0; i < count; ++i) {
    GLIDEPATH_TRY(step_.Set(true));
    GLIDEPATH_TRY(step_.Set(false));
    position_ += forward ? 1 : -1;
    ++pulses_;
  }
  return Status::Ok();
}

}  // namespace glidepath::host
