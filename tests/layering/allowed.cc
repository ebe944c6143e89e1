// Compiles with the scenario stage's include path: its own headers and InputError (common/).
#include "glidepath/common/input_error.h"
#include "glidepath/host/scenario/scenario.h"
