// Streams the synthetic program (stream_program.h) the way firmware streams a plan: the producer
// queues segments in the main loop, the interpolator runs in the SysTick interrupt at 10 kHz of
// the board's clock. Prints the tick count and stream_fnv1a64, and checks that the interrupt-
// driven stream equals the inline reference run and the hash every other machine gives.
#include <stdint.h>

#include "glidepath/base/span.h"
#include "glidepath/devices/setpoint.h"
#include "glidepath/interpolator/run_state.h"
#include "periodic_tick.h"
#include "semihosting.h"
#include "stream_program.h"

namespace {

using namespace glidepath;
using namespace glidepath::baremetal;

constexpr uint32_t kTickHz = 10000;

StreamInterpolator g_interpolator;

// Consumer state, touched only by SysTick_Handler until g_finished is set.
StreamHash g_hash;
uint64_t g_ticks = 0;
AxisSetpoint g_out[kStreamAxes];
volatile bool g_finished = false;

void WriteLine(const char* label, uint64_t value, bool hex) {
  Write(label);
  if (hex) {
    WriteHex64(value);
  } else {
    WriteUint(value);
  }
  Write("\n");
}

}  // namespace

extern "C" void SysTick_Handler() {
  if (g_finished) return;
  const RunState state = g_interpolator.Tick(g_out);
  g_hash.Add(g_out);
  ++g_ticks;
  if (state == RunState::kFinished) {
    StopPeriodicTick();
    g_finished = true;
  }
}

int main() {
  if (!ResetStream(g_interpolator).ok()) return 2;
  uint32_t next = 0;
  if (!QueueStreamSegments(g_interpolator, next).ok()) return 2;
  StartPeriodicTick(kMps2ClockHz / kTickHz);
  while (!g_finished) {
    if (next < kStreamSegments && g_interpolator.free_slots() > 0) {
      if (!QueueStreamSegments(g_interpolator, next).ok()) {
        StopPeriodicTick();
        Write("stream: FAILED: the producer could not queue a segment\n");
        return 1;
      }
    } else {
      WaitForInterruptUnless(g_finished);
    }
  }
  __asm volatile("" ::: "memory");  // the handler's results are complete once g_finished is set
  const uint32_t underruns = g_interpolator.underrun_events();
  const uint64_t interrupt_hash = g_hash.value();
  const uint64_t interrupt_ticks = g_ticks;

  StreamHash inline_hash;
  uint64_t inline_ticks = 0;
  if (!RunStreamInline(g_interpolator, &inline_hash, &inline_ticks).ok()) {
    Write("stream: FAILED: the inline run failed\n");
    return 1;
  }

  WriteLine("stream: ticks ", interrupt_ticks, false);
  WriteLine("stream: underruns ", underruns, false);
  WriteLine("stream: stream_fnv1a64 ", interrupt_hash, true);
  WriteLine("stream: inline run stream_fnv1a64 ", inline_hash.value(), true);
  WriteLine("stream: expected stream_fnv1a64 ", kStreamGoldenHash, true);
  const bool ok = underruns == 0 && interrupt_ticks == inline_ticks &&
                  interrupt_hash == inline_hash.value() && interrupt_hash == kStreamGoldenHash;
  Write(ok ? "stream: ok: interrupt-driven, inline and expected streams are identical\n"
           : "stream: FAILED: the streams differ\n");
  return ok ? 0 : 1;
}
