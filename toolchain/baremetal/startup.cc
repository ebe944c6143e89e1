// Reset and exception entry for the Cortex-M programs: vector table, C++ runtime start, traps.
#include <stdint.h>

#include "glidepath/base/assert.h"
#include "semihosting.h"

// Symbols from ld/sections.ld.
extern "C" {
extern uint32_t __stack_top;
extern uint32_t __data_start, __data_end, __data_load;
extern uint32_t __bss_start, __bss_end;
using InitFunction = void (*)();
extern InitFunction __init_array_start[], __init_array_end[];

int main();
[[noreturn]] void Reset_Handler();
void DefaultHandler();
}

// Every exception a program does not handle itself lands in DefaultHandler; a program takes one
// over by defining a function of the same name (SysTick_Handler for the periodic tick).
#define GLIDEPATH_WEAK_HANDLER(name) \
  extern "C" void name() __attribute__((weak, alias("DefaultHandler")))
GLIDEPATH_WEAK_HANDLER(NMI_Handler);
GLIDEPATH_WEAK_HANDLER(HardFault_Handler);
GLIDEPATH_WEAK_HANDLER(MemManage_Handler);
GLIDEPATH_WEAK_HANDLER(BusFault_Handler);
GLIDEPATH_WEAK_HANDLER(UsageFault_Handler);
GLIDEPATH_WEAK_HANDLER(SVC_Handler);
GLIDEPATH_WEAK_HANDLER(DebugMon_Handler);
GLIDEPATH_WEAK_HANDLER(PendSV_Handler);
GLIDEPATH_WEAK_HANDLER(SysTick_Handler);
#undef GLIDEPATH_WEAK_HANDLER

namespace {

using Handler = void (*)();
constexpr int kExternalInterrupts = 32;  // AN385, AN386 and the nRF51 all have 32

// The M-profile vector table: initial stack pointer, then the handlers by exception number.
struct VectorTable {
  const void* initial_stack_pointer;
  Handler system[15];
  Handler external[kExternalInterrupts];
};

constexpr VectorTable MakeVectorTable() {
  VectorTable table{&__stack_top,
                    {Reset_Handler, NMI_Handler, HardFault_Handler, MemManage_Handler,
                     BusFault_Handler, UsageFault_Handler, nullptr, nullptr, nullptr, nullptr,
                     SVC_Handler, DebugMon_Handler, nullptr, PendSV_Handler, SysTick_Handler},
                    {}};
  for (Handler& h : table.external) h = DefaultHandler;
  return table;
}

__attribute__((section(".vectors"), used)) const VectorTable kVectors = MakeVectorTable();

// Codes a program ends with when the runtime, not main, stops it.
constexpr int kExitUnexpectedException = 120;
constexpr int kExitAssertion = 121;
constexpr int kExitPureVirtual = 122;

}  // namespace

extern "C" void Reset_Handler() {
  for (uint32_t *from = &__data_load, *to = &__data_start; to < &__data_end;) *to++ = *from++;
  for (uint32_t* to = &__bss_start; to < &__bss_end;) *to++ = 0;
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  glidepath::baremetal::InitConsole();
  glidepath::baremetal::Exit(main());
}

extern "C" void DefaultHandler() {
  uint32_t exception_number = 0;
  __asm volatile("mrs %0, ipsr" : "=r"(exception_number));
  glidepath::baremetal::Write("glidepath: unexpected exception ");
  glidepath::baremetal::WriteUint(exception_number & 0x1FFu);
  glidepath::baremetal::Write("\n");
  glidepath::baremetal::Exit(kExitUnexpectedException);
}

// A call through an unset virtual slot. Defined here so that libsupc++'s version, which drags in
// std::terminate, the verbose handler and the demangler (and with it malloc), is never linked.
extern "C" void __cxa_pure_virtual() {
  glidepath::baremetal::Write("glidepath: pure virtual call\n");
  glidepath::baremetal::Exit(kExitPureVirtual);
}

// The firmware's handler for broken core invariants: say where, then stop with a failure code.
void glidepath::AssertFailed(const char* file, int line, const char* expression) {
  glidepath::baremetal::Write("glidepath: internal error: ");
  glidepath::baremetal::Write(file);
  glidepath::baremetal::Write(":");
  glidepath::baremetal::WriteInt(line);
  glidepath::baremetal::Write(": assertion failed: ");
  glidepath::baremetal::Write(expression);
  glidepath::baremetal::Write("\n");
  glidepath::baremetal::Exit(kExitAssertion);
}
