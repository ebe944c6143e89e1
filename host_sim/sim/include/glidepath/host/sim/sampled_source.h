// SampledSource: a TickSource over a precomputed trajectory, with a queue, underrun and a stop.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include <vector>

#include "glidepath/host/sim/sim_program.h"
#include "glidepath/host/sim/tick_source.h"

namespace glidepath::host {

// Streams unrounded positions (counts), sampled once per tick, as the runtime would: rounded to
// whole counts (ties away from zero) with the forward difference as velocity feed-forward. It
// models the queue between the feeding main loop and the tick: up to `lookahead_ticks` ahead
// are fed while feeding is on; when the queue runs dry the output holds with zero velocity
// (kUnderrun) and the program resumes where it was once fed again. RequestStop brings the axes
// to rest together: each axis's velocity falls linearly to zero over the time the slowest one
// needs at its stop acceleration, so that none exceeds its own (the stop leaves the path along
// its tangent, as the core's interpolator does). Dwell and trigger flags follow the moves' ticks
// as the plan's runtime gives them: a dwell on the ticks after a move's end, the trigger on the
// first ticks of its dwell.
class SampledSource final : public TickSource {
 public:
  // `samples` holds program_ticks * axis_count positions, tick-major. `stop_acceleration` has
  // one entry per axis in counts/s^2, all positive. `moves` in program order.
  SampledSource(size_t axis_count, std::vector<double> samples, uint32_t tick_hz,
                std::vector<double> stop_acceleration, uint64_t lookahead_ticks,
                std::vector<SimMove> moves = {});

  size_t axis_count() const override { return axis_count_; }
  uint64_t program_ticks() const override { return program_ticks_; }
  // Returns: the state after the tick; kInvalidArgument when `out` has the wrong size.
  Result<TickStatus> Next(Span<AxisSetpoint> out) override;
  void SetFeeding(bool feeding) override { feeding_ = feeding; }
  Status RequestStop() override;
  uint64_t underrun_ticks() const override { return underrun_ticks_; }

  // The unrounded position of program tick `tick` on `axis` (counts).
  double sample(uint64_t tick, size_t axis) const { return samples_[tick * axis_count_ + axis]; }

 private:
  void Emit(Span<AxisSetpoint> out, const double* position, const double* velocity);
  TickStatus Describe(SourceState state) const;

  size_t axis_count_;
  std::vector<double> samples_;
  uint64_t program_ticks_;
  std::vector<double> stop_acceleration_;  // counts/tick^2
  uint64_t lookahead_ticks_;
  uint32_t tick_hz_;
  std::vector<SimMove> moves_;

  bool started_ = false;
  bool feeding_ = true;
  uint64_t next_tick_ = 0;  // the program tick to emit next
  uint64_t fed_until_ = 0;  // program ticks below this are in the queue
  uint64_t program_tick_ = 0;  // the program tick last emitted
  uint64_t underrun_ticks_ = 0;
  SourceState state_ = SourceState::kRunning;

  // The stop: from stop_start_ with stop_velocity_ (counts/tick) down to zero over stop_ticks_.
  bool stop_requested_ = false;
  std::vector<double> stop_start_;
  std::vector<double> stop_velocity_;
  double stop_ticks_ = 0.0;
  uint64_t stop_elapsed_ = 0;
  std::vector<double> last_position_;
  std::vector<double> last_velocity_;
  std::vector<double> scratch_position_;
  std::vector<double> scratch_velocity_;
};

}  // namespace glidepath::host
