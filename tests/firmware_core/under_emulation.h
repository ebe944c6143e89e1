// The two-thread stress tests run natively only: under user-mode emulation (the aarch64 build
// runs under qemu-aarch64) two threads that spin on each other's progress stall for many minutes,
// whatever the size. The single-threaded queue and interpolator tests run everywhere.
#pragma once

namespace glidepath::testing {

#if defined(GLIDEPATH_TESTS_UNDER_EMULATION)
inline constexpr bool kUnderEmulation = true;
#else
inline constexpr bool kUnderEmulation = false;
#endif

}  // namespace glidepath::testing
