// Console output, host file reads and exit over Arm semihosting. The calls are made directly (BKPT
// 0xAB, the Angel interface that newlib's rdimon also uses): rdimon's own _write and _exit first
// run newlib's stdio set-up (__sinit), which links malloc and free into every image, and the link
// check must be able to prove that an image contains no heap at all.
#include "semihosting.h"

namespace glidepath::baremetal {
namespace {

// Angel semihosting operation numbers and the reason code for a normal exit.
constexpr uint32_t kSysOpen = 0x01;          // open a host file: name, mode, name length
constexpr uint32_t kSysRead = 0x06;          // read: handle, buffer, length; returns bytes not read
constexpr uint32_t kSysWrite0 = 0x04;        // write a NUL-terminated string to the console
constexpr uint32_t kOpenReadBinary = 1;      // fopen's "rb"
constexpr uint32_t kSysExitExtended = 0x20;  // exit, with the status passed through
constexpr uint32_t kApplicationExit = 0x20026;

uint32_t SemihostingCall(uint32_t operation, const void* argument) {
  register uint32_t r0 __asm("r0") = operation;
  register const void* r1 __asm("r1") = argument;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void InitConsole() {}

void Write(const char* text) { static_cast<void>(SemihostingCall(kSysWrite0, text)); }

void WriteUint(uint64_t value) {
  char digits[21];
  int at = static_cast<int>(sizeof(digits));
  digits[--at] = '\0';
  do {
    digits[--at] = static_cast<char>('0' + value % 10u);
    value /= 10u;
  } while (value != 0);
  Write(&digits[at]);
}

void WriteInt(int64_t value) {
  if (value < 0) {
    Write("-");
    WriteUint(~static_cast<uint64_t>(value) + 1u);  // the magnitude, also of INT64_MIN
  } else {
    WriteUint(static_cast<uint64_t>(value));
  }
}

void WriteHex64(uint64_t value) {
  char text[19] = "0x";
  for (int i = 0; i < 16; ++i) {
    const unsigned nibble = static_cast<unsigned>(value >> (60 - 4 * i)) & 0xFu;
    text[2 + i] = static_cast<char>(nibble < 10u ? '0' + nibble : 'a' + (nibble - 10u));
  }
  text[18] = '\0';
  Write(text);
}

int32_t OpenFileForReading(const char* path) {
  uint32_t length = 0;
  while (path[length] != '\0') ++length;
  const uint32_t block[3] = {reinterpret_cast<uint32_t>(path), kOpenReadBinary, length};
  return static_cast<int32_t>(SemihostingCall(kSysOpen, block));
}

int32_t ReadFile(int32_t handle, uint8_t* buffer, uint32_t length) {
  const uint32_t block[3] = {static_cast<uint32_t>(handle), reinterpret_cast<uint32_t>(buffer),
                             length};
  const uint32_t not_read = SemihostingCall(kSysRead, block);
  return not_read > length ? -1 : static_cast<int32_t>(length - not_read);
}

void Exit(int code) {
  const uint32_t block[2] = {kApplicationExit, static_cast<uint32_t>(code)};
  static_cast<void>(SemihostingCall(kSysExitExtended, block));
  for (;;) __asm volatile("bkpt 0");  // no debugger took the exit: stop here
}

}  // namespace glidepath::baremetal
