// How big the two-thread stress tests are: under user-mode emulation (the aarch64 build runs
// under qemu-aarch64) two spinning threads are hundreds of times slower than natively.
#pragma once

#include <cstdint>

namespace glidepath::testing {

#if defined(GLIDEPATH_TESTS_UNDER_EMULATION)
inline constexpr uint32_t kThreadStressDivisor = 100;
#else
inline constexpr uint32_t kThreadStressDivisor = 1;
#endif

}  // namespace glidepath::testing
