// The program's timeline in double and its shaped form, evaluated at any fractional tick.
#include "glidepath/host/shaping/shaped_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace glidepath::host {

ProgramTimeline::ProgramTimeline(uint32_t tick_hz, std::size_t axis_count, std::vector<TimelineMove> moves)
    : tick_hz_(tick_hz), axis_count_(axis_count), moves_(std::move(moves)) {
  if (moves_.empty() || tick_hz_ == 0 || axis_count_ == 0 || axis_count_ > kMaxAxes) {
    throw std::invalid_argument("ProgramTimeline: needs a tick rate, 1 to 8 axes and at least one move");
  }
  uint64_t next = moves_.front().start_tick;
  for (const TimelineMove& move : moves_) {
    if (move.reference == nullptr || move.ticks == 0 || move.start_tick != next) {
      throw std::invalid_argument("ProgramTimeline: moves must follow one another, each at least one tick long");
    }
    next = move.start_tick + move.ticks + move.dwell_ticks;
  }
  last_tick_ = next;
}

MotionState ProgramTimeline::Held(const TimelineMove& move, double tau) const {
  const ReferenceState state = move.reference->At(tau);
  MotionState out;
  out.position = state.position;
  return out;
}

MotionState ProgramTimeline::AtTick(double tick) const {
  const TimelineMove& first = moves_.front();
  if (tick <= static_cast<double>(first.start_tick)) return Held(first, 0.0);
  // The last move starting at or before the tick.
  const auto after = std::upper_bound(moves_.begin(), moves_.end(), tick, [](double t, const TimelineMove& m) {
    return t < static_cast<double>(m.start_tick);
  });
  const TimelineMove& move = *(after - 1);
  const double tau = (tick - static_cast<double>(move.start_tick)) / move.ticks;
  if (tau >= 1.0) return Held(move, 1.0);  // its dwell, or past the program's end
  const ReferenceState state = move.reference->At(tau);
  MotionState out;
  out.position = state.position;
  out.velocity = state.velocity;
  out.acceleration = state.acceleration;
  return out;
}

ShapedReference::ShapedReference(const ProgramTimeline& timeline, std::vector<std::optional<Shaper>> shapers)
    : timeline_(&timeline), shapers_(std::move(shapers)) {
  if (shapers_.size() != timeline.axis_count()) {
    throw std::invalid_argument("ShapedReference: one shaper entry per axis");
  }
  double longest_s = 0;
  for (std::size_t axis = 0; axis < shapers_.size(); ++axis) {
    const Shaper* shaper = shapers_[axis] ? &*shapers_[axis] : nullptr;
    auto same = std::find_if(groups_.begin(), groups_.end(), [&](const Group& g) {
      if (g.shaper == nullptr || shaper == nullptr) return g.shaper == shaper;
      return g.shaper->amplitudes == shaper->amplitudes && g.shaper->times_s == shaper->times_s;
    });
    if (same == groups_.end()) same = groups_.insert(groups_.end(), Group{shaper, {}});
    same->axes.push_back(axis);
    if (shaper != nullptr) longest_s = std::max(longest_s, shaper->duration_s());
  }
  last_tick_ = timeline.last_tick() + static_cast<uint64_t>(std::ceil(longest_s * timeline.tick_hz()));
}

MotionState ShapedReference::AtTick(double tick) const {
  MotionState out;
  for (const Group& group : groups_) {
    if (group.shaper == nullptr) {
      const MotionState x = timeline_->AtTick(tick);
      for (const std::size_t a : group.axes) {
        out.position[a] = x.position[a];
        out.velocity[a] = x.velocity[a];
        out.acceleration[a] = x.acceleration[a];
      }
      continue;
    }
    const Shaper& shaper = *group.shaper;
    const double scale = 1.0 / shaper.AmplitudeSum();
    for (std::size_t i = 0; i < shaper.amplitudes.size(); ++i) {
      const MotionState x = timeline_->AtTick(tick - shaper.times_s[i] * timeline_->tick_hz());
      const double weight = shaper.amplitudes[i] * scale;
      for (const std::size_t a : group.axes) {
        out.position[a] += weight * x.position[a];
        out.velocity[a] += weight * x.velocity[a];
        out.acceleration[a] += weight * x.acceleration[a];
      }
    }
  }
  return out;
}

double ShapedReference::added_duration_s(std::size_t axis) const {
  return shapers_[axis] ? shapers_[axis]->duration_s() : 0.0;
}

std::vector<AxisShapingFigures> MeasureShaping(const ShapedReference& reference) {
  const ProgramTimeline& timeline = reference.timeline();
  const std::size_t axes = timeline.axis_count();
  const double hz = timeline.tick_hz();
  std::vector<AxisShapingFigures> figures(axes);
  for (std::size_t a = 0; a < axes; ++a) figures[a].added_duration_s = reference.added_duration_s(a);
  MotionState before_plain = timeline.AtTick(0), before_shaped = reference.AtTick(0);
  for (uint64_t tick = 0; tick <= reference.last_tick(); ++tick) {
    const double t = static_cast<double>(tick);
    const MotionState plain = timeline.AtTick(t), shaped = reference.AtTick(t);
    for (std::size_t a = 0; a < axes; ++a) {
      const double step_plain = std::fabs(plain.velocity[a] - before_plain.velocity[a]) * hz;
      const double step_shaped = std::fabs(shaped.velocity[a] - before_shaped.velocity[a]) * hz;
      AxisShapingFigures& f = figures[a];
      f.peak_acceleration = std::max({f.peak_acceleration, std::fabs(plain.acceleration[a]), step_plain});
      f.peak_acceleration_shaped = std::max({f.peak_acceleration_shaped, std::fabs(shaped.acceleration[a]), step_shaped});
    }
    before_plain = plain;
    before_shaped = shaped;
  }
  return figures;
}

}  // namespace glidepath::host
