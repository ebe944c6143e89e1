// The interpolator's cost per tick on this CPU, counted in instructions under QEMU -icount (see
// instruction_counter.h): for one axis and for six, on a program of S-curve moves, the way the
// firmware runs it (segments pushed between ticks, one Tick() per period).
#include <stdint.h>

#include "glidepath/base/fixed.h"
#include "glidepath/base/span.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/interpolator/interpolator.h"
#include "glidepath/segment/axis_cubic.h"
#include "glidepath/segment/segment.h"
#include "instruction_counter.h"
#include "semihosting.h"

namespace {

using namespace glidepath;
using namespace glidepath::baremetal;

constexpr int kMaxAxes = 6;
constexpr uint32_t kSegmentTicks = 200;  // 20 ms at 10 kHz: a few hundred ticks, as planners make
constexpr uint32_t kSegments = 20;
using Interp = Interpolator<kMaxAxes, 8>;

Interp g_interpolator;

struct Cost {
  uint64_t total_instructions = 0;
  uint32_t max_instructions = 0;
  uint32_t ticks = 0;
};

// Segment k of axis i: an S-curve from rest to rest, out to 1000 (i + 1) counts and back.
Result<Segment<kMaxAxes>> MakeSegment(const Interp& interp, int axes, uint32_t k) {
  Segment<kMaxAxes> segment;
  segment.ticks = kSegmentTicks;
  segment.axis_count = static_cast<uint8_t>(axes);
  segment.last = k + 1 == kSegments;
  segment.tag = k;
  for (int i = 0; i < axes; ++i) {
    const Result<PositionQ32_32> target = PositionQ32_32::FromInteger((k % 2 == 0) ? 1000 * (i + 1) : 0);
    if (!target.ok()) return target.status();
    const Result<AxisCubic> cubic = AxisCubic::FromHermite(
        interp.producer_end(i), VelocityQ32_32(), *target, VelocityQ32_32(), kSegmentTicks);
    if (!cubic.ok()) return cubic.status();
    segment.axes[i] = *cubic;
  }
  return segment;
}

// Runs the whole program on `axes` axes and counts the instructions of every Tick().
Result<Cost> Run(int axes) {
  PositionQ32_32 start[kMaxAxes] = {};
  GLIDEPATH_TRY(g_interpolator.Reset(Span<const PositionQ32_32>(start, static_cast<size_t>(axes))));
  const uint32_t overhead = MeasureOverhead();
  AxisSetpoint out[kMaxAxes];
  const Span<AxisSetpoint> outputs(out, static_cast<size_t>(axes));
  Cost cost;
  uint32_t pushed = 0;
  RunState state = RunState::kIdle;
  while (state != RunState::kFinished) {
    // The producer's side: keep the queue full, outside the measured window.
    while (pushed < kSegments && g_interpolator.free_slots() > 0) {
      const Result<Segment<kMaxAxes>> segment = MakeSegment(g_interpolator, axes, pushed);
      if (!segment.ok()) return segment.status();
      GLIDEPATH_TRY(g_interpolator.TryPush(*segment));
      ++pushed;
    }
    const uint32_t before = CountsNow();
    state = g_interpolator.Tick(outputs);
    const uint32_t counts = CountsNow() - before - overhead;
    const uint32_t instructions = counts * kInstructionsPerCount;
    if (state != RunState::kMoving && state != RunState::kFinished) return Status::Unavailable();
    cost.total_instructions += instructions;
    if (instructions > cost.max_instructions) cost.max_instructions = instructions;
    ++cost.ticks;
  }
  // The program ends back at 0 (an even number of moves out and back) on every axis.
  for (int i = 0; i < axes; ++i) {
    if (out[i].position != 0) return Status::OutOfRange();
  }
  return cost;
}

// value / divisor with one decimal, rounded to nearest.
void WriteTenths(uint64_t value, uint64_t divisor) {
  const uint64_t tenths = (value * 10u + divisor / 2u) / divisor;
  WriteUint(tenths / 10u);
  Write(".");
  WriteUint(tenths % 10u);
}

}  // namespace

int main() {
  StartInstructionCounter();
  const Result<Cost> one = Run(1);
  const Result<Cost> six = Run(kMaxAxes);
  if (!one.ok() || !six.ok()) {
    Write("tick_cost: FAILED: ");
    Write(!one.ok() ? one.status().name() : six.status().name());
    Write("\n");
    return 1;
  }
  Write("tick_cost: ");
  WriteUint(six->ticks);
  Write(" ticks of ");
  WriteUint(kSegmentTicks);
  Write("-tick S-curve segments; instructions under -icount, +-5 per tick\n");
  Write("tick_cost: 1 axis: ");
  WriteTenths(one->total_instructions, one->ticks);
  Write(" per tick on average, ");
  WriteUint(one->max_instructions);
  Write(" at most\n");
  Write("tick_cost: 6 axes: ");
  WriteTenths(six->total_instructions, six->ticks);
  Write(" per tick on average, ");
  WriteUint(six->max_instructions);
  Write(" at most\n");
  Write("tick_cost: per axis-tick: ");
  WriteTenths(six->total_instructions, uint64_t{six->ticks} * kMaxAxes);
  Write(" instructions (six-axis tick / 6); each added axis: ");
  WriteTenths(six->total_instructions - one->total_instructions, uint64_t{six->ticks} * (kMaxAxes - 1));
  Write("\n");
#if defined(GLIDEPATH_AXIS_TICK_BUDGET)
  // The cost target on this CPU (CMakeLists.txt): a regression fails the stage.
  const uint64_t per_axis_tick_tenths =
      (six->total_instructions * 10u + uint64_t{six->ticks} * kMaxAxes / 2u) /
      (uint64_t{six->ticks} * kMaxAxes);
  if (per_axis_tick_tenths > uint64_t{GLIDEPATH_AXIS_TICK_BUDGET} * 10u) {
    Write("tick_cost: FAILED: above the budget of ");
    WriteUint(GLIDEPATH_AXIS_TICK_BUDGET);
    Write(" instructions per axis-tick\n");
    return 1;
  }
#endif
  return 0;
}
