// Must not compile with the base stage's include path: base sits below every other core stage.
#include "glidepath/interpolator/interpolator.h"
