// The host's assertion handler: print where the core's invariant broke, then abort.
#include <cstdio>
#include <cstdlib>

#include "glidepath/base/assert.h"

namespace glidepath {

void AssertFailed(const char* file, int line, const char* expression) {
  std::fprintf(stderr, "glidepath: internal error: %s:%d: assertion failed: %s\n", file, line, expression);
  std::abort();
}

}  // namespace glidepath
