// StepDirSink: turns each tick's setpoint change into step pulses and direction levels.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/digital_io.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/devices/setpoint_sink.h"

namespace glidepath {

// The two lines of one stepper driver. A step is a pulse Set(true) then Set(false), counted on the
// rising edge; the direction line is active while counting up. Pulse widths and the direction
// set-up time are the lines' business (a GPIO line waits in Set; a timer peripheral schedules).
struct StepDirLines {
  DigitalOutput* step = nullptr;
  DigitalOutput* direction = nullptr;
};

// The hardware-independent step generator. Per tick and axis it emits exactly |new - old| pulses,
// after setting the direction; the pulses of all axes are interleaved (each axis's pulses spread
// evenly over the tick's burst, as a line-drawing algorithm spreads them), so that the axes move
// together. position() counts the pulses that were emitted, so a failed line never loses a step
// from the books: the next Write starts from where the motor really is.
//
// This base class holds no storage; StepDirSink<kMaxAxes> below provides it and makes it a
// SetpointSink. (The base is not polymorphic: a core class with a virtual function defined in a
// .cc file would need RTTI data that the core, built without RTTI, does not emit.)
class StepDirSinkBase {
 public:
  // Returns:
  //   kOk: every pulse of the tick was emitted.
  //   kInvalidArgument: axes.size() is not axis_count().
  //   kUnavailable: a line could not be set; position() counts what was emitted up to then.
  Status Write(uint64_t tick, Span<const AxisSetpoint> axes);

  // Declares where axis `axis` is now (after homing, or at the start of a run), without pulses.
  // The direction line is set again before the next pulse.
  // Returns: kOk; kOutOfRange when `axis` >= axis_count().
  Status SetPosition(size_t axis, int32_t counts);

  size_t axis_count() const { return state_.size(); }
  // The motor position in counts: the setpoints' start plus every pulse emitted since.
  int32_t position(size_t axis) const { return state_[axis].position; }

 protected:
  struct AxisState {
    StepDirLines lines;
    int32_t position = 0;
    bool direction_known = false;  // false until the direction line has been set once
    bool direction_up = false;
    uint32_t pulses = 0;   // this tick's pulses still to emit
    uint64_t spread = 0;   // line-drawing accumulator for this tick
  };

  explicit StepDirSinkBase(Span<AxisState> state) : state_(state) {}
  ~StepDirSinkBase() = default;

 private:
  Status SetDirections(Span<const AxisSetpoint> axes);
  Status EmitPulses(uint32_t slots);

  Span<AxisState> state_;
};

// A StepDirSink for up to kMaxAxes axes, one StepDirLines per axis (both lines non-null).
template <int kMaxAxes = kDefaultMaxAxes>
class StepDirSink final : public StepDirSinkBase, public SetpointSink {
  static_assert(kMaxAxes > 0 && kMaxAxes <= 64, "kMaxAxes must be in 1..64");

 public:
  // Passing more lines than kMaxAxes, or a null line, is a bug.
  explicit StepDirSink(Span<const StepDirLines> lines)
      : StepDirSinkBase(Span<AxisState>(state_, lines.size())) {
    GLIDEPATH_ASSERT(lines.size() <= static_cast<size_t>(kMaxAxes));
    for (size_t i = 0; i < lines.size(); ++i) {
      GLIDEPATH_ASSERT(lines[i].step != nullptr && lines[i].direction != nullptr);
      state_[i].lines = lines[i];
    }
  }

  // See StepDirSinkBase::Write.
  Status Write(uint64_t tick, Span<const AxisSetpoint> axes) override {
    return StepDirSinkBase::Write(tick, axes);
  }

 private:
  AxisState state_[static_cast<size_t>(kMaxAxes)];
};

}  // namespace glidepath
