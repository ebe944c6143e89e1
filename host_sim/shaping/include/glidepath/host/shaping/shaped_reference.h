// The shaped reference: each axis's program-long reference convolved with its shaper's impulses.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "glidepath/host/geometry/path.h"
#include "glidepath/host/reference/reference_move.h"
#include "glidepath/host/shaping/shaper.h"

namespace glidepath::host {

// Position, velocity and acceleration of every axis at one instant (units, /s, /s^2).
struct MotionState {
  Point position{};
  Point velocity{};
  Point acceleration{};
};

// One move on the program's timeline: its reference over `ticks` ticks from `start_tick`, then
// `dwell_ticks` holding its end. The next move starts on tick start_tick + ticks + dwell_ticks.
struct TimelineMove {
  const ReferenceMove* reference = nullptr;  // not owned; outlives the timeline
  uint64_t start_tick = 0;
  uint32_t ticks = 0;  // >= 1
  uint32_t dwell_ticks = 0;
};

// The unshaped reference x(t) of a whole program, at any (fractional) program tick: the program's
// start before tick 0, move m's reference at tau = (tick - start_tick) / ticks, its end through
// its dwell, and the last move's end after the program (velocity and acceleration 0 where held),
// so that it is defined on every tick the shaped reference reaches back to.
class ProgramTimeline {
 public:
  // Requires at least one move, moves in tick order, each starting where the one before ends
  // (std::invalid_argument otherwise).
  ProgramTimeline(uint32_t tick_hz, std::size_t axis_count, std::vector<TimelineMove> moves);

  MotionState AtTick(double tick) const;
  uint32_t tick_hz() const { return tick_hz_; }
  std::size_t axis_count() const { return axis_count_; }
  // The program's last tick (the last move's end plus its dwell).
  uint64_t last_tick() const { return last_tick_; }

 private:
  MotionState Held(const TimelineMove& move, double tau) const;

  uint32_t tick_hz_;
  std::size_t axis_count_;
  std::vector<TimelineMove> moves_;
  uint64_t last_tick_ = 0;
};

// x_s(t) = sum_i A_i x(t - T_i) / sum_i A_i for each axis with a shaper (x(t) the timeline's),
// x(t) itself for the others. It is causal: it leaves x(0) at tick 0 and comes to rest T_n
// (the axis's shaper's last time) after x does, so the shaped program lasts `last_tick()`.
class ShapedReference {
 public:
  // `shapers` has one entry per axis of the timeline (std::invalid_argument otherwise); the
  // timeline must outlive this object.
  ShapedReference(const ProgramTimeline& timeline, std::vector<std::optional<Shaper>> shapers);

  MotionState AtTick(double tick) const;
  // The position alone, axis by axis: the same sums, for the samplers that need no derivatives.
  Point PositionAtTick(double tick) const { return AtTick(tick).position; }

  const ProgramTimeline& timeline() const { return *timeline_; }
  const std::optional<Shaper>& shaper(std::size_t axis) const { return shapers_[axis]; }
  // T_n of the axis's shaper in seconds (0 without one).
  double added_duration_s(std::size_t axis) const;
  // The last tick of the shaped program: the timeline's, plus the longest T_n rounded up to a
  // whole tick (from there on every axis holds the program's end).
  uint64_t last_tick() const { return last_tick_; }

 private:
  // Axes sharing one shaper are evaluated together: the timeline once per impulse per group.
  struct Group {
    const Shaper* shaper = nullptr;  // nullptr: the unshaped axes
    std::vector<std::size_t> axes;
  };

  const ProgramTimeline* timeline_;
  std::vector<std::optional<Shaper>> shapers_;
  std::vector<Group> groups_;
  uint64_t last_tick_ = 0;
};

// What shaping did to one axis, over every tick of the shaped program.
struct AxisShapingFigures {
  double added_duration_s = 0;        // T_n
  double peak_acceleration = 0;       // unshaped, units/s^2
  double peak_acceleration_shaped = 0;
};

// Per axis, sampled at every tick 0 .. reference.last_tick(): the peak |acceleration|, where a
// velocity change between two ticks faster than the acceleration there (a step at a corner or
// at a start at speed) counts as happening within one tick, as the planner's limit check does.
std::vector<AxisShapingFigures> MeasureShaping(const ShapedReference& reference);

}  // namespace glidepath::host
