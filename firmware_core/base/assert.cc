// The default assertion handler for targets that give none: stop the CPU where it is.
#include "glidepath/base/assert.h"

namespace glidepath {

__attribute__((weak)) void AssertFailed(const char* /*file*/, int /*line*/, const char* /*expression*/) {
  __builtin_trap();
}

}  // namespace glidepath
