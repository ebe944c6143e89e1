// GLIDEPATH_ASSERT: a broken internal invariant is a bug, so it stops the program.
#pragma once

namespace glidepath {

// Called when an assertion fails. The core's default (weak) definition traps; a host program
// may define its own, strong one that prints the location before aborting. Never returns.
[[noreturn]] void AssertFailed(const char* file, int line, const char* expression);

}  // namespace glidepath

#define GLIDEPATH_ASSERT(condition) \
  ((condition) ? static_cast<void>(0) : ::glidepath::AssertFailed(__FILE__, __LINE__, #condition))
