// Compiles with the interpolator stage's include path: its own headers and the stages below it.
#include "glidepath/interpolator/interpolator.h"
