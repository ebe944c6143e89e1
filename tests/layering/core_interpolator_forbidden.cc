// Must not compile with the interpolator stage's include path: the plan format is above it.
#include "glidepath/plan/plan_reader.h"
