// Console output, host file reads and exit over Arm semihosting (newlib's rdimon), for programs run
// under QEMU.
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

// Opens a host file for reading in binary; returns its handle, or -1.
int32_t OpenFileForReading(const char* path);
// Reads up to `length` bytes of the file into `buffer`; returns how many (0 at its end), or -1.
int32_t ReadFile(int32_t handle, uint8_t* buffer, uint32_t length);

// Ends the program; QEMU exits with `code` as its own exit status.
[[noreturn]] void Exit(int code);

}  // namespace glidepath::baremetal
