// The instruction counter: CMSDK APB timer 0 of the MPS2 boards, read as a down counter.
#include "instruction_counter.h"

namespace glidepath::baremetal {
namespace {

// CMSDK APB timer registers (Arm's Cortex-M System Design Kit), timer 0 at 0x40000000.
struct CmsdkTimer {
  volatile uint32_t ctrl;    // bit 0: enable
  volatile uint32_t value;   // counts down at the peripheral clock
  volatile uint32_t reload;  // loaded into value when it reaches 0
  volatile uint32_t intstatus;
};
constexpr uint32_t kTimer0Address = 0x40000000u;
constexpr uint32_t kEnable = 1u;

CmsdkTimer& Timer0() { return *reinterpret_cast<CmsdkTimer*>(kTimer0Address); }

}  // namespace

void StartInstructionCounter() {
  CmsdkTimer& timer = Timer0();
  timer.ctrl = 0;
  timer.reload = 0xFFFFFFFFu;
  timer.value = 0xFFFFFFFFu;
  timer.ctrl = kEnable;
}

uint32_t CountsNow() { return 0xFFFFFFFFu - Timer0().value; }

uint32_t MeasureOverhead() {
  const uint32_t start = CountsNow();
  const uint32_t end = CountsNow();
  return end - start;
}

}  // namespace glidepath::baremetal
