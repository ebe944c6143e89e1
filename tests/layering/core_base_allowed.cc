// Compiles with the firmware_core base stage's include path: its own headers.
#include "glidepath/base/result.h"
#include "glidepath/base/span.h"
