// MovePass: one walk over a move's ticks that checks the axis limits against the reference and
// chooses the segment lengths by running the core's own arithmetic against it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "glidepath/base/fixed.h"
#include "glidepath/host/planner/program.h"
#include "glidepath/plan/move_storage.h"
#include "glidepath/plan/plan_format.h"

namespace glidepath::host {

// The longest segment the planner makes, in ticks ("a few hundred"): the core's per-segment work
// is then spread over many ticks, and AxisCubic's quantization stays below 1.3e-4 counts.
inline constexpr uint32_t kMaxPlannerSegmentTicks = 512;

// A limit the reference breaks at one tick.
struct LimitViolation {
  std::string quantity;  // "position", "velocity", "acceleration"
  uint32_t axis = 0;
  uint32_t tick = 0;     // the move's own tick
  double value = 0;      // signed, in units (/s, /s^2)
  double limit = 0;
  std::string where;     // "", "at a corner between pieces 2 and 3", "at the start of the move", ...
};

// Where the core's own point left the tolerance even for a one-tick segment: the table (or the
// profile's fixed point) is not precise enough there.
struct CoreMiss {
  uint32_t tick = 0;
  uint32_t axis = 0;
  double error_counts = 0;
  const char* core_refusal = nullptr;  // the core's status when it could not sample the tick at all
};

struct MovePassInput {
  const Program* program = nullptr;       // axes, counts_per_unit, tick_hz, tolerance_counts
  const PlannedMove* move = nullptr;      // its reference, ticks, dwell
  const MoveStorage* core = nullptr;      // the same move decoded by PlanReader (for the sampler)
  PositionQ32_32 start[kMaxPlanAxes];     // where the core's stream is at the move's tick 0
  double velocity_before[kMaxPlanAxes] = {};  // units/s on the tick before (0 after a dwell)
  bool rest_after = false;                // a dwell or the program's end follows
  bool check_limits = true;
};

struct MovePassResult {
  std::optional<LimitViolation> violation;  // the first, when check_limits (the pass stops there)
  std::optional<CoreMiss> miss;             // segmentation failed (the pass stops there)
  std::vector<PlanRun> runs;
  uint64_t segments = 0;
  double max_unrounded_error_counts = 0;    // over the move's ticks, as segmented
  PositionQ32_32 end[kMaxPlanAxes];         // where the core's stream ends the move
  double velocity_end[kMaxPlanAxes] = {};   // units/s at the last tick (reference)
  std::vector<double> max_velocity, max_acceleration;
  std::vector<double> max_jerk;  // |a(tick) - a(tick - 1)| * tick_hz, the reference's own acceleration
};

MovePassResult RunMovePass(const MovePassInput& input);

// For a "fit" move: the fewest ticks (at least `ticks`) for which the reference, sampled densely
// in tau, keeps every axis's velocity and acceleration (velocity steps at corners and at rest
// ends included) within the limits. The exact check at the ticks is RunMovePass's.
uint32_t EstimateFitTicks(const Program& program, const PlannedMove& move, uint32_t ticks,
                          const double* velocity_before, bool rest_after);

}  // namespace glidepath::host
