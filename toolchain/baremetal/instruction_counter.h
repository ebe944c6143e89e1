// Counts executed instructions on QEMU's MPS2 boards, deterministically, for the cost report.
#pragma once

#include <stdint.h>

namespace glidepath::baremetal {

// Under `qemu-system-arm -icount shift=3` every instruction takes 2^3 = 8 ns of virtual time, and
// the MPS2's CMSDK timer 0 counts at 25 MHz (40 ns), so one timer count is exactly five
// instructions, whatever the host is doing. Without -icount the figures mean nothing.
inline constexpr uint32_t kInstructionsPerCount = 5;
inline constexpr const char* kIcountOption = "shift=3,align=off,sleep=off";

// Starts timer 0 as a free-running 32-bit down counter (an MPS2 board: mps2-an385 or -an386).
void StartInstructionCounter();

// Timer counts since StartInstructionCounter(). Two reads in a row differ by the cost of one
// read, which Overhead() measures.
uint32_t CountsNow();

// The reading of an empty interval (two CountsNow() calls back to back), in counts.
uint32_t MeasureOverhead();

}  // namespace glidepath::baremetal
