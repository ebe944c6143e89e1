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

// Sleeps until the next interrupt (WFI).
void WaitForInterrupt();

}  // namespace glidepath::baremetal
