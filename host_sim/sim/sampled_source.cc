// SampledSource: a sampled trajectory streamed through a modelled queue, with underrun and stop.
#include "glidepath/host/sim/sampled_source.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "glidepath/base/assert.h"

namespace glidepath::host {

namespace {

int32_t RoundToCount(double counts) { return static_cast<int32_t>(std::lround(counts)); }

VelocityQ16_16 ToFeedForward(double counts_per_tick) {
  return VelocityQ16_16::FromRaw(static_cast<int32_t>(std::lround(counts_per_tick * 65536.0)));
}

}  // namespace

SampledSource::SampledSource(size_t axis_count, std::vector<double> samples, uint32_t tick_hz,
                             std::vector<double> stop_acceleration, uint64_t lookahead_ticks,
                             std::vector<SimMove> moves)
    : axis_count_(axis_count), samples_(std::move(samples)),
      stop_acceleration_(std::move(stop_acceleration)), lookahead_ticks_(lookahead_ticks),
      tick_hz_(tick_hz), moves_(std::move(moves)) {
  GLIDEPATH_ASSERT(axis_count > 0 && tick_hz > 0);
  GLIDEPATH_ASSERT(!samples_.empty() && samples_.size() % axis_count == 0);
  GLIDEPATH_ASSERT(stop_acceleration_.size() == axis_count && lookahead_ticks > 0);
  program_ticks_ = samples_.size() / axis_count;
  const double tick_s = 1.0 / tick_hz;
  for (double& a : stop_acceleration_) {
    GLIDEPATH_ASSERT(a > 0);
    a *= tick_s * tick_s;
  }
  last_position_.assign(axis_count, 0.0);
  last_velocity_.assign(axis_count, 0.0);
  scratch_position_.assign(axis_count, 0.0);
  scratch_velocity_.assign(axis_count, 0.0);
}

void SampledSource::Emit(Span<AxisSetpoint> out, const double* position, const double* velocity) {
  for (size_t i = 0; i < axis_count_; ++i) {
    out[i].position = RoundToCount(position[i]);
    out[i].velocity = ToFeedForward(velocity[i]);
    last_position_[i] = position[i];
    last_velocity_[i] = velocity[i];
  }
}

TickStatus SampledSource::Describe(SourceState state) const {
  TickStatus status;
  status.state = state;
  if (state != SourceState::kRunning && state != SourceState::kFinished) return status;
  for (size_t m = 0; m < moves_.size(); ++m) {
    const SimMove& move = moves_[m];
    if (program_tick_ > move.dwell_end_tick) continue;
    status.move = static_cast<uint32_t>(m);
    if (program_tick_ > move.end_tick) {
      status.dwell = true;
      const uint64_t pulse =
          move.trigger_pulse_s > 0
              ? std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(move.trigger_pulse_s * tick_hz_)))
              : 0;
      status.trigger = program_tick_ <= move.end_tick + pulse;
    }
    break;
  }
  return status;
}

Result<TickStatus> SampledSource::Next(Span<AxisSetpoint> out) {
  if (out.size() != axis_count_) return Status::InvalidArgument();
  if (state_ == SourceState::kFinished || state_ == SourceState::kStopped) {
    std::fill(scratch_velocity_.begin(), scratch_velocity_.end(), 0.0);  // at rest
    Emit(out, last_position_.data(), scratch_velocity_.data());
    return Describe(state_);
  }
  if (stop_requested_) {
    // x(t) = x0 + v0 t - v0 t^2 / (2 T) for t <= T, then at rest.
    ++stop_elapsed_;
    const double t = std::min(static_cast<double>(stop_elapsed_), stop_ticks_);
    const double t_next = std::min(t + 1.0, stop_ticks_);
    for (size_t i = 0; i < axis_count_; ++i) {
      const double v0 = stop_velocity_[i];
      const double x = stop_start_[i] + v0 * t - v0 * t * t / (2.0 * stop_ticks_);
      const double x_next = stop_start_[i] + v0 * t_next - v0 * t_next * t_next / (2.0 * stop_ticks_);
      scratch_position_[i] = x;
      scratch_velocity_[i] = x_next - x;
    }
    Emit(out, scratch_position_.data(), scratch_velocity_.data());
    state_ = static_cast<double>(stop_elapsed_) >= stop_ticks_ ? SourceState::kStopped
                                                               : SourceState::kStopping;
    return Describe(state_);
  }
  // The feeding main loop tops the queue up before the tick runs.
  if (feeding_ || !started_) fed_until_ = std::min(program_ticks_, next_tick_ + lookahead_ticks_);
  started_ = true;
  if (next_tick_ >= fed_until_) {
    ++underrun_ticks_;
    std::fill(scratch_velocity_.begin(), scratch_velocity_.end(), 0.0);
    Emit(out, last_position_.data(), scratch_velocity_.data());
    state_ = SourceState::kUnderrun;
    return Describe(state_);
  }
  const uint64_t tick = next_tick_++;
  program_tick_ = tick;
  const bool last = tick + 1 == program_ticks_;
  for (size_t i = 0; i < axis_count_; ++i) {
    scratch_position_[i] = sample(tick, i);
    scratch_velocity_[i] = last ? 0.0 : sample(tick + 1, i) - sample(tick, i);
  }
  Emit(out, scratch_position_.data(), scratch_velocity_.data());
  state_ = last ? SourceState::kFinished : SourceState::kRunning;
  return Describe(state_);
}

Status SampledSource::RequestStop() {
  if (stop_requested_ || state_ == SourceState::kFinished) return Status::Ok();
  stop_requested_ = true;
  stop_start_ = last_position_;
  stop_velocity_ = last_velocity_;
  stop_ticks_ = 0.0;
  for (size_t i = 0; i < axis_count_; ++i) {
    stop_ticks_ = std::max(stop_ticks_, std::fabs(stop_velocity_[i]) / stop_acceleration_[i]);
  }
  stop_elapsed_ = 0;
  if (stop_ticks_ <= 0.0) {
    state_ = SourceState::kStopped;  // already at rest (underrun, or a dwell)
    stop_ticks_ = 0.0;
  }
  return Status::Ok();
}

}  // namespace glidepath::host
