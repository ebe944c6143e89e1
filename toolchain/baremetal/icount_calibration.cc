// Checks the instruction counter against a loop whose instruction count is known exactly, so
// that the cost report's figures can be trusted (and fail loudly when QEMU runs without -icount).
#include <stdint.h>

#include "instruction_counter.h"
#include "semihosting.h"

namespace {

using namespace glidepath::baremetal;

// Runs `iterations` times a two-instruction loop (subs, bne): 2 * iterations + 1 instructions
// with the mov, in ARMv6-M Thumb so that the M0+ build can run it too.
__attribute__((noinline)) void CountedLoop(uint32_t iterations) {
  __asm volatile(
      ".syntax unified\n"  // GCC hands Thumb-1 inline assembly over in divided syntax
      "   mov r0, %0\n"
      "1: subs r0, r0, #1\n"
      "   bne 1b\n"
      :
      : "r"(iterations)
      : "r0", "cc");
}

// Measures CountedLoop(n) in instructions, less the cost of the empty interval and the call.
int64_t Measure(uint32_t n, uint32_t empty_call_counts) {
  const uint32_t start = CountsNow();
  CountedLoop(n);
  const uint32_t end = CountsNow();
  return static_cast<int64_t>(end - start - empty_call_counts) * kInstructionsPerCount;
}

}  // namespace

int main() {
  StartInstructionCounter();
  // One iteration's call as the baseline: its call, mov and return cancel out of the difference.
  const uint32_t base_start = CountsNow();
  CountedLoop(1);
  const uint32_t base_counts = CountsNow() - base_start;

  int failures = 0;
  const uint32_t sizes[] = {1000, 10000, 100000};
  for (uint32_t n : sizes) {
    const int64_t measured = Measure(n, base_counts);
    const int64_t expected = 2 * static_cast<int64_t>(n - 1);  // beyond the baseline's one pass
    const int64_t error = measured - expected;
    // One count either way is the counter's resolution.
    const bool ok = error <= static_cast<int64_t>(kInstructionsPerCount) &&
                    error >= -static_cast<int64_t>(kInstructionsPerCount);
    Write(ok ? "ok   " : "FAIL ");
    Write("loop of ");
    WriteInt(expected);
    Write(" instructions measured as ");
    WriteInt(measured);
    Write("\n");
    if (!ok) ++failures;
  }
  Write(failures == 0 ? "icount calibration: exact to one count (5 instructions)\n"
                      : "icount calibration: FAILED (is QEMU running with -icount shift=3?)\n");
  return failures == 0 ? 0 : 1;
}
