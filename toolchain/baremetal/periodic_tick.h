// The periodic tick interrupt of a Cortex-M: SysTick, counting the processor clock.
#pragma once

#include <stdint.h>

namespace glidepath::baremetal {

// The processor clock of QEMU's MPS2 boards (SYSCLK), which SysTick counts.
inline constexpr uint32_t kMps2ClockHz = 25000000u;

// Starts SysTick_Handler every `clock_cycles` cycles (2 .. 2^24). The program defines
// extern "C" void SysTick_Handler().
void StartPeriodicTick(uint32_t clock_cycles);
void StopPeriodicTick();

// Sleeps until the next interrupt unless `done` is already set, with no gap between the test and
// the WFI: interrupts are masked across both (a pending one still wakes WFI), so a handler that
// sets `done` and stops the tick just before the WFI cannot leave the program asleep for ever.
void WaitForInterruptUnless(const volatile bool& done);

}  // namespace glidepath::baremetal
