// PlanStreamSource: the plan's runtime (Stream: planner stage -> segment queue -> interpolator)
// as the simulation's TickSource.
#pragma once

// Built once the plan stage's Stream (host_sim/planner) is in the tree; until then this header
// declares nothing.
#if __has_include("glidepath/host/planner/stream.h")

#include <stddef.h>
#include <stdint.h>

#include <string>
#include <vector>

#include "glidepath/base/fixed.h"
#include "glidepath/host/planner/stream.h"
#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/tick_source.h"

namespace glidepath::host {

// Each Next() first runs the main loop's part (the planner stage fills the queue, unless the
// queue is being starved), then the tick interrupt's (one interpolator tick). RequestStop is
// the interpolator's controlled stop with each axis's a_max from `axes`, in counts per tick^2;
// the runtime stays stopped afterwards (nothing acknowledges the stop in a simulation).
class PlanStreamSource final : public TickSource {
 public:
  // `axes` in the plan's axis order; a_max may be absent when no fault asks for a stop.
  PlanStreamSource(Stream& stream, const std::vector<SimAxis>& axes);

  size_t axis_count() const override { return stream_.axis_count(); }
  uint64_t program_ticks() const override { return stream_.last_tick() + 1; }
  // Returns: the tick's status; kInvalidArgument for a wrong `out` size; the planner stage's
  // failure (never for a certified plan), with last_error() saying so.
  Result<TickStatus> Next(Span<AxisSetpoint> out) override;
  void SetFeeding(bool feeding) override { feeding_ = feeding; }
  // Returns: kOk, also when the stop needed more than the longest segment and was made harder
  // (last_error() says so); kInvalidArgument when an axis has no usable a_max (the runtime then
  // holds at once).
  Status RequestStop() override;
  uint64_t underrun_ticks() const override;
  const char* last_error() const override { return last_error_.c_str(); }

 private:
  Stream& stream_;
  std::vector<AccelQ32_32> stop_accel_;
  bool has_stop_accel_ = true;
  bool feeding_ = true;
  std::string last_error_;
};

}  // namespace glidepath::host

#endif  // __has_include("glidepath/host/planner/stream.h")
