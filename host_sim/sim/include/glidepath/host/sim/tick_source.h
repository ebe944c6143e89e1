// TickSource: where the simulation takes each tick's setpoints from (the plan's stream, or a test's).
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/result.h"
#include "glidepath/base/span.h"
#include "glidepath/devices/setpoint.h"

namespace glidepath::host {

// What the runtime is doing after a tick, as the interpolator reports it.
enum class SourceState : uint8_t {
  kRunning,   // on the program
  kUnderrun,  // the segment queue ran dry: holding the last position with zero velocity
  kStopping,  // a controlled stop is under way
  kStopped,   // at rest after a controlled stop; nothing more will move
  kFinished,  // the program's last tick has been emitted
};

const char* SourceStateName(SourceState state);

// What one tick was, besides its setpoints (the plan's TickInfo, as the simulation needs it).
struct TickStatus {
  SourceState state = SourceState::kRunning;
  uint32_t move = 0;     // the move, or the dwell after it, that the tick belongs to
  bool dwell = false;    // holding after a move
  bool trigger = false;  // the camera-trigger output is on (the first ticks of a dwell)
};

// The runtime as the simulation loop sees it: one call per tick, plus the two levers that faults
// pull (the feeding of the queue, and the controlled stop). Implemented by the plan stage's
// stream (planner stage -> segment queue -> interpolator) and by SampledSource for tests.
class TickSource {
 public:
  virtual ~TickSource() = default;

  virtual size_t axis_count() const = 0;

  // Ticks in the whole program (the last tick's index + 1): for the progress line and for the
  // loop's bound on how long a run may take.
  virtual uint64_t program_ticks() const = 0;

  // Produces the next tick's setpoints, one per axis, into `out` (axis_count() entries); the
  // first call gives tick 0, the start position.
  // Returns: what the tick was; a non-ok status when the runtime failed (the run ends with it;
  // the source's own message, if any, in last_error()).
  virtual Result<TickStatus> Next(Span<AxisSetpoint> out) = 0;

  // false: the main loop that feeds the segment queue stops (a starved queue); true: it resumes.
  virtual void SetFeeding(bool feeding) = 0;

  // Requests a controlled stop: every axis to rest within its a_max, all axes together, the
  // setpoints continuous. Repeating the request changes nothing.
  // Returns: kOk, or the runtime's status when it cannot stop (the run ends with it).
  virtual Status RequestStop() = 0;

  // Ticks spent underrun so far.
  virtual uint64_t underrun_ticks() const = 0;

  // Details of the last failure, or "".
  virtual const char* last_error() const { return ""; }
};

}  // namespace glidepath::host
