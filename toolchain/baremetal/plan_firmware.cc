// plan_firmware: a plan made by `glidepath plan` (plan.h, generated at build time) streamed the
// way a firmware streams it: PlanRunner's planner stage refills the segment queue in the main
// loop, its interpolator ticks in the SysTick interrupt at the plan's rate. Prints the tick count
// and stream_fnv1a64 (FNV-1a 64 over each tick's positions, as `glidepath sim` reports them).
// Built with GLIDEPATH_PLAN_COST (the plan_cost images, MPS2 boards under -icount only), it also
// counts the instructions of each context: every tick handler, every planner step. Built with
// GLIDEPATH_PLAN_CHUNKS="PATH" (the plan_stream images), it has no plan.h: it reads the plan as
// `glidepath chunk` framed it, from the host file PATH through semihosting, chunk by chunk into a
// 1 KiB buffer (PlanRunner::LoadStream over a ChunkStream), so the plan may be far longer than
// the image's flash.
#include <stddef.h>
#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/base/status.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/plan/plan_error.h"
#include "glidepath/plan/plan_format.h"
#include "glidepath/planner/plan_runner.h"
#include "fnv1a64.h"
#include "periodic_tick.h"
#if defined(GLIDEPATH_PLAN_CHUNKS)
#include "glidepath/plan/chunk_stream.h"
#else
#include "plan.h"  // glidepath_plan[], glidepath_plan_size: the build's plan for this image
#endif
#include "plan_capacity.h"  // kPlanAxes: its header's axis count
#include "semihosting.h"
#if defined(GLIDEPATH_PLAN_COST)
#include "instruction_counter.h"
#endif

#ifndef GLIDEPATH_PLAN_NAME
#define GLIDEPATH_PLAN_NAME "plan"
#endif

namespace {

using namespace glidepath;
using namespace glidepath::baremetal;

// The runner's capacities: the plan's axis count (plan_capacity.h, made from its header) and the
// queue; its RAM does not depend on the plan otherwise (every record is read in the blob). A
// firmware meant to load many plans would size for the most axes; Load() refuses more.
constexpr int kAxes = kPlanAxes;
static_assert(kAxes >= 1 && kAxes <= static_cast<int>(kMaxPlanAxes), "plan_capacity.h: axis count must be 1..8");
constexpr uint32_t kQueueSegments = 16;  // slots: a segment takes one (two when wide)

using Runner = PlanRunner<kAxes, kQueueSegments>;
Runner g_runner;

// The RAM bound of issue 17, whatever the plan, checked where sizeof is the Cortex-M's (a 64-bit
// host's pointers make it larger; tests/firmware_core/plan_runner_test.cc bounds that one):
// six axes with a 16-slot queue in 2 KiB, one axis in 1 KiB (toolchain/README.md's RAM table).
static_assert(sizeof(PlanRunner<6, 16>) <= 2048, "PlanRunner<6, 16> must fit 2048 bytes of RAM");
static_assert(sizeof(PlanRunner<1, 16>) <= 1024, "PlanRunner<1, 16> must fit 1024 bytes of RAM");

#if defined(GLIDEPATH_PLAN_CHUNKS)
// The link: the chunk file on the host, read as a firmware reads a UART or an SD card.
class SemihostingLink final : public ChunkLink {
 public:
  bool Open(const char* path) {
    handle_ = OpenFileForReading(path);
    return handle_ >= 0;
  }
  Status Read(uint8_t* out, size_t max, size_t* got) override {
    const int32_t n = ReadFile(handle_, out, static_cast<uint32_t>(max));
    if (n <= 0) return Status::Empty();  // the file's end (or a failed read): the link has ended
    *got = static_cast<size_t>(n);
    return Status::Ok();
  }

 private:
  int32_t handle_ = -1;
};

constexpr size_t kPlanBufferBytes = 1024;
uint8_t g_plan_buffer[kPlanBufferBytes];
SemihostingLink g_link;
ChunkStream g_stream(Span<uint8_t>(g_plan_buffer, kPlanBufferBytes), g_link);

// Opens the chunk file and loads its plan (LoadStream again while the first move is arriving).
Status LoadPlan(PlanError* error) {
  if (!g_link.Open(GLIDEPATH_PLAN_CHUNKS)) return Status::Unavailable();
  Status loaded = Status::Unavailable();
  while (loaded == Status::Unavailable()) loaded = g_runner.LoadStream(g_stream, error);
  return loaded;
}
#else
Status LoadPlan(PlanError* error) {
  return g_runner.Load(Span<const uint8_t>(glidepath_plan, glidepath_plan_size), error);
}
#endif

#if defined(GLIDEPATH_PLAN_COST)
// Instruction counts (timer counts of five instructions) of one kind of work.
struct CostTally {
  uint64_t counts = 0;
  uint32_t max = 0;
  uint32_t calls = 0;
  void Add(uint32_t c) {
    counts += c;
    if (c > max) max = c;
    ++calls;
  }
};
CostTally g_tick_cost;     // PlanRunner::Tick() in SysTick_Handler (the hash is the test's, not counted)
CostTally g_segment_cost;  // PlanStep() calls that queued a segment
uint32_t g_counter_overhead = 0;
#endif

// Consumer state, touched only by SysTick_Handler until g_finished is set.
Fnv1a64 g_hash;  // over each tick's positions
uint64_t g_ticks = 0;
AxisSetpoint g_out[static_cast<size_t>(kAxes)];
volatile bool g_finished = false;

void WriteField(const char* label, uint64_t value) {
  Write("plan_firmware: ");
  Write(label);
  WriteUint(value);
  Write("\n");
}

int Fail(const char* what, Status status) {
  StopPeriodicTick();
  Write("plan_firmware: FAILED: ");
  Write(what);
  Write(": ");
  Write(status.name());
  Write("\n");
  return 1;
}

}  // namespace

extern "C" void SysTick_Handler() {
  if (g_finished) return;
#if defined(GLIDEPATH_PLAN_COST)
  const uint32_t begin = CountsNow();
#endif
  const TickInfo info = g_runner.Tick(Span<AxisSetpoint>(g_out, static_cast<size_t>(kAxes)));
#if defined(GLIDEPATH_PLAN_COST)
  g_tick_cost.Add(CountsNow() - begin - g_counter_overhead);
#endif
  for (const AxisSetpoint& axis : g_out) g_hash.AddInt32(axis.position);
  ++g_ticks;
  if (info.tick >= g_runner.last_tick()) {
    StopPeriodicTick();
    g_finished = true;
  }
}

namespace {

// One producer step. The cost images count it with interrupts masked, so that no tick handler
// lands inside the count (a pending tick runs right after; the stream does not change).
Status PlanStep() {
#if defined(GLIDEPATH_PLAN_COST)
  __asm volatile("cpsid i" ::: "memory");
  const uint32_t begin = CountsNow();
  const Status step = g_runner.PlanStep();
  const uint32_t counts = CountsNow() - begin - g_counter_overhead;
  __asm volatile("cpsie i" ::: "memory");
  if (step.ok()) g_segment_cost.Add(counts);
  return step;
#else
  return g_runner.PlanStep();
#endif
}

#if defined(GLIDEPATH_PLAN_COST)
// "LABEL: N calls, A.B instructions on average, M at most"
void WriteCost(const char* label, const CostTally& tally) {
  Write("plan_cost: ");
  Write(label);
  Write(": ");
  WriteUint(tally.calls);
  Write(" calls, ");
  const uint64_t tenths = tally.calls == 0 ? 0 : (tally.counts * kInstructionsPerCount * 10u + tally.calls / 2u) / tally.calls;
  WriteUint(tenths / 10u);
  Write(".");
  WriteUint(tenths % 10u);
  Write(" instructions on average, ");
  WriteUint(uint64_t{tally.max} * kInstructionsPerCount);
  Write(" at most\n");
}
#endif

}  // namespace

int main() {
  PlanError error;
  const Status loaded = LoadPlan(&error);
  if (!loaded.ok()) {
    Write("plan_firmware: FAILED: Load: ");
    Write(loaded.name());
    Write(" in ");
    Write(PlanFieldName(error.field));
    Write(" at byte ");
    WriteUint(error.byte_offset);
    Write("\n");
    return 1;
  }
  const uint32_t tick_hz = g_runner.header().tick_hz;
  const uint32_t cycles = kMps2ClockHz / tick_hz;
  if (cycles < 2 || cycles > (1u << 24)) {
    Write("plan_firmware: FAILED: the plan's tick rate does not fit SysTick\n");
    return 1;
  }
#if defined(GLIDEPATH_PLAN_COST)
  StartInstructionCounter();
  g_counter_overhead = MeasureOverhead();
#endif
  // Waiting is fine: the queue full, the plan queued, or (streamed) its next move not in yet.
  const auto waits = [](Status step) {
    return step == Status::Full() || step == Status::Empty() || step == Status::Unavailable();
  };
  Status primed = Status::Ok();
  while (primed.ok()) primed = PlanStep();  // fill the queue before the first tick
  if (!waits(primed)) return Fail("the planner stage", primed);
  StartPeriodicTick(cycles);
  // The producer: one segment per step while there is room, sleeping when the queue is full or
  // the whole plan is queued; the interrupt keeps ticking meanwhile.
  while (!g_finished) {
    const Status step = PlanStep();
    if (step.ok()) continue;
    if (!waits(step)) return Fail("the planner stage", step);
    WaitForInterruptUnless(g_finished);
  }
  __asm volatile("" ::: "memory");  // the handler's results are complete once g_finished is set

  const uint32_t underruns = g_runner.interpolator().underrun_events();
  Write("plan_firmware: plan " GLIDEPATH_PLAN_NAME "\n");
  WriteField("axes ", static_cast<uint64_t>(kAxes));
  WriteField("tick_hz ", tick_hz);
  WriteField("ticks ", g_ticks);
  WriteField("underruns ", underruns);
#if defined(GLIDEPATH_PLAN_CHUNKS)
  WriteField("chunks ", g_stream.chunks());
  WriteField("buffer_bytes ", kPlanBufferBytes);
#endif
  Write("plan_firmware: stream_fnv1a64 ");
  WriteHex64(g_hash.value());
  Write("\n");
  if (underruns != 0 || g_ticks != g_runner.header().total_ticks) {
    Write("plan_firmware: FAILED: the queue ran dry or the tick count differs from the plan's\n");
    return 1;
  }
#if defined(GLIDEPATH_PLAN_COST)
  WriteCost("tick (PlanRunner::Tick)", g_tick_cost);
  WriteCost("planner step queuing a segment", g_segment_cost);
  const uint64_t per_tick_tenths =
      ((g_tick_cost.counts + g_segment_cost.counts) * kInstructionsPerCount * 10u + g_ticks / 2u) / g_ticks;
  Write("plan_cost: runtime per tick (ticks and planner steps): ");
  WriteUint(per_tick_tenths / 10u);
  Write(".");
  WriteUint(per_tick_tenths % 10u);
  Write(" instructions on average\n");
#if defined(GLIDEPATH_RUNTIME_BUDGET)
  // The cost target of this plan on this CPU (CMakeLists.txt): a regression fails the stage.
  if (per_tick_tenths > uint64_t{GLIDEPATH_RUNTIME_BUDGET} * 10u) {
    Write("plan_cost: FAILED: above the budget of ");
    WriteUint(GLIDEPATH_RUNTIME_BUDGET);
    Write(" instructions per tick\n");
    return 1;
  }
#endif
#endif
  Write("plan_firmware: done\n");
  return 0;
}
