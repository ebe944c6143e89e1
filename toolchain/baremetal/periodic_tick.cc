// SysTick set-up through the architecture's system control space (the same on ARMv6-M and v7-M).
#include "periodic_tick.h"

namespace glidepath::baremetal {
namespace {

struct SysTickRegisters {
  volatile uint32_t csr;  // control and status
  volatile uint32_t rvr;  // reload value
  volatile uint32_t cvr;  // current value
};
constexpr uint32_t kSysTickAddress = 0xE000E010u;
constexpr uint32_t kEnable = 1u << 0, kTickInterrupt = 1u << 1, kProcessorClock = 1u << 2;

SysTickRegisters& SysTick() { return *reinterpret_cast<SysTickRegisters*>(kSysTickAddress); }

}  // namespace

void StartPeriodicTick(uint32_t clock_cycles) {
  SysTickRegisters& systick = SysTick();
  systick.csr = 0;
  systick.rvr = (clock_cycles - 1u) & 0x00FFFFFFu;
  systick.cvr = 0;
  systick.csr = kEnable | kTickInterrupt | kProcessorClock;
}

void StopPeriodicTick() { SysTick().csr = 0; }

void WaitForInterruptUnless(const volatile bool& done) {
  __asm volatile("cpsid i" ::: "memory");
  if (!done) __asm volatile("wfi" ::: "memory");
  __asm volatile("cpsie i" ::: "memory");  // the pending interrupt runs here
}

}  // namespace glidepath::baremetal
