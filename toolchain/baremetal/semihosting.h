// Console output and exit over Arm semihosting (newlib's rdimon), for programs run under QEMU.
#pragma once

#include <stdint.h>

namespace glidepath::baremetal {

// Prepares the console; Reset_Handler calls it before main (nothing to do for direct calls).
void InitConsole();

// Writes text (no newline added) to the host's standard output.
void Write(const char* text);
// Writes a signed or unsigned decimal number.
void WriteInt(int64_t value);
void WriteUint(uint64_t value);
// Writes 0x followed by 16 lower-case hex digits.
void WriteHex64(uint64_t value);

// Ends the program; QEMU exits with `code` as its own exit status.
[[noreturn]] void Exit(int code);

}  // namespace glidepath::baremetal
