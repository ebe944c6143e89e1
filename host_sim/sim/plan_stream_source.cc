// PlanStreamSource: Fill before each Tick while fed, RunState to SourceState, the stop's limits.
#include "glidepath/host/sim/plan_stream_source.h"

#if __has_include("glidepath/host/planner/stream.h")

#include <cmath>

namespace glidepath::host {

namespace {

SourceState FromRunState(RunState state) {
  switch (state) {
    case RunState::kIdle:
    case RunState::kMoving: return SourceState::kRunning;
    case RunState::kUnderrun: return SourceState::kUnderrun;
    case RunState::kFinished: return SourceState::kFinished;
    case RunState::kStopping: return SourceState::kStopping;
    case RunState::kStopped: return SourceState::kStopped;
  }
  return SourceState::kRunning;
}

}  // namespace

PlanStreamSource::PlanStreamSource(Stream& stream, const std::vector<SimAxis>& axes) : stream_(stream) {
  const double tick_s = 1.0 / stream.tick_hz();
  for (const SimAxis& axis : axes) {
    if (!axis.a_max) {
      has_stop_accel_ = false;
      stop_accel_.push_back(AccelQ32_32::FromRaw(0));
      continue;
    }
    // counts per tick^2 in Q32.32, rounded down so that the stop never exceeds a_max.
    const double raw = std::floor(*axis.a_max * axis.counts_per_unit * tick_s * tick_s * 4294967296.0);
    stop_accel_.push_back(AccelQ32_32::FromRaw(static_cast<int64_t>(raw)));
  }
}

Result<TickStatus> PlanStreamSource::Next(Span<AxisSetpoint> out) {
  if (out.size() != axis_count()) return Status::InvalidArgument();
  HostPlanRunner& runner = stream_.runner();
  if (feeding_) {
    const Status filled = runner.Fill();
    // kUnavailable: a stop is pending and nothing may be queued; not a failure.
    if (!filled.ok() && filled != Status::Unavailable()) {
      last_error_ = std::string("the core's planner stage failed: ") + filled.name();
      return filled;
    }
  }
  const TickInfo info = runner.Tick(out);
  TickStatus status;
  status.state = FromRunState(info.state);
  status.move = info.move;
  status.dwell = info.dwell;
  status.trigger = info.trigger;
  return status;
}

Status PlanStreamSource::RequestStop() {
  auto& interpolator = stream_.runner().interpolator();
  if (!has_stop_accel_) {
    interpolator.HoldNow();
    last_error_ = "an axis has no a_max: held at once";
    return Status::InvalidArgument();
  }
  const Status status = interpolator.RequestStop(Span<const AccelQ32_32>(stop_accel_.data(), stop_accel_.size()));
  if (status == Status::OutOfRange()) {
    last_error_ = "the stop within a_max would outlast the longest segment; stopped harder";
    return Status::Ok();
  }
  if (status == Status::Overflow()) {
    last_error_ = "the stopping distance would leave the position range; held at once";
    return Status::Ok();
  }
  if (status == Status::InvalidArgument()) {
    interpolator.HoldNow();
    last_error_ = "an axis's a_max is below the smallest stop acceleration the core accepts: held at once";
  }
  return status;
}

uint64_t PlanStreamSource::underrun_ticks() const {
  return stream_.runner().interpolator().underrun_ticks();
}

}  // namespace glidepath::host

#endif  // __has_include("glidepath/host/planner/stream.h")
