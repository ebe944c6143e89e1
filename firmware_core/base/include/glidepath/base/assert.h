// GLIDEPATH_ASSERT: a broken internal invariant is a bug, so it stops the program.
#pragma once

namespace glidepath {

// Called when an assertion fails. The core's default (weak) definition traps; a host program
// may define its own, strong one that prints the location before aborting. Never returns.
// `file` is the file's name without its folders; `expression` is the failed condition's text,
// or "" where the build leaves the texts out (GLIDEPATH_ASSERT_EXPRESSIONS below).
[[noreturn]] void AssertFailed(const char* file, int line, const char* expression);

}  // namespace glidepath

// Whether a failed assertion names its condition. On a Cortex-M (M profile) the texts would take
// about 0.7 KB of the core's flash, and the file and line locate the condition all the same, so
// they are left out there; everywhere else they are kept. Define it to 0 or 1 to choose.
#ifndef GLIDEPATH_ASSERT_EXPRESSIONS
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define GLIDEPATH_ASSERT_EXPRESSIONS 0
#else
#define GLIDEPATH_ASSERT_EXPRESSIONS 1
#endif
#endif

#if GLIDEPATH_ASSERT_EXPRESSIONS
#define GLIDEPATH_ASSERT_TEXT(condition) #condition
#else
#define GLIDEPATH_ASSERT_TEXT(condition) ""
#endif

// __FILE_NAME__ (GCC 12, clang 9), not __FILE__: the path would depend on where the tree and
// the build lie, and so would the flash the strings take.
#define GLIDEPATH_ASSERT(condition) \
  ((condition)                      \
       ? static_cast<void>(0)       \
       : ::glidepath::AssertFailed(__FILE_NAME__, __LINE__, GLIDEPATH_ASSERT_TEXT(condition)))
