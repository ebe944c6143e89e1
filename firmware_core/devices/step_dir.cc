// StepDirSink: direction first, then the tick's pulses of all axes interleaved.
#include "glidepath/devices/step_dir.h"

namespace glidepath {

Status StepDirSinkBase::Write(uint64_t /*tick*/, Span<const AxisSetpoint> axes) {
  if (axes.size() != state_.size()) return Status::InvalidArgument();
  GLIDEPATH_TRY(SetDirections(axes));

  uint32_t slots = 0;
  for (size_t i = 0; i < state_.size(); ++i) {
    AxisState& axis = state_[i];
    const int64_t delta = static_cast<int64_t>(axes[i].position) - axis.position;
    // |delta| < 2^32 because both ends are int32.
    axis.pulses = static_cast<uint32_t>(delta < 0 ? -delta : delta);
    if (axis.pulses > slots) slots = axis.pulses;
  }
  if (slots == 0) return Status::Ok();
  for (size_t i = 0; i < state_.size(); ++i) {
    // Starting half-way centres each axis's pulses in the burst; the count stays exact.
    state_[i].spread = slots / 2;
  }
  return EmitPulses(slots);
}

Status StepDirSinkBase::SetPosition(size_t axis, int32_t counts) {
  if (axis >= state_.size()) return Status::OutOfRange();
  state_[axis].position = counts;
  state_[axis].direction_known = false;
  return Status::Ok();
}

Status StepDirSinkBase::SetDirections(Span<const AxisSetpoint> axes) {
  for (size_t i = 0; i < state_.size(); ++i) {
    AxisState& axis = state_[i];
    if (axes[i].position == axis.position) continue;
    const bool up = axes[i].position > axis.position;
    if (axis.direction_known && axis.direction_up == up) continue;
    // Until the line is known to be set, the old level is unknown: it counts as not set.
    axis.direction_known = false;
    GLIDEPATH_TRY(axis.lines.direction->Set(up));
    axis.direction_up = up;
    axis.direction_known = true;
  }
  return Status::Ok();
}

Status StepDirSinkBase::EmitPulses(uint32_t slots) {
  for (uint32_t slot = 0; slot < slots; ++slot) {
    // Which axes step in this slot: each axis gets `pulses` of the `slots` slots, evenly.
    uint64_t stepping = 0;  // bit i: axis i steps in this slot
    for (size_t i = 0; i < state_.size(); ++i) {
      AxisState& axis = state_[i];
      axis.spread += axis.pulses;
      if (axis.spread >= slots) {
        axis.spread -= slots;
        stepping |= uint64_t{1} << i;
      }
    }
    for (size_t i = 0; i < state_.size(); ++i) {
      if ((stepping >> i & 1u) == 0) continue;
      AxisState& axis = state_[i];
      GLIDEPATH_TRY(axis.lines.step->Set(true));
      axis.position += axis.direction_up ? 1 : -1;
    }
    for (size_t i = 0; i < state_.size(); ++i) {
      if ((stepping >> i & 1u) == 0) continue;
      GLIDEPATH_TRY(state_[i].lines.step->Set(false));
    }
  }
  return Status::Ok();
}

}  // namespace glidepath
