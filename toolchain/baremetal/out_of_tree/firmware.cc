// The out-of-tree firmware: plan.h run through glidepath::core's PlanRunner, the planner stage
// topping up the queue before each tick. Prints the tick count and stream_fnv1a64 as
// plan_firmware does, so check_plan_stream.sh compares them with `glidepath sim`'s.
#include <stddef.h>
#include <stdint.h>

#include "fnv1a64.h"
#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/planner/plan_runner.h"
#include "plan.h"           // glidepath_plan[], glidepath_plan_size
#include "plan_capacity.h"  // kPlanAxes: the plan's axis count
#include "semihosting.h"

namespace {

using namespace glidepath;
using namespace glidepath::baremetal;

PlanRunner<kPlanAxes, 16> g_runner;
AxisSetpoint g_out[static_cast<size_t>(kPlanAxes)];

int Fail(const char* what, Status status) {
  Write("plan_firmware: FAILED: ");
  Write(what);
  Write(": ");
  Write(status.name());
  Write("\n");
  return 1;
}

}  // namespace

int main() {
  const Status loaded = g_runner.Load(Span<const uint8_t>(glidepath_plan, glidepath_plan_size));
  if (!loaded.ok()) return Fail("Load", loaded);
  Fnv1a64 hash;
  uint64_t ticks = 0;
  for (;;) {
    const Status filled = g_runner.Fill();
    if (!filled.ok()) return Fail("the planner stage", filled);
    const TickInfo info = g_runner.Tick(Span<AxisSetpoint>(g_out, static_cast<size_t>(kPlanAxes)));
    for (const AxisSetpoint& axis : g_out) hash.AddInt32(axis.position);
    ++ticks;
    if (info.tick >= g_runner.last_tick()) break;
  }
  Write("plan_firmware: out-of-tree firmware on glidepath::core\n");
  Write("plan_firmware: ticks ");
  WriteUint(ticks);
  Write("\nplan_firmware: underruns ");
  WriteUint(g_runner.interpolator().underrun_events());
  Write("\nplan_firmware: stream_fnv1a64 ");
  WriteHex64(hash.value());
  Write("\n");
  if (g_runner.interpolator().underrun_events() != 0) return Fail("the queue ran dry", Status::Empty());
  Write("plan_firmware: done\n");
  return 0;
}
